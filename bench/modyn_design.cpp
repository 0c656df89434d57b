// Task-based design (issue 13's measure): candidates evaluated per second by
// the enumeration of models/design/3dof_task.yaml (four tool positions of a
// 3-dof arm, fewest dof), on one thread and on two (real time). The counters
// are the distinct candidates and the candidates per second of the last run.
#include <benchmark/benchmark.h>

#include <string>

#include "modyn/design/design.hpp"
#include "modyn/modyn.hpp"

namespace modyn::bench {

namespace {

void designEnumeration(benchmark::State& state) {
  static const modular::Catalogue cat =
      modular::loadCatalogue(std::string(MODYN_SOURCE_DIR) + "/models/modules_catalog.yaml");
  static const design::Task task =
      design::loadTask(std::string(MODYN_SOURCE_DIR) + "/models/design/3dof_task.yaml");
  design::DesignOptions o;
  o.objective = design::parseObjective("dof");
  o.threads = static_cast<int>(state.range(0));
  design::DesignResult r;
  for (auto _ : state) {
    r = design::runDesign(cat, task, o);
    benchmark::DoNotOptimize(r.feasible);
  }
  state.counters["candidates"] = static_cast<double>(r.evaluations);
  state.counters["candidates_per_s"] = static_cast<double>(r.evaluations) / r.seconds;
}

}  // namespace

BENCHMARK(designEnumeration)
    ->Name("Design_3Dof_Enumeration_Threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace modyn::bench
