# modyn_bench: modyn next to KDL and MuJoCo (Google Benchmark). Each library's
# code is in its own translation units: modyn_*.cpp, kdl_*.cpp, mujoco_*.cpp.
find_package(benchmark REQUIRED)
# Debian's mujocoConfig.cmake names a missing include directory (libqhull_r),
# so find the library and header directly.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
pkg_check_modules(BENCH_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
pkg_check_modules(BENCH_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

set(BENCH_MODYN_SOURCES modyn_kinematics.cpp modyn_reinit.cpp)
set(BENCH_KDL_SOURCES kdl_kinematics.cpp ${PROJECT_SOURCE_DIR}/tests/support/kdl_from_urdf.cpp)
set(BENCH_MUJOCO_SOURCES mujoco_kinematics.cpp mujoco_model.cpp)

add_executable(modyn_bench main.cpp bench_common.cpp
  ${BENCH_MODYN_SOURCES} ${BENCH_KDL_SOURCES} ${BENCH_MUJOCO_SOURCES})
target_include_directories(modyn_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests
  ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(modyn_bench PRIVATE MODYN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
target_compile_options(modyn_bench PRIVATE ${MODYN_WARNINGS})
target_link_libraries(modyn_bench PRIVATE benchmark::benchmark ${MUJOCO_LIBRARY}
  PkgConfig::BENCH_KDL PkgConfig::BENCH_URDFDOM)

if(MODYN_NATIVE)
  # Benchmarks only: modyn's sources compiled again for this CPU into a static
  # library, and the modyn benchmark units with them. KDL-facing units keep the
  # default flags and 16-byte Eigen alignment, as Debian's KDL was built.
  get_target_property(BENCH_MODYN_LIBS modyn LINK_LIBRARIES)
  add_library(modyn_native STATIC ${MODYN_SOURCES})
  target_include_directories(modyn_native PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(modyn_native PUBLIC ${BENCH_MODYN_LIBS})
  target_compile_options(modyn_native PRIVATE -march=native)
  set_source_files_properties(${BENCH_MODYN_SOURCES} PROPERTIES COMPILE_OPTIONS -march=native)
  set_source_files_properties(${BENCH_KDL_SOURCES} PROPERTIES COMPILE_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=16)
  target_link_libraries(modyn_bench PRIVATE modyn_native)
  target_compile_definitions(modyn_bench PRIVATE MODYN_BENCH_NATIVE=1)
else()
  target_link_libraries(modyn_bench PRIVATE modyn)
endif()
