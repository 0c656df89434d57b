#pragma once
// What every library's benchmarks share, in plain types only (no Eigen, no
// KDL, no MuJoCo), so that each library's code stays in its own translation
// units: the robots, their tool links and one fixed set of configurations.
#include <array>
#include <string>
#include <vector>

namespace modyn::bench {

// Every benchmark cycles through this many precomputed configurations.
inline constexpr int kConfigurations = 64;

struct BenchRobot {
  std::string name;                    // "ur5", "panda"
  std::string urdf;                    // path of the URDF
  std::string tool;                    // tool link
  std::vector<std::string> joints;     // moving joints: the order of q below
  std::vector<std::vector<double>> q;  // kConfigurations configurations, within the joint limits
};

// The robots benchmarked, read from ../shared/robots with urdfdom (seeded random q).
const std::vector<BenchRobot>& benchRobots();
const BenchRobot& benchRobot(const std::string& name);

// Result of one library for one configuration, for the cross-check before
// benchmarking: tool pose (R row-major, then p) and the tool Jacobian
// (6 x joints, row-major, rows [v; w] of the tool origin in world axes,
// columns in BenchRobot::joints order).
struct ToolResult {
  std::array<double, 12> pose{};
  std::vector<double> jacobian;
};

// Each library's side (modyn_*.cpp, kdl_*.cpp, mujoco_*.cpp).
ToolResult modynTool(const BenchRobot& robot, int config);
ToolResult kdlTool(const BenchRobot& robot, int config);
ToolResult mujocoTool(const BenchRobot& robot, int config);
void registerModynKinematics();
void registerModynReinit();
void registerKdlKinematics();
void registerMujocoKinematics();

}  // namespace modyn::bench
