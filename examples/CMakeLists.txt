# Every examples/*.cpp is one program linked with modyn.
file(GLOB MODYN_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# They share one precompiled header (Eigen and all of modyn), made by demo_6axis.
foreach(src ${MODYN_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE modyn)
  target_compile_options(${name} PRIVATE ${MODYN_WARNINGS})
endforeach()
target_precompile_headers(demo_6axis PRIVATE ${MODYN_PCH_HEADERS} [["modyn/modyn.hpp"]])
foreach(src ${MODYN_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(NOT name STREQUAL "demo_6axis")
    target_precompile_headers(${name} REUSE_FROM demo_6axis)
  endif()
endforeach()
target_compile_definitions(two_branch_release PRIVATE
  MODYN_EXAMPLE_MODEL="${PROJECT_SOURCE_DIR}/models/two_branch_tree.yaml")
target_compile_definitions(modular_arm PRIVATE MODYN_EXAMPLE_DIR="${PROJECT_SOURCE_DIR}")
# The demo checks its own Jacobian against finite differences.
if(MODYN_BUILD_TESTS)
  enable_testing()  # this directory is added before the top level enables testing
  add_test(NAME example_demo_6axis COMMAND demo_6axis)
  add_test(NAME example_two_branch_release
           COMMAND two_branch_release ${PROJECT_SOURCE_DIR}/models/two_branch_tree.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/two_branch_release_output 0.2)
  add_test(NAME example_modular_arm COMMAND modular_arm)
  add_test(NAME example_palletizer COMMAND palletizer)
endif()
