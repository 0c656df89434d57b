find_package(GTest REQUIRED)
include(GoogleTest)
# Tests that need libraries beyond modyn and gtest (KDL, urdfdom, MuJoCo) are
# described in tests/extra.cmake: it finds those libraries and lists the tests
# it cannot build without them in MODYN_TESTS_SKIPPED.
include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake)

# One executable per test file; tests read ../shared relative to the source tree.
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
foreach(src ${MODYN_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name IN_LIST MODYN_TESTS_SKIPPED)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE modyn_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${MODYN_WARNINGS})
  target_precompile_headers(${name} REUSE_FROM modyn_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
modyn_link_test_extras()
