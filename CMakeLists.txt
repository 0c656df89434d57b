cmake_minimum_required(VERSION 3.20)
project(modyn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(MODYN_BUILD_TESTS "Build the unit tests" ON)
option(MODYN_BUILD_BENCH "Build the benchmarks (needs Google Benchmark, KDL and MuJoCo)" ON)
option(MODYN_BUILD_TOOLS "Build the modyn command-line tool" ON)
option(MODYN_BUILD_EXAMPLES "Build the examples" ON)
option(MODYN_BUILD_PYTHON "Build the Python module (needs pybind11 and Python 3)" ON)
option(MODYN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MODYN_BUILD_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(MODYN_NATIVE "Benchmarks only: compile for this machine's CPU (-march=native)" OFF)
# The benchmarks, the Python module and the tests against KDL and MuJoCo are
# built when their libraries are found and skipped (with a message) when not, so
# the library alone needs only Eigen, tinyxml2 and yaml-cpp. CI sets this ON so
# that a missing dependency fails instead of silently building less.
option(MODYN_REQUIRE_ALL "Fail when a dependency of an enabled optional part is missing" OFF)

# Reports a missing optional dependency: an error under MODYN_REQUIRE_ALL, else
# a status line saying what is skipped.
function(modyn_missing_dependency what dependency)
  if(MODYN_REQUIRE_ALL)
    message(FATAL_ERROR "${what} needs ${dependency}, which was not found (MODYN_REQUIRE_ALL is ON)")
  else()
    message(STATUS "${what}: skipped, ${dependency} not found")
  endif()
endfunction()

if(MODYN_BUILD_FUZZ)
  # Coverage instrumentation for the library too, so libFuzzer sees into the parsers.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MODYN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen stops trusting glibc's 16-byte malloc alignment and switches
  # to its own offset-header allocator, which is not ABI-compatible with Eigen
  # objects created inside the uninstrumented system libraries (KDL): a matrix
  # allocated there and freed here reads a header that is not there. ASan's
  # malloc is 16-byte aligned like glibc's, so keep Eigen's normal path.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/ubsan-ignorelist.txt)
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
find_package(yaml-cpp REQUIRED)
# PNG figures (modyn/io/plot.hpp) are drawn by cairo; without it the library
# builds and modyn::plot::writePng throws (SVG needs nothing).
pkg_check_modules(CAIRO QUIET IMPORTED_TARGET cairo)
if(NOT CAIRO_FOUND)
  modyn_missing_dependency("PNG plots (modyn::plot::writePng)" "cairo (pkg-config)")
endif()

# Meshes other than STL in the viewer (COLLADA, OBJ, ...) are read by Assimp;
# without it STL is still read and the others are a warning.
find_package(assimp QUIET)
if(NOT assimp_FOUND)
  modyn_missing_dependency("COLLADA and other non-STL meshes in the viewer" "Assimp (libassimp-dev)")
endif()

# -Werror=switch: a switch over an enum that misses a value (a new joint kind
# not handled yet) is an error, not a warning (docs/architecture.md).
set(MODYN_WARNINGS -Wall -Wextra -Wpedantic -Werror=switch)

# The library: one target, sources grouped by pipeline stage.
file(GLOB_RECURSE MODYN_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
# One of the two definitions of writePng.
if(CAIRO_FOUND)
  list(REMOVE_ITEM MODYN_SOURCES ${PROJECT_SOURCE_DIR}/src/io/plot/png_unavailable.cpp)
else()
  list(REMOVE_ITEM MODYN_SOURCES ${PROJECT_SOURCE_DIR}/src/io/plot/cairo_canvas.cpp)
endif()
if(assimp_FOUND)
  list(REMOVE_ITEM MODYN_SOURCES ${PROJECT_SOURCE_DIR}/src/io/viewer_mesh_unavailable.cpp)
else()
  list(REMOVE_ITEM MODYN_SOURCES ${PROJECT_SOURCE_DIR}/src/io/viewer_mesh_assimp.cpp)
endif()
# The web viewer's page (modyn/io/viewer.hpp): three.js from npm and
# viewer/src bundled by viewer/build.mjs (esbuild) into a generated C++ source
# at build time, so the library writes self-contained HTML. Needs node and
# viewer/node_modules (scripts/setup.sh runs npm ci there); without them the
# library builds and writing a page throws.
find_program(MODYN_NODE node)
if(MODYN_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/viewer/node_modules/three/package.json
   AND EXISTS ${PROJECT_SOURCE_DIR}/viewer/node_modules/esbuild/package.json)
  set(MODYN_VIEWER_BUNDLE ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_bundle.cpp)
  file(GLOB MODYN_VIEWER_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/viewer/src/*.js)
  add_custom_command(OUTPUT ${MODYN_VIEWER_BUNDLE}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
    COMMAND ${MODYN_NODE} ${PROJECT_SOURCE_DIR}/viewer/build.mjs ${MODYN_VIEWER_BUNDLE}
    DEPENDS ${PROJECT_SOURCE_DIR}/viewer/build.mjs ${PROJECT_SOURCE_DIR}/viewer/page.html
      ${PROJECT_SOURCE_DIR}/viewer/package-lock.json ${MODYN_VIEWER_SCRIPTS}
    COMMENT "Bundling the viewer page (three.js, viewer/src) into viewer_bundle.cpp"
    VERBATIM)
  # One large file of string literals: compiled alone, not in a unity batch.
  set_source_files_properties(${MODYN_VIEWER_BUNDLE} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON
    SKIP_PRECOMPILE_HEADERS ON)
  list(REMOVE_ITEM MODYN_SOURCES ${PROJECT_SOURCE_DIR}/src/io/viewer_bundle_unavailable.cpp)
  list(APPEND MODYN_SOURCES ${MODYN_VIEWER_BUNDLE})
else()
  modyn_missing_dependency("The web viewer (modyn view)"
    "node with viewer/node_modules (scripts/setup.sh runs npm ci in viewer/)")
endif()
add_library(modyn SHARED ${MODYN_SOURCES})
add_library(modyn::modyn ALIAS modyn)
target_include_directories(modyn PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(modyn PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(modyn PUBLIC Eigen3::Eigen PRIVATE PkgConfig::TINYXML2 yaml-cpp)
if(CAIRO_FOUND)
  target_link_libraries(modyn PRIVATE PkgConfig::CAIRO)
endif()
if(assimp_FOUND)
  target_link_libraries(modyn PRIVATE assimp::assimp)
endif()
target_compile_options(modyn PRIVATE ${MODYN_WARNINGS} -fno-semantic-interposition)
set_target_properties(modyn PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Eigen's headers are most of every translation unit (about 150 thousand
# preprocessed lines): parse them once per target, not once per file.
# -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON builds without (to check that every file
# includes what it uses).
set(MODYN_PCH_HEADERS <Eigen/Core> <Eigen/Geometry> <Eigen/Cholesky>
  <algorithm> <cmath> <map> <memory> <sstream> <stdexcept> <string> <vector>)
target_precompile_headers(modyn PRIVATE ${MODYN_PCH_HEADERS})

install(TARGETS modyn EXPORT modynTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/modyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT modynTargets NAMESPACE modyn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/modyn)
configure_package_config_file(cmake/modynConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/modynConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/modyn)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/modynConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/modynConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/modynConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/modyn)

# Debian's interpreter for every Python step (the CLI tests, the layers check,
# the Python module and its tests: its numpy is python3-numpy), not whatever
# python3 comes first on PATH (pyenv, conda). -DPython3_EXECUTABLE=... overrides.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter")
endif()

if(MODYN_BUILD_TOOLS)
  add_subdirectory(tools/modyn)
endif()
if(MODYN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(MODYN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The includes follow the pipeline (docs/architecture.md).
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py)
endif()
if(MODYN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(MODYN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MODYN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
