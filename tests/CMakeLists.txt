find_package(GTest REQUIRED)
include(GoogleTest)
# Tests that need libraries beyond modyn and gtest (KDL, urdfdom, MuJoCo) are
# described in tests/extra.cmake: it finds those libraries and lists the tests
# it cannot build without them in MODYN_TESTS_SKIPPED.
include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake)

# Tests read ../shared relative to the source tree.
file(GLOB MODYN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_library(modyn_test_support STATIC support/test_models.cpp support/alloc_counter.cpp support/random_assembly.cpp)
target_include_directories(modyn_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# White-box tests of the joint layer and the kernels include private headers.
target_include_directories(modyn_test_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(modyn_test_support PUBLIC modyn GTest::gtest)
target_compile_options(modyn_test_support PRIVATE ${MODYN_WARNINGS})
target_compile_definitions(modyn_test_support PUBLIC
  MODYN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  MODYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One precompiled header for the support library and every test executable:
# gtest, Eigen and all of modyn's headers are parsed once, not once per test
# file (that parse was about half of a test file's compile time).
target_precompile_headers(modyn_test_support PRIVATE
  <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <Eigen/Cholesky>
  <algorithm> <cmath> <fstream> <map> <memory> <random> <sstream> <string> <vector>
  [["modyn/modyn.hpp"]] [["support/test_models.hpp"]])
# Most test files go into one executable, modyn_tests, compiled as unity
# batches of a few files each: the Eigen and gtest templates the files share
# are instantiated once per batch instead of once per file (about 40 % of the
# tests' compile time). Files with their own executable: the ones that need
# extra libraries (extra.cmake) and test_threads (scripts/tsan.sh builds it
# alone). Helpers in a test file's anonymous namespace must have names of their
# own across the files of a batch.
set(MODYN_TESTS_OWN_EXECUTABLE test_threads test_kdl_compare test_dynamics_compare)
set(MODYN_UNITY_TEST_SOURCES)
foreach(src ${MODYN_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name IN_LIST MODYN_TESTS_SKIPPED)
    continue()
  endif()
  if(NOT name IN_LIST MODYN_TESTS_OWN_EXECUTABLE)
    list(APPEND MODYN_UNITY_TEST_SOURCES ${src})
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE modyn_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${MODYN_WARNINGS})
  target_precompile_headers(${name} REUSE_FROM modyn_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
add_executable(modyn_tests ${MODYN_UNITY_TEST_SOURCES})
target_link_libraries(modyn_tests PRIVATE modyn_test_support GTest::gtest_main)
target_compile_options(modyn_tests PRIVATE ${MODYN_WARNINGS})
target_precompile_headers(modyn_tests REUSE_FROM modyn_test_support)
set_target_properties(modyn_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
# The plot tests read the SVG files back with tinyxml2.
target_link_libraries(modyn_tests PRIVATE PkgConfig::TINYXML2)
# The code generator's tests compile the generated C with the system's C
# compiler and load it (dlopen).
find_program(MODYN_TEST_C_COMPILER NAMES cc gcc clang REQUIRED)
target_compile_definitions(modyn_tests PRIVATE MODYN_TEST_C_COMPILER="${MODYN_TEST_C_COMPILER}")
target_link_libraries(modyn_tests PRIVATE ${CMAKE_DL_LIBS})
gtest_discover_tests(modyn_tests DISCOVERY_TIMEOUT 120)
modyn_link_test_extras()
