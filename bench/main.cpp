// modyn_bench: kinematics of modyn, KDL and MuJoCo on the same robots and the
// same configurations, and modyn's re-initialisation. Before timing anything,
// checks that the three libraries compute the same tool pose and Jacobian.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <exception>

#include "bench_common.hpp"

namespace {

using namespace modyn::bench;

double maxDiff(const ToolResult& a, const ToolResult& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.pose.size(); ++i) d = std::max(d, std::abs(a.pose[i] - b.pose[i]));
  if (a.jacobian.size() != b.jacobian.size()) return INFINITY;
  for (size_t i = 0; i < a.jacobian.size(); ++i) d = std::max(d, std::abs(a.jacobian[i] - b.jacobian[i]));
  return d;
}

// All libraries agree to 1e-9 on every configuration, or we do not benchmark.
bool crossCheck() {
  bool ok = true;
  for (const BenchRobot& r : benchRobots()) {
    double dk = 0.0, dm = 0.0;
    for (int k = 0; k < kConfigurations; ++k) {
      const ToolResult mo = modynTool(r, k);
      dk = std::max(dk, maxDiff(mo, kdlTool(r, k)));
      dm = std::max(dm, maxDiff(mo, mujocoTool(r, k)));
    }
    std::printf("cross-check %-6s (%d configurations): max |modyn - KDL| = %.2e, max |modyn - MuJoCo| = %.2e\n",
                r.name.c_str(), kConfigurations, dk, dm);
    ok = ok && dk < 1e-9 && dm < 1e-9;
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (!crossCheck()) {
      std::fprintf(stderr, "modyn_bench: the libraries disagree on the tool pose or Jacobian; not benchmarking\n");
      return 1;
    }
    registerModynKinematics();
    registerKdlKinematics();
    registerMujocoKinematics();
    registerModynReinit();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "modyn_bench: %s\n", e.what());
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
