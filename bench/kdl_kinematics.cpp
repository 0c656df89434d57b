// KDL's side of the kinematics benchmarks (kept in its own translation unit:
// Debian's KDL is built for 16-byte Eigen alignment). Chains from the URDF
// root to the tool, built by tests/support/kdl_from_urdf from urdfdom.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <stdexcept>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "bench_common.hpp"
#include "support/kdl_from_urdf.hpp"

namespace modyn::bench {

namespace {

struct KdlCase {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;
  std::vector<KDL::JntArray> q;  // the shared configurations in chain order
  std::vector<int> column;       // chain joint k is BenchRobot joint column[k]
};

KdlCase& kdlCase(const BenchRobot& r) {
  static std::map<std::string, KdlCase> cases;
  auto it = cases.find(r.name);
  if (it != cases.end()) return it->second;
  KdlCase& c = cases[r.name];
  c.chain = kdltest::chainToTip(kdltest::treeFromUrdfFile(r.urdf), r.tool);
  c.fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(c.chain);
  c.jac = std::make_unique<KDL::ChainJntToJacSolver>(c.chain);
  for (const std::string& name : kdltest::chainJointNames(c.chain)) {
    int col = -1;
    for (size_t k = 0; k < r.joints.size(); ++k)
      if (r.joints[k] == name) col = static_cast<int>(k);
    if (col < 0) throw std::runtime_error(r.name + ": KDL joint '" + name + "' unknown");
    c.column.push_back(col);
  }
  for (const auto& qs : r.q) {
    KDL::JntArray q(c.chain.getNrOfJoints());
    for (size_t k = 0; k < c.column.size(); ++k) q(k) = qs[c.column[k]];
    c.q.push_back(q);
  }
  return c;
}

void toolPose(benchmark::State& state, const BenchRobot* r) {
  KdlCase& c = kdlCase(*r);
  KDL::Frame F;
  int k = 0;
  for (auto _ : state) {
    c.fk->JntToCart(c.q[k], F);
    benchmark::DoNotOptimize(&F);
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void jacobian(benchmark::State& state, const BenchRobot* r) {
  KdlCase& c = kdlCase(*r);
  KDL::Jacobian J(c.chain.getNrOfJoints());
  int k = 0;
  for (auto _ : state) {
    c.jac->JntToJac(c.q[k], J);
    benchmark::DoNotOptimize(J.data.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

}  // namespace

ToolResult kdlTool(const BenchRobot& r, int config) {
  KdlCase& c = kdlCase(r);
  ToolResult out;
  KDL::Frame F;
  if (c.fk->JntToCart(c.q[config], F) < 0) throw std::runtime_error("KDL JntToCart failed");
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.pose[3 * i + j] = F.M(i, j);
    out.pose[9 + i] = F.p(i);
  }
  // KDL's Jacobian: reference point at the chain tip, base axes, rows [v; w].
  KDL::Jacobian J(c.chain.getNrOfJoints());
  if (c.jac->JntToJac(c.q[config], J) < 0) throw std::runtime_error("KDL JntToJac failed");
  const size_t n = r.joints.size();
  out.jacobian.assign(6 * n, 0.0);
  for (size_t k = 0; k < c.column.size(); ++k)
    for (int row = 0; row < 6; ++row) out.jacobian[row * n + c.column[k]] = J(row, k);
  return out;
}

void registerKdlKinematics() {
  for (const BenchRobot& r : benchRobots()) {
    benchmark::RegisterBenchmark(("ToolPose/" + r.name + "/kdl_ChainFkSolverPos_recursive").c_str(), toolPose, &r);
    benchmark::RegisterBenchmark(("Jacobian/" + r.name + "/kdl_ChainJntToJacSolver").c_str(), jacobian, &r);
  }
}

}  // namespace modyn::bench
