// modyn's batch evaluation and worst-case latency (issue 14, item 6):
//   modyn/batch_rnea/<robot>/threads:T  10^5 RNEA states per iteration on T threads
//                                       (BatchEvaluator), next to the same states in a
//                                       plain loop with one Data (modyn/loop_rnea)
//   modyn/latency_rnea/<robot>          one call timed at a time over MODYN_BENCH_CALLS
//                                       calls (default 10^6): median, 99th, 99.9th
//                                       percentile and maximum, ns (steady_clock;
//                                       the timer's own cost is reported too)
// Static registration, as bench_dynamics.cpp.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>

#include "bench_dynamics.hpp"
#include "modyn/algorithms/batch.hpp"
#include "modyn/modyn.hpp"

namespace modyn::bench {

namespace {

constexpr Eigen::Index kBatchStates = 100'000;

struct BatchCase {
  std::unique_ptr<Manipulator> robot;
  MatrixX Q, V, A;
};

BatchCase& batchCase(const std::string& name) {
  static std::map<std::string, BatchCase> cases;
  auto it = cases.find(name);
  if (it != cases.end()) return it->second;
  BatchCase c;
  c.robot = loadUrdf(dynamicsRobot(name).urdf);
  const Model& m = c.robot->model();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  c.Q.resize(m.nq, kBatchStates);
  c.V.resize(m.nv, kBatchStates);
  c.A.resize(m.nv, kBatchStates);
  for (Eigen::Index k = 0; k < kBatchStates; ++k) {
    c.Q.col(k) = randomConfiguration(m, rng);
    for (Eigen::Index i = 0; i < m.nv; ++i) {
      c.V(i, k) = u(rng);
      c.A(i, k) = u(rng);
    }
  }
  return cases.emplace(name, std::move(c)).first->second;
}

void benchBatchRnea(benchmark::State& state, const char* robot) {
  BatchCase& c = batchCase(robot);
  BatchEvaluator batch(c.robot->model(), static_cast<int>(state.range(0)));
  MatrixX tau;
  for (auto _ : state) {
    batch.rnea(c.Q, c.V, c.A, tau);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatchStates);
  state.counters["threads"] = static_cast<double>(batch.threads());
}

void benchLoopRnea(benchmark::State& state, const char* robot) {
  BatchCase& c = batchCase(robot);
  const Model& m = c.robot->model();
  Data d(m);
  MatrixX tau(m.nv, kBatchStates);
  for (auto _ : state) {
    for (Eigen::Index k = 0; k < kBatchStates; ++k)
      tau.col(k) = rnea(m, d, c.Q.col(k), c.V.col(k), c.A.col(k));
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatchStates);
}

long latencyCalls() {
  const char* env = std::getenv("MODYN_BENCH_CALLS");
  const long n = env != nullptr ? std::atol(env) : 1'000'000L;
  return n > 0 ? n : 1'000'000L;
}

// One call at a time, each timed: the tail a control loop meets.
void benchLatencyRnea(benchmark::State& state, const char* robot) {
  BatchCase& c = batchCase(robot);
  const Model& m = c.robot->model();
  Data d(m);
  const long calls = latencyCalls();
  std::vector<double> ns(static_cast<std::size_t>(calls));
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    for (long k = 0; k < calls; ++k) {
      const Eigen::Index s = k % kBatchStates;
      const auto t0 = Clock::now();
      const VectorX& tau = rnea(m, d, c.Q.col(s), c.V.col(s), c.A.col(s));
      benchmark::DoNotOptimize(tau.data());
      const auto t1 = Clock::now();
      ns[static_cast<std::size_t>(k)] = std::chrono::duration<double, std::nano>(t1 - t0).count();
    }
  }
  // The timer alone, the same way.
  std::vector<double> empty(10'000);
  for (double& e : empty) {
    const auto t0 = Clock::now();
    benchmark::ClobberMemory();
    e = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
  }
  auto quantile = [](std::vector<double>& x, double p) {
    const auto i = static_cast<std::size_t>(p * static_cast<double>(x.size() - 1));
    std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(i), x.end());
    return x[i];
  };
  state.counters["calls"] = static_cast<double>(calls);
  state.counters["median_ns"] = quantile(ns, 0.5);
  state.counters["p99_ns"] = quantile(ns, 0.99);
  state.counters["p99.9_ns"] = quantile(ns, 0.999);
  state.counters["max_ns"] = *std::max_element(ns.begin(), ns.end());
  state.counters["timer_ns"] = quantile(empty, 0.5);
}

const bool kRegistered = [] {
  for (const char* robot : kDynamicsRobotNames) {
    const std::string r = robot;
    benchmark::RegisterBenchmark(("modyn/batch_rnea/" + r).c_str(), benchBatchRnea, robot)
        ->ArgName("threads")
        ->Arg(1)
        ->Arg(2)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("modyn/loop_rnea/" + r).c_str(), benchLoopRnea, robot)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("modyn/latency_rnea/" + r).c_str(), benchLatencyRnea, robot)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace

}  // namespace modyn::bench
