// Workspace sampling (issue 11's measure of its scaling): the UR5's tool0
// position workspace from 10^6 joint-space samples at resolution 32, on one
// thread and on two (real time: the work is spread over threads). The counters
// are each phase's wall time (WorkspaceResult::phase_seconds) of the last
// iteration, and the volume, which must be the same on both.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "modyn/analysis/workspace.hpp"
#include "modyn/io/urdf.hpp"
#include "modyn/modyn.hpp"

namespace modyn::bench {

namespace {

void ur5Workspace(benchmark::State& state) {
  static const std::unique_ptr<Manipulator> robot =
      loadUrdf(std::string(MODYN_SHARED_DIR) + "/robots/ur5.urdf");
  WorkspaceOptions o;
  o.samples = 1'000'000;
  o.resolution = 32;
  o.threads = static_cast<int>(state.range(0));
  WorkspaceResult r;
  for (auto _ : state) {
    r = sampleWorkspace(robot->model(), "tool0", o);
    benchmark::DoNotOptimize(r.volume);
  }
  state.counters["volume_m3"] = r.volume;
  state.counters["sampling_s"] = r.phase_seconds.sampling;
  state.counters["binning_s"] = r.phase_seconds.binning;
  state.counters["expansion_s"] = r.phase_seconds.expansion;
  state.counters["manipulability_s"] = r.phase_seconds.manipulability;
}

}  // namespace

BENCHMARK(ur5Workspace)
    ->Name("Workspace_Ur5_1e6Samples_Threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

}  // namespace modyn::bench
