# The Python module `modyn` (pybind11, Debian's pybind11-dev and python3-numpy).
# Debian's interpreter by default (its numpy is python3-numpy), not whatever
# python3 comes first on PATH (pyenv, conda).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
# Optional (MODYN_REQUIRE_ALL makes a missing one an error).
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  modyn_missing_dependency("The Python module (MODYN_BUILD_PYTHON)"
    "Python 3 (interpreter and development files) and pybind11")
  return()
endif()

# NO_EXTRAS: no LTO or stripping (keeps the build short; the work is in libmodyn).
pybind11_add_module(modyn_python NO_EXTRAS modyn_python.cpp bind_building.cpp bind_simulation.cpp
  bind_analytic_ik.cpp bind_batch.cpp)
set_target_properties(modyn_python PROPERTIES
  OUTPUT_NAME modyn
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  # Installed beside the library's directory: <prefix>/lib/python3/dist-packages.
  INSTALL_RPATH "$ORIGIN/../..")
target_link_libraries(modyn_python PRIVATE modyn)
target_compile_options(modyn_python PRIVATE ${MODYN_WARNINGS})
target_compile_definitions(modyn_python PRIVATE MODYN_VERSION_STRING="${PROJECT_VERSION}")
install(TARGETS modyn_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
# Type stubs from the built module's signatures (python/make_stubs.py), so that
# they always match it.
add_custom_command(TARGET modyn_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_stubs.py ${CMAKE_CURRENT_BINARY_DIR}/modyn.pyi
  COMMENT "Type stubs of the Python module (modyn.pyi)" VERBATIM)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/modyn.pyi DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)

if(MODYN_BUILD_TESTS)
  add_test(NAME python_bindings
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_python.py
            ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/../shared
            # The calibration is compared with the command line's when it is built.
            $<$<TARGET_EXISTS:modyn_cli>:$<TARGET_FILE:modyn_cli>>)
  add_test(NAME python_example_quickstart
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/quickstart.py ${PROJECT_SOURCE_DIR})
  add_test(NAME python_building
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_python_building.py
            ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/../shared ${CMAKE_CURRENT_BINARY_DIR}/modyn.pyi)
  add_test(NAME python_derivatives
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_python_derivatives.py
            ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/../shared)
  set_tests_properties(python_bindings python_example_quickstart python_building python_derivatives PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}")
endif()
