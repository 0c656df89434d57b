// KDL's side of the IK benchmark (own translation unit: Debian's KDL is built
// for 16-byte Eigen alignment). Chains come from tests/support/kdl_from_urdf.
// Each KDL solver is given the same protocol as modyn: start at q0, and while
// the solver reports failure restart from a uniformly random configuration
// within the limits, until it reports success or the time budget is spent.
#include <chrono>
#include <memory>
#include <random>
#include <stdexcept>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

#include "ik_bench.hpp"
#include "support/kdl_from_urdf.hpp"

namespace modyn::ikbench {

struct KdlIk::Impl {
  KDL::Chain chain;
  std::vector<int> column;  // chain coordinate k is IkCase joint column[k]
  KDL::JntArray qmin, qmax, qinit, qout;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainIkSolverVel_pinv> vel;
  std::unique_ptr<KDL::ChainIkSolverPos> ik;
  std::mt19937_64 rng;
};

KdlIk::KdlIk(const IkCase& c, KdlSolver solver, double eps, std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.chain = kdltest::chainToTip(kdltest::treeFromUrdfFile(c.urdf), c.tip);
  for (const std::string& name : kdltest::chainJointNames(m.chain)) {
    int col = -1;
    for (size_t k = 0; k < c.joints.size(); ++k)
      if (c.joints[k] == name) col = static_cast<int>(k);
    if (col < 0) throw std::runtime_error(c.robot + ": KDL joint '" + name + "' not in the modyn chain");
    m.column.push_back(col);
  }
  const unsigned n = m.chain.getNrOfJoints();
  if (n != c.joints.size()) throw std::runtime_error(c.robot + ": KDL and modyn chains differ in size");
  m.qmin.resize(n);
  m.qmax.resize(n);
  m.qinit.resize(n);
  m.qout.resize(n);
  for (unsigned k = 0; k < n; ++k) {
    m.qmin(k) = c.lower[m.column[k]];
    m.qmax(k) = c.upper[m.column[k]];
  }
  m.fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(m.chain);
  m.vel = std::make_unique<KDL::ChainIkSolverVel_pinv>(m.chain);
  switch (solver) {
    case KdlSolver::NrJl:
      m.ik = std::make_unique<KDL::ChainIkSolverPos_NR_JL>(m.chain, m.qmin, m.qmax, *m.fk, *m.vel, 100, eps);
      break;
    case KdlSolver::LmaDefault:
      m.ik = std::make_unique<KDL::ChainIkSolverPos_LMA>(m.chain, eps);
      break;
    case KdlSolver::LmaUnit: {
      Eigen::Matrix<double, 6, 1> L;
      L.setOnes();
      m.ik = std::make_unique<KDL::ChainIkSolverPos_LMA>(m.chain, L, eps);
      break;
    }
  }
  m.rng.seed(seed);
}

KdlIk::~KdlIk() = default;

const char* toString(KdlSolver s) {
  switch (s) {
    case KdlSolver::NrJl: return "KDL NR_JL";
    case KdlSolver::LmaDefault: return "KDL LMA (default weights)";
    case KdlSolver::LmaUnit: return "KDL LMA (unit weights)";
  }
  return "?";
}

bool KdlIk::solve(const std::array<double, 12>& target, const std::vector<double>& q0,
                  double budget_us, std::vector<double>& q) {
  Impl& m = *impl_;
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration<double, std::micro>(budget_us);
  KDL::Frame F(KDL::Rotation(target[0], target[1], target[2], target[3], target[4], target[5],
                             target[6], target[7], target[8]),
               KDL::Vector(target[9], target[10], target[11]));
  const unsigned n = m.chain.getNrOfJoints();
  for (unsigned k = 0; k < n; ++k) m.qinit(k) = q0[m.column[k]];
  std::uniform_real_distribution<double> u(0.0, 1.0);
  bool ok = false;
  for (;;) {
    if (m.ik->CartToJnt(m.qinit, F, m.qout) >= 0) {
      ok = true;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    for (unsigned k = 0; k < n; ++k) m.qinit(k) = m.qmin(k) + (m.qmax(k) - m.qmin(k)) * u(m.rng);
  }
  q.assign(n, 0.0);
  for (unsigned k = 0; k < n; ++k) q[m.column[k]] = m.qout(k);
  return ok;
}

}  // namespace modyn::ikbench
