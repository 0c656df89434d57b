// modyn's side of the kinematics benchmarks: tool pose (partial FK), FK of all
// bodies, and the tool Jacobian including its kinematics from q.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "bench_common.hpp"
#include "modyn/modyn.hpp"

namespace modyn::bench {

namespace {

struct ModynCase {
  std::unique_ptr<Manipulator> robot;
  std::unique_ptr<Data> data;
  int tool = 0;
  std::vector<VectorX> q;  // the shared configurations in modyn's q order
};

ModynCase& modynCase(const BenchRobot& r) {
  static std::map<std::string, ModynCase> cases;
  auto it = cases.find(r.name);
  if (it != cases.end()) return it->second;
  ModynCase c;
  c.robot = loadUrdf(r.urdf);
  const Model& m = c.robot->model();
  c.data = std::make_unique<Data>(m);
  c.tool = m.frameId(r.tool);
  if (static_cast<size_t>(m.nq) != r.joints.size())
    throw std::runtime_error(r.name + ": modyn has " + std::to_string(m.nq) + " coordinates, the URDF " +
                             std::to_string(r.joints.size()) + " moving joints");
  for (const auto& qs : r.q) {
    VectorX q(m.nq);
    for (size_t k = 0; k < r.joints.size(); ++k) q(m.idx_q[m.jointId(r.joints[k])]) = qs[k];
    c.q.push_back(q);
  }
  return cases.emplace(r.name, std::move(c)).first->second;
}

void toolPose(benchmark::State& state, const BenchRobot* r) {
  ModynCase& c = modynCase(*r);
  const Model& m = c.robot->model();
  int k = 0;
  for (auto _ : state) {
    const Transform& T = framePlacement(m, *c.data, c.q[k], c.tool);
    benchmark::DoNotOptimize(&T);
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void allBodies(benchmark::State& state, const BenchRobot* r) {
  ModynCase& c = modynCase(*r);
  const Model& m = c.robot->model();
  int k = 0;
  for (auto _ : state) {
    forwardKinematics(m, *c.data, c.q[k]);
    benchmark::DoNotOptimize(c.data->oMi.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void allBodiesAndTool(benchmark::State& state, const BenchRobot* r) {
  ModynCase& c = modynCase(*r);
  const Model& m = c.robot->model();
  int k = 0;
  for (auto _ : state) {
    forwardKinematics(m, *c.data, c.q[k]);
    const Transform& T = updateFramePlacement(m, *c.data, c.tool);
    benchmark::DoNotOptimize(&T);
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void jacobian(benchmark::State& state, const BenchRobot* r) {
  ModynCase& c = modynCase(*r);
  const Model& m = c.robot->model();
  int k = 0;
  for (auto _ : state) {
    const Matrix6X& J = computeFrameJacobian(m, *c.data, c.q[k], c.tool);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

}  // namespace

ToolResult modynTool(const BenchRobot& r, int config) {
  ModynCase& c = modynCase(r);
  const Model& m = c.robot->model();
  ToolResult out;
  const Transform T = framePlacement(m, *c.data, c.q[config], c.tool);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.pose[3 * i + j] = T.R(i, j);
    out.pose[9 + i] = T.p(i);
  }
  const Matrix6X& J = computeFrameJacobian(m, *c.data, c.q[config], c.tool);
  const size_t n = r.joints.size();
  out.jacobian.assign(6 * n, 0.0);
  for (size_t k = 0; k < n; ++k)
    for (int row = 0; row < 6; ++row) out.jacobian[row * n + k] = J(row, m.idx_v[m.jointId(r.joints[k])]);
  return out;
}

void registerModynKinematics() {
  for (const BenchRobot& r : benchRobots()) {
    benchmark::RegisterBenchmark(("ToolPose/" + r.name + "/modyn_framePlacement").c_str(), toolPose, &r);
    benchmark::RegisterBenchmark(("ToolPose/" + r.name + "/modyn_forwardKinematics_all").c_str(), allBodies, &r);
    benchmark::RegisterBenchmark(("ToolPose/" + r.name + "/modyn_forwardKinematics_all+tool").c_str(),
                                 allBodiesAndTool, &r);
    benchmark::RegisterBenchmark(("Jacobian/" + r.name + "/modyn_computeFrameJacobian").c_str(), jacobian, &r);
  }
}

}  // namespace modyn::bench
