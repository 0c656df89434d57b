// Derivatives of the dynamics: the analytic computeRneaDerivatives and
// computeAbaDerivatives next to central finite differences of rnea and aba
// (2 nv calls for d / d q, on the configuration manifold, and 2 nv for d / d v;
// aba's also 2 nv for d / d tau), on the five shared robots with a fixed base
// and on solo12 floating. Rows "deriv/<robot>/...": run with
// --benchmark_filter=deriv. Nothing allocates inside the timed loops.
#include <benchmark/benchmark.h>

#include <exception>
#include <map>
#include <memory>
#include <random>

#include "modyn/modyn.hpp"

namespace modyn::bench {

namespace {

constexpr int kDerivStates = 16;
constexpr double kDerivStep = 1e-6;

struct DerivCase {
  std::unique_ptr<Manipulator> robot;
  std::unique_ptr<Data> data;
  std::vector<VectorX> q, v, a, tau;
  VectorX e, qp, qm, vp, vm, plus;  // finite-difference workspace
  MatrixX fd_q, fd_v, fd_x;
};

DerivCase& derivCase(const std::string& name) {
  static std::map<std::string, DerivCase> cases;
  auto it = cases.find(name);
  if (it != cases.end()) return it->second;
  DerivCase c;
  const bool floating = name.ends_with("_floating");
  const std::string file = floating ? name.substr(0, name.size() - 9) : name;
  c.robot = loadModel(std::string(MODYN_SHARED_DIR) + "/robots/" + file + ".urdf",
                      {.floating_base = floating});
  const Model& m = c.robot->model();
  c.data = std::make_unique<Data>(m);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < kDerivStates; ++k) {
    c.q.push_back(randomConfiguration(m, rng));
    c.v.emplace_back(VectorX::NullaryExpr(m.nv, [&] { return u(rng); }));
    c.a.emplace_back(VectorX::NullaryExpr(m.nv, [&] { return u(rng); }));
    c.tau.push_back(rnea(m, *c.data, c.q.back(), c.v.back(), c.a.back()));
  }
  c.e = VectorX::Zero(m.nv);
  c.qp = c.qm = VectorX::Zero(m.nq);
  c.vp = c.vm = c.plus = VectorX::Zero(m.nv);
  c.fd_q = c.fd_v = c.fd_x = MatrixX::Zero(m.nv, m.nv);
  computeAbaDerivatives(m, *c.data, c.q[0], c.v[0], c.tau[0]);  // sizes the workspace
  return cases.emplace(name, std::move(c)).first->second;
}

// Central differences of f over q (tangent) and v, and x when with_x, into c.fd_*.
template <class F>
void derivCentral(const Model& m, DerivCase& c, int k, bool with_x, F f) {
  const double h = kDerivStep;
  const VectorX& x = with_x ? c.tau[k] : c.a[k];
  for (int j = 0; j < m.nv; ++j) {
    c.e.setZero();
    c.e(j) = h;
    integrateInto(m, c.q[k], c.e, 1.0, c.qp);
    integrateInto(m, c.q[k], c.e, -1.0, c.qm);
    c.plus = f(c.qp, c.v[k], x);
    c.fd_q.col(j) = (c.plus - f(c.qm, c.v[k], x)) / (2 * h);
    c.vp = c.v[k] + c.e;
    c.vm = c.v[k] - c.e;
    c.plus = f(c.q[k], c.vp, x);
    c.fd_v.col(j) = (c.plus - f(c.q[k], c.vm, x)) / (2 * h);
    if (!with_x) continue;
    c.vp = x + c.e;
    c.vm = x - c.e;
    c.plus = f(c.q[k], c.v[k], c.vp);
    c.fd_x.col(j) = (c.plus - f(c.q[k], c.v[k], c.vm)) / (2 * h);
  }
}

DerivCase* derivSetUp(benchmark::State& state, const std::string& robot) {
  try {
    return &derivCase(robot);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void benchRneaDerivatives(benchmark::State& state, const std::string& robot) {
  DerivCase* c = derivSetUp(state, robot);
  if (c == nullptr) return;
  const Model& m = c->robot->model();
  int k = 0;
  for (auto _ : state) {
    const MatrixX& d = computeRneaDerivatives(m, *c->data, c->q[k], c->v[k], c->a[k]);
    benchmark::DoNotOptimize(d.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kDerivStates;
  }
}

void benchRneaFiniteDifferences(benchmark::State& state, const std::string& robot) {
  DerivCase* c = derivSetUp(state, robot);
  if (c == nullptr) return;
  const Model& m = c->robot->model();
  Data& d = *c->data;
  int k = 0;
  for (auto _ : state) {
    derivCentral(m, *c, k, false,
                 [&](const VectorX& q, const VectorX& v, const VectorX& a) -> const VectorX& {
                   return rnea(m, d, q, v, a);
                 });
    benchmark::DoNotOptimize(c->fd_q.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kDerivStates;
  }
}

void benchAbaDerivatives(benchmark::State& state, const std::string& robot) {
  DerivCase* c = derivSetUp(state, robot);
  if (c == nullptr) return;
  const Model& m = c->robot->model();
  int k = 0;
  for (auto _ : state) {
    const MatrixX& d = computeAbaDerivatives(m, *c->data, c->q[k], c->v[k], c->tau[k]);
    benchmark::DoNotOptimize(d.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kDerivStates;
  }
}

void benchAbaFiniteDifferences(benchmark::State& state, const std::string& robot) {
  DerivCase* c = derivSetUp(state, robot);
  if (c == nullptr) return;
  const Model& m = c->robot->model();
  Data& d = *c->data;
  int k = 0;
  for (auto _ : state) {
    derivCentral(m, *c, k, true,
                 [&](const VectorX& q, const VectorX& v, const VectorX& tau) -> const VectorX& {
                   return aba(m, d, q, v, tau);
                 });
    benchmark::DoNotOptimize(c->fd_q.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kDerivStates;
  }
}

const bool deriv_registered = [] {
  for (const std::string r :
       {"ur5", "panda", "iiwa14", "solo12", "romeo_small", "solo12_floating"}) {
    benchmark::RegisterBenchmark(("deriv/" + r + "/rnea_analytic").c_str(), benchRneaDerivatives,
                                 r);
    benchmark::RegisterBenchmark(("deriv/" + r + "/rnea_central_fd").c_str(),
                                 benchRneaFiniteDifferences, r);
    benchmark::RegisterBenchmark(("deriv/" + r + "/aba_analytic").c_str(), benchAbaDerivatives, r);
    benchmark::RegisterBenchmark(("deriv/" + r + "/aba_central_fd").c_str(),
                                 benchAbaFiniteDifferences, r);
  }
  return true;
}();

}  // namespace

}  // namespace modyn::bench
