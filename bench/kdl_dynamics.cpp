// KDL's side of the dynamics benchmarks (own translation unit: Debian's KDL is
// built for 16-byte Eigen alignment). Serial robots: the chain root -> tool
// (every joint), ChainIdSolver_RNE::CartToJnt, ChainDynParam::JntToMass and
// ChainFdSolver_RNE::CartToJnt. solo12 is a tree: KDL 1.5 has TreeIdSolver_RNE
// but no tree mass matrix or forward dynamics, so only RNEA is timed for it.
#include <benchmark/benchmark.h>

#include <exception>
#include <map>
#include <memory>
#include <stdexcept>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>

#include "bench_dynamics.hpp"
#include "support/kdl_from_urdf.hpp"

namespace modyn::bench {

namespace {

struct KdlDynCase {
  bool serial = false;
  KDL::Tree tree;
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainIdSolver_RNE> rne;
  std::unique_ptr<KDL::ChainDynParam> dyn;
  std::unique_ptr<KDL::ChainFdSolver_RNE> fd;
  std::unique_ptr<KDL::TreeIdSolver_RNE> tree_rne;
  KDL::Wrenches fext;
  KDL::WrenchMap tree_fext;
  std::vector<int> column;  // KDL coordinate k is BenchRobot joint column[k]
  std::vector<KDL::JntArray> q, v, a, tau;
};

const KDL::Vector kGravity(0, 0, -9.81);

KdlDynCase& kdlDynCase(const BenchRobot& r) {
  static std::map<std::string, KdlDynCase> cases;
  auto it = cases.find(r.name);
  if (it != cases.end()) return it->second;
  KdlDynCase& c = cases[r.name];
  c.tree = kdltest::treeFromUrdfFile(r.urdf);
  const KDL::Chain chain = kdltest::chainToTip(c.tree, r.tool);
  c.serial = std::abs(kdltest::chainMass(chain) - kdltest::treeMass(c.tree)) < 1e-12 &&
             chain.getNrOfJoints() == c.tree.getNrOfJoints();
  auto columnOf = [&](const std::string& name) {
    for (size_t k = 0; k < r.joints.size(); ++k)
      if (r.joints[k] == name) return static_cast<int>(k);
    throw std::runtime_error(r.name + ": KDL joint '" + name + "' unknown");
  };
  if (c.serial) {
    c.chain = chain;
    c.rne = std::make_unique<KDL::ChainIdSolver_RNE>(c.chain, kGravity);
    c.dyn = std::make_unique<KDL::ChainDynParam>(c.chain, kGravity);
    c.fd = std::make_unique<KDL::ChainFdSolver_RNE>(c.chain, kGravity);
    c.fext.assign(c.chain.getNrOfSegments(), KDL::Wrench::Zero());
    for (const std::string& name : kdltest::chainJointNames(c.chain)) c.column.push_back(columnOf(name));
  } else {
    c.tree_rne = std::make_unique<KDL::TreeIdSolver_RNE>(c.tree, kGravity);
    c.column.assign(c.tree.getNrOfJoints(), -1);
    for (const auto& [seg_name, element] : c.tree.getSegments()) {
      const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
      if (j.getType() != KDL::Joint::Fixed) c.column[GetTreeElementQNr(element)] = columnOf(j.getName());
    }
  }
  if (c.column.size() != r.joints.size()) throw std::runtime_error(r.name + ": KDL has a different joint count");
  auto toKdl = [&](const std::vector<double>& x) {
    KDL::JntArray y(static_cast<unsigned>(x.size()));
    for (size_t k = 0; k < c.column.size(); ++k) y(k) = x[c.column[k]];
    return y;
  };
  for (int k = 0; k < kConfigurations; ++k) {
    const DynamicsState& s = dynamicsState(r, k);
    c.q.push_back(toKdl(r.q[k]));
    c.v.push_back(toKdl(s.v));
    c.a.push_back(toKdl(s.a));
    c.tau.push_back(toKdl(s.tau));
  }
  return c;
}

KdlDynCase* setUp(benchmark::State& state, const char* robot) {
  try {
    if (!dynamicsAgree()) {
      state.SkipWithError("libraries disagree on the dynamics (see the cross-check)");
      return nullptr;
    }
    return &kdlDynCase(dynamicsRobot(robot));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void benchRne(benchmark::State& state, const char* robot) {
  KdlDynCase* c = setUp(state, robot);
  if (c == nullptr) return;
  KDL::JntArray tau(static_cast<unsigned>(c->column.size()));
  int k = 0;
  for (auto _ : state) {
    if (c->serial)
      c->rne->CartToJnt(c->q[k], c->v[k], c->a[k], c->fext, tau);
    else
      c->tree_rne->CartToJnt(c->q[k], c->v[k], c->a[k], c->tree_fext, tau);
    benchmark::DoNotOptimize(tau.data.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void benchMass(benchmark::State& state, const char* robot) {
  KdlDynCase* c = setUp(state, robot);
  if (c == nullptr) return;
  KDL::JntSpaceInertiaMatrix M(static_cast<unsigned>(c->column.size()));
  int k = 0;
  for (auto _ : state) {
    c->dyn->JntToMass(c->q[k], M);
    benchmark::DoNotOptimize(M.data.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

void benchFd(benchmark::State& state, const char* robot) {
  KdlDynCase* c = setUp(state, robot);
  if (c == nullptr) return;
  KDL::JntArray ddq(static_cast<unsigned>(c->column.size()));
  int k = 0;
  for (auto _ : state) {
    c->fd->CartToJnt(c->q[k], c->v[k], c->tau[k], c->fext, ddq);
    benchmark::DoNotOptimize(ddq.data.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kConfigurations;
  }
}

const bool registered = [] {
  for (const char* r : kDynamicsRobotNames) {
    const std::string n = r;
    if (n == "solo12") {
      benchmark::RegisterBenchmark(("RNEA/" + n + "/kdl_TreeIdSolver_RNE").c_str(), benchRne, r);
      continue;
    }
    benchmark::RegisterBenchmark(("RNEA/" + n + "/kdl_ChainIdSolver_RNE").c_str(), benchRne, r);
    benchmark::RegisterBenchmark(("CRBA/" + n + "/kdl_ChainDynParam_JntToMass").c_str(), benchMass, r);
    benchmark::RegisterBenchmark(("ABA/" + n + "/kdl_ChainFdSolver_RNE").c_str(), benchFd, r);
  }
  return true;
}();

}  // namespace

DynamicsResult kdlDynamics(const BenchRobot& r, int config) {
  KdlDynCase& c = kdlDynCase(r);
  const unsigned n = static_cast<unsigned>(c.column.size());
  DynamicsResult out;
  KDL::JntArray tau(n);
  const int rc = c.serial ? c.rne->CartToJnt(c.q[config], c.v[config], c.a[config], c.fext, tau)
                          : c.tree_rne->CartToJnt(c.q[config], c.v[config], c.a[config], c.tree_fext, tau);
  if (rc < 0) throw std::runtime_error(r.name + ": KDL RNE failed");
  out.tau.assign(n, 0.0);
  for (unsigned k = 0; k < n; ++k) out.tau[c.column[k]] = tau(k);
  if (!c.serial) return out;
  KDL::JntSpaceInertiaMatrix M(n);
  if (c.dyn->JntToMass(c.q[config], M) < 0) throw std::runtime_error(r.name + ": KDL JntToMass failed");
  KDL::JntArray ddq(n);
  if (c.fd->CartToJnt(c.q[config], c.v[config], c.tau[config], c.fext, ddq) < 0)
    throw std::runtime_error(r.name + ": KDL ChainFdSolver_RNE failed");
  out.M.assign(n * n, 0.0);
  out.ddq.assign(n, 0.0);
  for (unsigned i = 0; i < n; ++i) {
    out.ddq[c.column[i]] = ddq(i);
    for (unsigned j = 0; j < n; ++j) out.M[c.column[i] * n + c.column[j]] = M(i, j);
  }
  return out;
}

}  // namespace modyn::bench
