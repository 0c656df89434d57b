# Every examples/*.cpp is one program linked with modyn.
file(GLOB MODYN_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${MODYN_EXAMPLE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE modyn)
  target_compile_options(${name} PRIVATE ${MODYN_WARNINGS})
endforeach()
# The demo checks its own Jacobian against finite differences.
if(MODYN_BUILD_TESTS)
  enable_testing()  # this directory is added before the top level enables testing
  add_test(NAME example_demo_6axis COMMAND demo_6axis)
endif()
