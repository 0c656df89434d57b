find_package(GTest REQUIRED)
include(GoogleTest)
# One executable per test file; tests read ../shared relative to the source tree.
file(GLOB MODYN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_library(modyn_test_support STATIC support/test_models.cpp support/alloc_counter.cpp support/random_assembly.cpp)
target_include_directories(modyn_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# White-box tests of the joint layer and the kernels include private headers.
target_include_directories(modyn_test_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(modyn_test_support PUBLIC modyn GTest::gtest)
target_compile_definitions(modyn_test_support PUBLIC
  MODYN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  MODYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(src ${MODYN_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE modyn_test_support GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${MODYN_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
# Tests that need extra libraries declare them in tests/extra.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/extra.cmake OPTIONAL)
