#pragma once
// What the dynamics benchmarks of all three libraries share, in plain types
// (like bench_common.hpp): the robots (UR5 and Panda of bench_common, plus the
// quadruped solo12 with its fixed base), one state per configuration, and the
// cross-check of RNEA, CRBA and ABA that runs once before the first dynamics
// benchmark times anything. The benchmarks register themselves (static
// registration, Google Benchmark's usual way), so main.cpp needs no change.
#include <string>
#include <vector>

#include "bench_common.hpp"

namespace modyn::bench {

// ur5 and panda (bench_common's robots and configurations, same seeds), then
// solo12, whose configurations are drawn the same way (seed 3).
const std::vector<const BenchRobot*>& dynamicsRobots();
const BenchRobot& dynamicsRobot(const std::string& name);
inline const char* const kDynamicsRobotNames[] = {"ur5", "panda", "solo12"};

// Velocity, acceleration (for RNEA) and joint torque (for ABA) of state k,
// uniform in [-1, 1], in BenchRobot::joints order; q is BenchRobot::q[k].
struct DynamicsState {
  std::vector<double> v, a, tau;
};
const DynamicsState& dynamicsState(const BenchRobot& robot, int config);

// One library's results for one state, BenchRobot::joints order: tau = RNEA(q, v, a),
// M row-major, ddq = FD(q, v, tau). Empty when the library has no such solver.
struct DynamicsResult {
  std::vector<double> tau, M, ddq;
};
DynamicsResult modynDynamics(const BenchRobot& robot, int config);
DynamicsResult kdlDynamics(const BenchRobot& robot, int config);
DynamicsResult mujocoDynamics(const BenchRobot& robot, int config);

// Runs the cross-check once (prints the largest relative differences) and
// returns whether the libraries agree; dynamics benchmarks skip with an error
// otherwise.
bool dynamicsAgree();

}  // namespace modyn::bench
