# Test executables that need libraries beyond modyn and gtest. Included by
# tests/CMakeLists.txt before it makes one executable per test_*.cpp: finds the
# libraries, lists in MODYN_TESTS_SKIPPED the tests that cannot be built without
# them, and defines modyn_link_test_extras(), called once the executables exist.
set(MODYN_TESTS_SKIPPED)

# KDL comparison: KDL models come from urdfdom through our own converter.
pkg_check_modules(OROCOS_KDL QUIET IMPORTED_TARGET orocos-kdl)
pkg_check_modules(URDFDOM QUIET IMPORTED_TARGET urdfdom)
find_package(nlohmann_json 3 REQUIRED)  # also read by the reference-value tests
set(MODYN_TEST_HAVE_KDL OFF)
if(OROCOS_KDL_FOUND AND URDFDOM_FOUND)
  set(MODYN_TEST_HAVE_KDL ON)
else()
  modyn_missing_dependency("test_kdl_compare, test_dynamics_compare" "orocos-kdl and urdfdom (pkg-config)")
  list(APPEND MODYN_TESTS_SKIPPED test_kdl_compare test_dynamics_compare)
endif()

# Dynamics against KDL and MuJoCo. MuJoCo comes from the library and header
# directly (Debian's mujocoConfig.cmake names a missing include directory, as
# in bench/CMakeLists.txt); the MuJoCo model helper is the benchmarks' own.
find_library(MUJOCO_LIBRARY NAMES mujoco)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
if(NOT MUJOCO_LIBRARY OR NOT MUJOCO_INCLUDE_DIR)
  modyn_missing_dependency("test_dynamics_compare" "MuJoCo (libmujoco, mujoco/mujoco.h)")
  list(APPEND MODYN_TESTS_SKIPPED test_dynamics_compare)
endif()

if(MODYN_TEST_HAVE_KDL)
  # KDL-facing helpers in their own static library (not in modyn_test_support):
  # Debian's KDL is built for 16-byte Eigen alignment, keep it apart.
  add_library(modyn_kdl_support STATIC support/kdl_from_urdf.cpp)
  target_include_directories(modyn_kdl_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(modyn_kdl_support PUBLIC PkgConfig::OROCOS_KDL PRIVATE PkgConfig::URDFDOM)
  target_compile_options(modyn_kdl_support PRIVATE ${MODYN_WARNINGS})
endif()

# PNG plots are read back with cairo (found by the top level for the library).
if(NOT CAIRO_FOUND)
  modyn_missing_dependency("test_plot_png" "cairo (pkg-config)")
  list(APPEND MODYN_TESTS_SKIPPED test_plot_png)
endif()

function(modyn_link_test_extras)
  if(CAIRO_FOUND)
    target_link_libraries(modyn_tests PRIVATE PkgConfig::CAIRO)
  endif()
  if(TARGET test_kdl_compare)
    target_link_libraries(test_kdl_compare PRIVATE modyn_kdl_support nlohmann_json::nlohmann_json)
  endif()
  if(TARGET test_dynamics_compare)
    target_sources(test_dynamics_compare PRIVATE ${PROJECT_SOURCE_DIR}/bench/mujoco_model.cpp)
    target_include_directories(test_dynamics_compare PRIVATE ${MUJOCO_INCLUDE_DIR})
    target_link_libraries(test_dynamics_compare PRIVATE modyn_kdl_support PkgConfig::URDFDOM ${MUJOCO_LIBRARY})
  endif()
endfunction()
