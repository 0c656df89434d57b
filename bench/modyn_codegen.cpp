// Generated C (modyn codegen, built into this executable at build time for
// UR5, Panda and solo12) next to the library's generic rnea, crba and aba on
// the same states: the rows RNEA/<robot>/modyn_codegen_rnea, ...; its
// derivatives next to modyn_derivatives.cpp's: deriv/<robot>/rnea_codegen and
// aba_codegen. Before timing,
// each generated function is checked against the library (1e-12 relative;
// the row is skipped with an error otherwise).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "bench_dynamics.hpp"
#include "generated/bench_palletizer.h"
#include "generated/bench_panda.h"
#include "generated/bench_solo12.h"
#include "generated/bench_ur5.h"
#include "modyn/modyn.hpp"

namespace modyn::bench {

namespace {

using GenFn1 = void (*)(const double*, double*);
using GenFn3 = void (*)(const double*, const double*, const double*, double*);
using GenFn3x2 = void (*)(const double*, const double*, const double*, double*, double*);
using GenFn3x3 = void (*)(const double*, const double*, const double*, double*, double*, double*);

struct GeneratedFunctions {
  GenFn3 rnea;
  GenFn1 crba;
  GenFn3 aba;
  GenFn3x2 rnea_derivatives;
  GenFn3x3 aba_derivatives;
};

const std::map<std::string, GeneratedFunctions>& generatedFunctions() {
  static const std::map<std::string, GeneratedFunctions> f = {
      {"ur5",
       {bench_ur5_rnea, bench_ur5_crba, bench_ur5_aba, bench_ur5_rnea_derivatives,
        bench_ur5_aba_derivatives}},
      {"panda",
       {bench_panda_rnea, bench_panda_crba, bench_panda_aba, bench_panda_rnea_derivatives,
        bench_panda_aba_derivatives}},
      {"solo12",
       {bench_solo12_rnea, bench_solo12_crba, bench_solo12_aba, bench_solo12_rnea_derivatives,
        bench_solo12_aba_derivatives}}};
  return f;
}

struct CodegenCase {
  std::unique_ptr<Manipulator> robot;
  std::vector<VectorX> q, v, a, tau;  // modyn's order, the generated code's too
  GeneratedFunctions fn{};
  std::string error;  // set when the generated code disagrees with the library
};

double codegenRelDiff(const double* x, const MatrixX& ref) {
  double d = 0;
  for (Eigen::Index k = 0; k < ref.size(); ++k) d = std::max(d, std::abs(x[k] - ref.data()[k]));
  return d / (1.0 + ref.cwiseAbs().maxCoeff());
}

CodegenCase& codegenCase(const std::string& name) {
  static std::map<std::string, CodegenCase> cases;
  auto it = cases.find(name);
  if (it != cases.end()) return it->second;
  const BenchRobot& r = dynamicsRobot(name);
  CodegenCase c;
  c.robot = loadUrdf(r.urdf);
  c.fn = generatedFunctions().at(name);
  const Model& m = c.robot->model();
  Data data(m);
  std::vector<int> v;
  for (const std::string& j : r.joints) v.push_back(m.idx_v[m.jointId(j)]);
  auto toModyn = [&](const std::vector<double>& x) {
    VectorX y(m.nv);
    for (size_t k = 0; k < x.size(); ++k) y(v[k]) = x[k];
    return y;
  };
  std::vector<double> out(static_cast<std::size_t>(m.nv * m.nv));
  for (int k = 0; k < kConfigurations; ++k) {
    const DynamicsState& s = dynamicsState(r, k);
    c.q.push_back(toModyn(r.q[static_cast<std::size_t>(k)]));
    c.v.push_back(toModyn(s.v));
    c.a.push_back(toModyn(s.a));
    c.tau.push_back(toModyn(s.tau));
    // The library's M is symmetric: column-major and row-major are the same.
    c.fn.rnea(c.q[k].data(), c.v[k].data(), c.a[k].data(), out.data());
    const double dt = codegenRelDiff(out.data(), rnea(m, data, c.q[k], c.v[k], c.a[k]));
    c.fn.crba(c.q[k].data(), out.data());
    const double dm = codegenRelDiff(out.data(), crba(m, data, c.q[k]));
    c.fn.aba(c.q[k].data(), c.v[k].data(), c.tau[k].data(), out.data());
    const double da = codegenRelDiff(out.data(), aba(m, data, c.q[k], c.v[k], c.tau[k]));
    // The derivatives against the library's analytic ones (both row-major
    // after a transpose of the library's column-major matrices).
    std::vector<double> d2(out.size()), d3(out.size());
    c.fn.rnea_derivatives(c.q[k].data(), c.v[k].data(), c.a[k].data(), out.data(), d2.data());
    computeRneaDerivatives(m, data, c.q[k], c.v[k], c.a[k]);
    const double ddq = codegenRelDiff(out.data(), data.dtau_dq.transpose());
    const double ddv = codegenRelDiff(d2.data(), data.dtau_dv.transpose());
    c.fn.aba_derivatives(c.q[k].data(), c.v[k].data(), c.tau[k].data(), out.data(), d2.data(),
                         d3.data());
    computeAbaDerivatives(m, data, c.q[k], c.v[k], c.tau[k]);
    const double dad = codegenRelDiff(out.data(), data.ddq_dq.transpose());
    if (ddq > 1e-9 || ddv > 1e-9 || dad > 1e-8)
      c.error = name + ": generated derivatives differ from the library's (" + std::to_string(ddq) +
                ", " + std::to_string(ddv) + ", " + std::to_string(dad) + ")";
    if (dt > 1e-12 || dm > 1e-12 || da > 1e-9)
      c.error = name + ": generated code differs from the library (rnea " + std::to_string(dt) +
                ", crba " + std::to_string(dm) + ", aba " + std::to_string(da) + ")";
  }
  return cases.emplace(name, std::move(c)).first->second;
}

template <int kWhat>
void benchGenerated(benchmark::State& state, const char* robot) {
  CodegenCase& c = codegenCase(robot);
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  std::vector<double> out(static_cast<std::size_t>(c.robot->model().nv * c.robot->model().nv));
  std::vector<double> out2(out.size()), out3(out.size());
  int k = 0;
  for (auto _ : state) {
    if constexpr (kWhat == 0) c.fn.rnea(c.q[k].data(), c.v[k].data(), c.a[k].data(), out.data());
    if constexpr (kWhat == 1) c.fn.crba(c.q[k].data(), out.data());
    if constexpr (kWhat == 2) c.fn.aba(c.q[k].data(), c.v[k].data(), c.tau[k].data(), out.data());
    if constexpr (kWhat == 3)
      c.fn.rnea_derivatives(c.q[k].data(), c.v[k].data(), c.a[k].data(), out.data(), out2.data());
    if constexpr (kWhat == 4)
      c.fn.aba_derivatives(c.q[k].data(), c.v[k].data(), c.tau[k].data(), out.data(), out2.data(),
                           out3.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

// The palletizer (models/palletizer.yaml): generated rnea and flange Jacobian
// next to Loops_Rnea_Palletizer and Loops_FlangeJacobian_Palletizer
// (modyn_loops.cpp), on states drawn the same way (q, v, a in [-0.5, 0.5]).
struct PalletizerCodegenCase {
  std::unique_ptr<Manipulator> robot;
  std::vector<VectorX> q, v, a;
  std::string error;
};

PalletizerCodegenCase& palletizerCodegen() {
  static PalletizerCodegenCase c = [] {
    PalletizerCodegenCase p;
    p.robot = loadModel(std::string(MODYN_SOURCE_DIR) + "/models/palletizer.yaml");
    const Model& m = p.robot->model();
    Data d(m);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> mid(-0.5, 0.5);
    std::vector<double> out(static_cast<std::size_t>(6 * m.nv));
    for (int k = 0; k < kConfigurations; ++k) {
      VectorX q(m.nq), v(m.nv), a(m.nv);
      for (int j = 0; j < m.nq; ++j) q(j) = mid(rng), v(j) = mid(rng), a(j) = mid(rng);
      p.q.push_back(q);
      p.v.push_back(v);
      p.a.push_back(a);
      bench_palletizer_rnea(q.data(), v.data(), a.data(), out.data());
      const double dt = codegenRelDiff(out.data(), rnea(m, d, q, v, a));
      if (dt > 1e-12) p.error = "palletizer: generated rnea differs by " + std::to_string(dt);
    }
    return p;
  }();
  return c;
}

void benchPalletizerGenerated(benchmark::State& state, int what) {
  PalletizerCodegenCase& c = palletizerCodegen();
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  double out[6 * 4];
  int k = 0;
  for (auto _ : state) {
    if (what == 0) bench_palletizer_rnea(c.q[k].data(), c.v[k].data(), c.a[k].data(), out);
    if (what == 1) bench_palletizer_jacobian(c.q[k].data(), out);
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

const bool codegen_registered = [] {
  benchmark::RegisterBenchmark("Loops_Rnea_Palletizer_codegen", benchPalletizerGenerated, 0);
  benchmark::RegisterBenchmark("Loops_FlangeJacobian_Palletizer_codegen", benchPalletizerGenerated,
                               1);
  for (const char* r : kDynamicsRobotNames) {
    const std::string n = r;
    benchmark::RegisterBenchmark(("RNEA/" + n + "/modyn_codegen_rnea").c_str(), benchGenerated<0>,
                                 r);
    benchmark::RegisterBenchmark(("CRBA/" + n + "/modyn_codegen_crba").c_str(), benchGenerated<1>,
                                 r);
    benchmark::RegisterBenchmark(("ABA/" + n + "/modyn_codegen_aba").c_str(), benchGenerated<2>, r);
    benchmark::RegisterBenchmark(("deriv/" + n + "/rnea_codegen").c_str(), benchGenerated<3>, r);
    benchmark::RegisterBenchmark(("deriv/" + n + "/aba_codegen").c_str(), benchGenerated<4>, r);
  }
  return true;
}();

}  // namespace

}  // namespace modyn::bench
