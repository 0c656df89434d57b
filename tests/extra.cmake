# Test executables that need libraries beyond modyn and gtest (included by
# tests/CMakeLists.txt, whose glob already made one executable per test_*.cpp).

# KDL comparison: KDL models come from urdfdom through our own converter.
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(nlohmann_json 3 REQUIRED)

# KDL-facing helpers in their own static library (not in modyn_test_support):
# Debian's KDL is built for 16-byte Eigen alignment, keep it apart.
add_library(modyn_kdl_support STATIC support/kdl_from_urdf.cpp)
target_include_directories(modyn_kdl_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(modyn_kdl_support PUBLIC PkgConfig::OROCOS_KDL PRIVATE PkgConfig::URDFDOM)
target_compile_options(modyn_kdl_support PRIVATE ${MODYN_WARNINGS})

if(TARGET test_kdl_compare)
  target_link_libraries(test_kdl_compare PRIVATE modyn_kdl_support nlohmann_json::nlohmann_json)
endif()

# Dynamics against KDL and MuJoCo. MuJoCo comes from the library and header
# directly (Debian's mujocoConfig.cmake names a missing include directory, as
# in bench/CMakeLists.txt); the MuJoCo model helper is the benchmarks' own.
if(TARGET test_dynamics_compare)
  find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
  target_sources(test_dynamics_compare PRIVATE ${PROJECT_SOURCE_DIR}/bench/mujoco_model.cpp)
  target_include_directories(test_dynamics_compare PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(test_dynamics_compare PRIVATE modyn_kdl_support PkgConfig::URDFDOM ${MUJOCO_LIBRARY})
endif()
