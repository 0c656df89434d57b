# modyn_bench: modyn next to KDL and MuJoCo (Google Benchmark). Each library's
# code is in its own translation units: modyn_*.cpp, kdl_*.cpp, mujoco_*.cpp.
# Optional (MODYN_REQUIRE_ALL makes a missing library an error).
find_package(benchmark QUIET)
# Debian's mujocoConfig.cmake names a missing include directory (libqhull_r),
# so find the library and header directly.
find_library(MUJOCO_LIBRARY NAMES mujoco)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
pkg_check_modules(BENCH_KDL QUIET IMPORTED_TARGET orocos-kdl)
pkg_check_modules(BENCH_URDFDOM QUIET IMPORTED_TARGET urdfdom)
set(missing)
if(NOT benchmark_FOUND)
  list(APPEND missing "Google Benchmark")
endif()
if(NOT MUJOCO_LIBRARY OR NOT MUJOCO_INCLUDE_DIR)
  list(APPEND missing "MuJoCo")
endif()
if(NOT BENCH_KDL_FOUND OR NOT BENCH_URDFDOM_FOUND)
  list(APPEND missing "orocos-kdl and urdfdom (pkg-config)")
endif()
if(missing)
  list(JOIN missing ", " missing)
  modyn_missing_dependency("The benchmarks (MODYN_BUILD_BENCH)" "${missing}")
  return()
endif()

set(BENCH_MODYN_SOURCES modyn_kinematics.cpp modyn_reinit.cpp modyn_dynamics.cpp modyn_loops.cpp
  modyn_workspace.cpp modyn_batch.cpp modyn_design.cpp modyn_derivatives.cpp)

# Generated C for the dynamics robots (modyn codegen, at build time), timed
# next to the generic algorithms by modyn_codegen.cpp. Needs the tool.
set(BENCH_GENERATED_SOURCES)
if(TARGET modyn_cli)
  enable_language(C)
  set(BENCH_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
  foreach(robot ur5 panda solo12)
    set(urdf ${PROJECT_SOURCE_DIR}/../shared/robots/${robot}.urdf)
    add_custom_command(
      OUTPUT ${BENCH_GENERATED_DIR}/bench_${robot}.c ${BENCH_GENERATED_DIR}/bench_${robot}.h
      COMMAND modyn_cli codegen ${urdf} --out ${BENCH_GENERATED_DIR} --prefix bench_${robot}
        --functions rnea,crba,aba,derivatives
      DEPENDS modyn_cli ${urdf}
      COMMENT "modyn codegen ${robot} (for the benchmarks)"
      VERBATIM)
    list(APPEND BENCH_GENERATED_SOURCES ${BENCH_GENERATED_DIR}/bench_${robot}.c)
  endforeach()
  # The palletizer's loops, unrolled (rnea and the flange pose and Jacobian).
  set(pal ${PROJECT_SOURCE_DIR}/models/palletizer.yaml)
  add_custom_command(
    OUTPUT ${BENCH_GENERATED_DIR}/bench_palletizer.c ${BENCH_GENERATED_DIR}/bench_palletizer.h
    COMMAND modyn_cli codegen ${pal} --out ${BENCH_GENERATED_DIR} --prefix bench_palletizer
      --functions rnea,jacobian,crba --frame flange
    DEPENDS modyn_cli ${pal}
    COMMENT "modyn codegen palletizer (for the benchmarks)"
    VERBATIM)
  list(APPEND BENCH_GENERATED_SOURCES ${BENCH_GENERATED_DIR}/bench_palletizer.c)
  list(APPEND BENCH_MODYN_SOURCES modyn_codegen.cpp)
  # C, compiled as a user would (-O3 of the Release build, no other flag).
  add_library(modyn_bench_generated STATIC ${BENCH_GENERATED_SOURCES})
  set_target_properties(modyn_bench_generated PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF
    UNITY_BUILD OFF)
  target_compile_options(modyn_bench_generated PRIVATE -Wall -Wextra -pedantic)
else()
  message(STATUS "modyn_bench: the generated-code rows are skipped (MODYN_BUILD_TOOLS is off)")
endif()
set(BENCH_KDL_SOURCES kdl_kinematics.cpp kdl_dynamics.cpp ${PROJECT_SOURCE_DIR}/tests/support/kdl_from_urdf.cpp)
set(BENCH_MUJOCO_SOURCES mujoco_kinematics.cpp mujoco_dynamics.cpp mujoco_model.cpp)

# The dynamics benchmarks (RNEA/CRBA/ABA, bench_dynamics.* and *_dynamics.cpp)
# register themselves at static initialisation.
add_executable(modyn_bench main.cpp bench_common.cpp bench_dynamics.cpp
  ${BENCH_MODYN_SOURCES} ${BENCH_KDL_SOURCES} ${BENCH_MUJOCO_SOURCES})
target_include_directories(modyn_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests
  ${MUJOCO_INCLUDE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(modyn_bench PRIVATE MODYN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
                                                   MODYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(modyn_bench PRIVATE ${MODYN_WARNINGS})
target_link_libraries(modyn_bench PRIVATE benchmark::benchmark ${MUJOCO_LIBRARY}
  PkgConfig::BENCH_KDL PkgConfig::BENCH_URDFDOM)
# Eigen and Google Benchmark parsed once for the nine sources.
target_precompile_headers(modyn_bench PRIVATE <benchmark/benchmark.h> ${MODYN_PCH_HEADERS})

# MODYN_NATIVE is not applied here: a -march=native copy of modyn linked
# statically into this executable was tried and crashed inside urdfdom's
# parseURDFFile (cause not found yet). The benchmarks use the shipped flags.
if(MODYN_NATIVE)
  message(WARNING "MODYN_NATIVE: not applied to modyn_bench (see bench/CMakeLists.txt)")
endif()
target_link_libraries(modyn_bench PRIVATE modyn)
if(TARGET modyn_bench_generated)
  target_link_libraries(modyn_bench PRIVATE modyn_bench_generated m)
endif()

# modyn_ik_bench: IK success-rate study, modyn next to KDL (plain executable;
# KDL's code in ik_kdl.cpp). docs/ik.md has the protocol and the numbers.
add_executable(modyn_ik_bench ik_main.cpp ik_kdl.cpp ${PROJECT_SOURCE_DIR}/tests/support/kdl_from_urdf.cpp)
target_include_directories(modyn_ik_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(modyn_ik_bench PRIVATE MODYN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_compile_options(modyn_ik_bench PRIVATE ${MODYN_WARNINGS})
target_link_libraries(modyn_ik_bench PRIVATE modyn PkgConfig::BENCH_KDL PkgConfig::BENCH_URDFDOM)
# Not compiled as unity batches under -DCMAKE_UNITY_BUILD=ON: the benchmark
# files each register cases with helpers of the same names.
set_target_properties(modyn_bench modyn_ik_bench PROPERTIES UNITY_BUILD OFF)

# CI runs the benchmark in a short mode (seconds): the libraries' cross-checks
# (a disagreement fails the run) and one pass over UR5's rows and the
# re-initialisation. Its numbers are not kept; docs/benchmarks.md has a full run's.
if(MODYN_BUILD_TESTS)
  add_test(NAME bench_short
    COMMAND modyn_bench "--benchmark_filter=/ur5/|six_axis" --benchmark_min_time=0.001)
  set_tests_properties(bench_short PROPERTIES ENVIRONMENT "MODYN_BENCH_CALLS=10000")
endif()
