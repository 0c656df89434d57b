# libFuzzer targets (need clang): cmake -DCMAKE_CXX_COMPILER=clang++ -DMODYN_BUILD_FUZZ=ON
file(GLOB MODYN_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
# Targets of the command-line tool's JSON input parsers, which live in the
# tool's static library modyn_cli_parsers (tools/modyn/CMakeLists.txt).
set(MODYN_FUZZ_CLI_TARGETS fuzz_states_json fuzz_ik_targets_json)
foreach(src ${MODYN_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name IN_LIST MODYN_FUZZ_CLI_TARGETS AND NOT TARGET modyn_cli_parsers)
    continue()  # MODYN_BUILD_TOOLS=OFF: no CLI parsers to fuzz
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE modyn)
  if(name IN_LIST MODYN_FUZZ_CLI_TARGETS)
    target_link_libraries(${name} PRIVATE modyn_cli_parsers)
  endif()
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
