// modyn's side of the dynamics benchmarks: rnea(q, v, a), crba(q), aba(q, v, tau)
// and forwardDynamicsCholesky(q, v, tau), each including its kinematics from q.
#include <benchmark/benchmark.h>

#include <exception>
#include <map>
#include <memory>

#include "bench_dynamics.hpp"
#include "modyn/modyn.hpp"

namespace modyn::bench {

namespace {

struct ModynDynCase {
  std::unique_ptr<Manipulator> robot;
  std::unique_ptr<Data> data;
  std::vector<int> v;                 // modyn v index of BenchRobot joint k
  std::vector<VectorX> q, dq, a, tau;  // the shared states in modyn's order
};

ModynDynCase& modynDynCase(const BenchRobot& r) {
  static std::map<std::string, ModynDynCase> cases;
  auto it = cases.find(r.name);
  if (it != cases.end()) return it->second;
  ModynDynCase c;
  c.robot = loadUrdf(r.urdf);
  const Model& m = c.robot->model();
  c.data = std::make_unique<Data>(m);
  if (static_cast<size_t>(m.nv) != r.joints.size() || m.nq != m.nv)
    throw std::runtime_error(r.name + ": modyn has " + std::to_string(m.nv) + " dofs, the URDF " +
                             std::to_string(r.joints.size()) + " moving joints");
  for (const std::string& j : r.joints) c.v.push_back(m.idx_v[m.jointId(j)]);
  auto toModyn = [&](const std::vector<double>& x) {
    VectorX y(m.nv);
    for (size_t k = 0; k < x.size(); ++k) y(c.v[k]) = x[k];
    return y;
  };
  for (int k = 0; k < kConfigurations; ++k) {
    const DynamicsState& s = dynamicsState(r, k);
    c.q.push_back(toModyn(r.q[k]));
    c.dq.push_back(toModyn(s.v));
    c.a.push_back(toModyn(s.a));
    c.tau.push_back(toModyn(s.tau));
  }
  return cases.emplace(r.name, std::move(c)).first->second;
}

// Set-up shared by the benchmarks: the cross-check, then the case.
ModynDynCase* setUp(benchmark::State& state, const char* robot) {
  try {
    if (!dynamicsAgree()) {
      state.SkipWithError("libraries disagree on the dynamics (see the cross-check)");
      return nullptr;
    }
    return &modynDynCase(dynamicsRobot(robot));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void benchRnea(benchmark::State& state, const char* robot) {
  ModynDynCase* c = setUp(state, robot);
  if (c == nullptr) return;
  const Model& m = c->robot->model();
  int k = 0;
  for (auto _ : state) {
    const VectorX& tau = rnea(m, *c->data, c->q[k], c->dq[k], c->a[k]);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void benchCrba(benchmark::State& state, const char* robot) {
  ModynDynCase* c = setUp(state, robot);
  if (c == nullptr) return;
  const Model& m = c->robot->model();
  int k = 0;
  for (auto _ : state) {
    const MatrixX& M = crba(m, *c->data, c->q[k]);
    benchmark::DoNotOptimize(M.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void benchAba(benchmark::State& state, const char* robot) {
  ModynDynCase* c = setUp(state, robot);
  if (c == nullptr) return;
  const Model& m = c->robot->model();
  int k = 0;
  for (auto _ : state) {
    const VectorX& ddq = aba(m, *c->data, c->q[k], c->dq[k], c->tau[k]);
    benchmark::DoNotOptimize(ddq.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void benchCholesky(benchmark::State& state, const char* robot) {
  ModynDynCase* c = setUp(state, robot);
  if (c == nullptr) return;
  const Model& m = c->robot->model();
  int k = 0;
  for (auto _ : state) {
    const VectorX& ddq = forwardDynamicsCholesky(m, *c->data, c->q[k], c->dq[k], c->tau[k]);
    benchmark::DoNotOptimize(ddq.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

const bool registered = [] {
  for (const char* r : kDynamicsRobotNames) {
    const std::string n = r;
    benchmark::RegisterBenchmark(("RNEA/" + n + "/modyn_rnea").c_str(), benchRnea, r);
    benchmark::RegisterBenchmark(("CRBA/" + n + "/modyn_crba").c_str(), benchCrba, r);
    benchmark::RegisterBenchmark(("ABA/" + n + "/modyn_aba").c_str(), benchAba, r);
    benchmark::RegisterBenchmark(("ABA/" + n + "/modyn_forwardDynamicsCholesky").c_str(), benchCholesky, r);
  }
  return true;
}();

}  // namespace

DynamicsResult modynDynamics(const BenchRobot& r, int config) {
  ModynDynCase& c = modynDynCase(r);
  const Model& m = c.robot->model();
  const size_t n = r.joints.size();
  DynamicsResult out;
  const VectorX tau = rnea(m, *c.data, c.q[config], c.dq[config], c.a[config]);
  const MatrixX M = crba(m, *c.data, c.q[config]);
  const VectorX ddq = aba(m, *c.data, c.q[config], c.dq[config], c.tau[config]);
  out.M.resize(n * n);
  for (size_t i = 0; i < n; ++i) {
    out.tau.push_back(tau(c.v[i]));
    out.ddq.push_back(ddq(c.v[i]));
    for (size_t j = 0; j < n; ++j) out.M[i * n + j] = M(c.v[i], c.v[j]);
  }
  return out;
}

}  // namespace modyn::bench
