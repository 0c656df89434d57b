# The `modyn` command-line tool (docs/cli.md).
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The parsers of the tool's JSON input files, a library of their own so that
# the fuzz targets (fuzz/fuzz_states_json.cpp, fuzz/fuzz_ik_targets_json.cpp)
# run exactly the code the tool runs.
set(MODYN_CLI_PARSER_SOURCES json_input.cpp states_file.cpp joint_order.cpp ik_targets.cpp)
add_library(modyn_cli_parsers STATIC ${MODYN_CLI_PARSER_SOURCES})
target_include_directories(modyn_cli_parsers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(modyn_cli_parsers PUBLIC modyn nlohmann_json::nlohmann_json)
target_compile_options(modyn_cli_parsers PRIVATE ${MODYN_WARNINGS})

file(GLOB MODYN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${MODYN_CLI_PARSER_SOURCES})
  list(REMOVE_ITEM MODYN_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${src})
endforeach()
add_executable(modyn_cli ${MODYN_CLI_SOURCES})
# The installed tool finds the installed libmodyn.so next to it.
set_target_properties(modyn_cli PROPERTIES OUTPUT_NAME modyn
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(modyn_cli PRIVATE modyn_cli_parsers modyn CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(modyn_cli PRIVATE ${MODYN_WARNINGS})
# Eigen and nlohmann/json parsed once for the tool's sources, not once each.
target_precompile_headers(modyn_cli PRIVATE ${MODYN_PCH_HEADERS} <nlohmann/json.hpp>)
target_compile_definitions(modyn_cli PRIVATE MODYN_VERSION="${PROJECT_VERSION}")
install(TARGETS modyn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# CLI tests: tools/modyn/tests/cli_tests.py drives the built executable.
if(MODYN_BUILD_TESTS)
  enable_testing()  # this directory is added before the top level enables testing
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(MODYN_CLI_TEST ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --shared ${PROJECT_SOURCE_DIR}/../shared
      --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/test_work)
  foreach(case info_json info_text info_yaml errors simulate simulate_limits simulate_palletizer closed_loop compute_messages compute_stream)
    add_test(NAME cli_${case} COMMAND ${MODYN_CLI_TEST} ${case})
  endforeach()
  file(GLOB MODYN_CLI_ROBOTS ${PROJECT_SOURCE_DIR}/../shared/robots/*.urdf)
  foreach(urdf ${MODYN_CLI_ROBOTS})
    get_filename_component(robot ${urdf} NAME_WE)
    add_test(NAME cli_compute_${robot} COMMAND ${MODYN_CLI_TEST} compute_reference ${robot})
  endforeach()
  # Plots, --json and --help of the commands (tools/modyn/tests/output_tests.py).
  foreach(case simulate_plot ik_plot json_everywhere help progress)
    add_test(NAME cli_output_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/output_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --shared ${PROJECT_SOURCE_DIR}/../shared --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_output/${case} ${case})
  endforeach()
  # modyn codegen: the generated C compiled and run against the shared
  # reference values (tools/modyn/tests/codegen_tests.py).
  foreach(case errors robot_ur5 robot_panda robot_iiwa14 robot_solo12 robot_romeo_small)
    add_test(NAME cli_codegen_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/codegen_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --shared ${PROJECT_SOURCE_DIR}/../shared --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_codegen/${case} ${case})
  endforeach()
  # modyn ik (tools/modyn/tests/ik_tests.py).
  foreach(case ik_delta ik_stewart ik_three_rrr ik_palletizer ik_ur5 ik_panda ik_errors)
    add_test(NAME cli_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/ik_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --shared ${PROJECT_SOURCE_DIR}/../shared
      --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_ik ${case})
  endforeach()
  # modyn assemble and modyn info on assembly files (tools/modyn/tests/modular_tests.py).
  foreach(case assemble poe info_text errors cycles)
    add_test(NAME cli_modular_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/modular_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_modular ${case})
  endforeach()
  # modyn singularity (tools/modyn/tests/singularity_tests.py).
  foreach(case singularity_2r singularity_delta singularity_errors)
    add_test(NAME cli_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/singularity_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_singularity ${case})
  endforeach()
  # modyn workspace (tools/modyn/tests/workspace_tests.py).
  foreach(case workspace_2r workspace_errors)
    add_test(NAME cli_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/workspace_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_workspace ${case})
  endforeach()
  # modyn identify (tools/modyn/tests/identify_tests.py).
  foreach(case identify_ur5 identify_friction identify_positions identify_palletizer identify_consistent identify_errors)
    add_test(NAME cli_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/identify_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --source ${PROJECT_SOURCE_DIR} --shared ${PROJECT_SOURCE_DIR}/../shared
      --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_identify ${case})
  endforeach()
  # modyn calibrate (tools/modyn/tests/calibrate_tests.py).
  foreach(case calibrate_ur5 calibrate_position_only calibrate_noise calibrate_errors calibrate_select)
    add_test(NAME cli_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/calibrate_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --shared ${PROJECT_SOURCE_DIR}/../shared --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_calibrate/${case} ${case})
  endforeach()
  # modyn design (tools/modyn/tests/design_tests.py).
  foreach(case design_enumerate design_genetic design_errors design_parallel design_parallel_errors)
    add_test(NAME cli_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/design_tests.py
      --modyn $<TARGET_FILE:modyn_cli> --source ${PROJECT_SOURCE_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_design/${case} ${case})
  endforeach()
  # The hand-written YAML UR5 against the same reference values.
  add_test(NAME cli_compute_ur5_yaml COMMAND ${MODYN_CLI_TEST}
    --model ${PROJECT_SOURCE_DIR}/models/ur5.yaml compute_reference ur5)
endif()

# modyn view in headless Chromium (tools/modyn/tests/view_tests.py): only when
# this build carries the viewer page and chromium is there; CI's set-up
# installs both, and MODYN_REQUIRE_ALL makes a missing one an error.
if(MODYN_BUILD_TESTS)
  find_program(MODYN_CHROMIUM NAMES chromium chromium-browser google-chrome)
  if(NOT MODYN_VIEWER_BUNDLE)
    message(STATUS "modyn view browser tests: skipped, the viewer page is not built")
  elseif(NOT MODYN_CHROMIUM)
    modyn_missing_dependency("The modyn view browser tests" "chromium")
  else()
    foreach(case view_ur5 view_panda view_solo12 view_palletizer view_stewart view_modular view_points
        view_errors)
      add_test(NAME cli_${case} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/view_tests.py
        --modyn $<TARGET_FILE:modyn_cli> --shared ${PROJECT_SOURCE_DIR}/../shared
        --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/test_work_view ${case})
    endforeach()
  endif()
endif()
