// modyn's dynamics against KDL and MuJoCo on the shared URDFs, 100 random
// states per robot (q uniform within the joint limits, v, a uniform in [-1, 1]):
//   - rnea(q, v, a) vs KDL ChainIdSolver_RNE::CartToJnt (serial robots) or
//     TreeIdSolver_RNE (solo12), gravity (0, 0, -9.81), no external wrenches,
//     and vs MuJoCo mj_rne(flg_acc = 1) after mj_kinematics, mj_comPos, mj_comVel;
//   - crba(q) vs KDL ChainDynParam::JntToMass and vs MuJoCo mj_fullM of qM
//     after mj_kinematics, mj_comPos, mj_crb;
//   - aba(q, v, tau) vs KDL ChainFdSolver_RNE and vs MuJoCo mj_forward's
//     qacc_smooth with qfrc_applied = tau (tau = modyn's rnea of the state).
// Joints are matched by name. Each library loads the URDF itself (KDL through
// urdfdom and tests/support/kdl_from_urdf, MuJoCo with its own URDF compiler),
// so none shares modyn's parser.
//
// Errors are relative: max |x - x_ref| / max |x_ref| over the vector or matrix of
// one state; the worst over the 100 states is printed and checked.
//
// Tolerances (measured worst errors of the 100 states, this build, in brackets;
// the test prints them):
// - KDL stores the URDF's inertial parameters as they are and runs the same
//   recursions in double precision, so the differences are rounding: tau and M
//   within a few eps (measured <= 1.6e-15) -> 1e-14; ddq = M^-1 (tau - h)
//   amplifies rounding by cond(M), 1e3..1e4 for these arms (measured <= 2.3e-13)
//   -> 1e-12.
// - MuJoCo does not keep the URDF tensors: its compiler rotates each body into
//   its principal axes (body_iquat, body_inertia) with an iterative
//   eigen-decomposition that stops at a tolerance. The test rebuilds each
//   tensor from them and prints the difference: exact to rounding for UR5 and
//   iiwa14 (diagonal tensors) and for solo12 (whose off-diagonal tensors happen
//   to converge fully; 7e-15), but 6.5e-7 of the largest moment for Panda's
//   links. So UR5, iiwa14 and solo12 get rounding tolerances like KDL's (ddq:
//   1.0e-13, 1.6e-12, 3.2e-13 measured, MuJoCo's LDL and constraint-free
//   qacc_smooth -> 1e-12, 1e-11, 1e-12), and Panda tolerances set by that
//   perturbation: M [3.1e-8] and tau [5.3e-9] are below it (the perturbed
//   tensors are those of the light distal links) -> 5e-8 and 1e-8; ddq
//   [6.2e-7] carries it through M^-1 -> 1e-6. The inertia perturbation is
//   itself bounded (1e-13, Panda 1e-6) so that a change in MuJoCo's compiler
//   shows up as such and not as a dynamics error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <mujoco/mujoco.h>

#include "../bench/mujoco_model.hpp"
#include "modyn/modyn.hpp"
#include "support/kdl_from_urdf.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

struct Tolerances {
  double kdl_tau, kdl_M, kdl_ddq;
  double mj_inertia, mj_tau, mj_M, mj_ddq;
};

struct Robot {
  std::string name;  // file stem in ../shared/robots
  std::string tip;   // tool link (KDL chain tip); empty: a tree, KDL's tree RNE only
  Tolerances tol;
};
std::ostream& operator<<(std::ostream& os, const Robot& r) { return os << r.name; }

// clang-format off
const Robot kRobots[] = {
    //                            KDL: tau    M      ddq     MuJoCo: inertia tau  M      ddq
    {"ur5",    "tool0",          {1e-14, 1e-14, 1e-12,      1e-13, 1e-14, 1e-14, 1e-12}},
    {"panda",  "panda_hand_tcp", {1e-14, 1e-14, 1e-12,      1e-6,  1e-8,  5e-8,  1e-6}},
    {"iiwa14", "iiwa_link_ee",   {1e-14, 1e-14, 1e-12,      1e-13, 1e-14, 1e-14, 1e-11}},
    {"solo12", "",               {1e-14, 0,     0,          1e-13, 1e-14, 1e-14, 1e-12}},
};
// clang-format on

std::string urdfPath(const Robot& r) { return test::sharedPath("robots/" + r.name + ".urdf"); }

double relErr(const VectorX& x, const VectorX& ref) {
  return (x - ref).cwiseAbs().maxCoeff() / std::max(ref.cwiseAbs().maxCoeff(), 1e-300);
}
double relErr(const MatrixX& x, const MatrixX& ref) {
  return (x - ref).cwiseAbs().maxCoeff() / std::max(ref.cwiseAbs().maxCoeff(), 1e-300);
}

class DynamicsCompare : public ::testing::TestWithParam<Robot> {};

TEST_P(DynamicsCompare, RneaCrbaAbaMatchKdlAndMujoco) {
  const Robot& robot = GetParam();
  const auto manip = loadUrdf(urdfPath(robot));
  const Model& model = manip->model();
  Data data(model);
  const int n = model.nv;
  ASSERT_EQ(model.nq, model.nv);
  ASSERT_NEAR(model.gravity.z(), -9.81, 0.0);

  // KDL: the chain root -> tip (serial robots: all joints), or the whole tree.
  const KDL::Tree tree = kdltest::treeFromUrdfFile(urdfPath(robot));
  const bool serial = !robot.tip.empty();
  KDL::Chain chain;
  std::vector<int> kdl_v;  // modyn v index of KDL coordinate k
  if (serial) {
    chain = kdltest::chainToTip(tree, robot.tip);
    ASSERT_NEAR(kdltest::chainMass(chain), kdltest::treeMass(tree), 1e-12) << "not a serial robot";
    for (const std::string& name : kdltest::chainJointNames(chain)) kdl_v.push_back(model.idx_v[model.jointId(name)]);
  } else {
    kdl_v.assign(tree.getNrOfJoints(), -1);
    for (const auto& [seg_name, element] : tree.getSegments()) {
      const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
      if (j.getType() != KDL::Joint::Fixed)
        kdl_v[GetTreeElementQNr(element)] = model.idx_v[model.jointId(j.getName())];
    }
  }
  ASSERT_EQ(static_cast<int>(kdl_v.size()), n);
  for (int k : kdl_v) ASSERT_GE(k, 0);
  const KDL::Vector g(0, 0, -9.81);
  std::unique_ptr<KDL::ChainIdSolver_RNE> kdl_rne;
  std::unique_ptr<KDL::ChainDynParam> kdl_dyn;
  std::unique_ptr<KDL::ChainFdSolver_RNE> kdl_fd;
  std::unique_ptr<KDL::TreeIdSolver_RNE> kdl_tree_rne;
  if (serial) {
    kdl_rne = std::make_unique<KDL::ChainIdSolver_RNE>(chain, g);
    kdl_dyn = std::make_unique<KDL::ChainDynParam>(chain, g);
    kdl_fd = std::make_unique<KDL::ChainFdSolver_RNE>(chain, g);
  } else {
    kdl_tree_rne = std::make_unique<KDL::TreeIdSolver_RNE>(tree, g);
  }

  // MuJoCo: its own URDF compiler; armature, damping, friction loss zero (checked).
  modyn::bench::MujocoRobot mj(urdfPath(robot));
  const mjModel* m = mj.model();
  mjData* d = mj.data();
  ASSERT_EQ(m->nv, n);
  ASSERT_EQ(m->nq, n);
  ASSERT_EQ(m->opt.gravity[2], -9.81);
  std::vector<int> mj_q(n), mj_v(n);  // MuJoCo qpos / dof address of modyn v index
  for (int b = 1; b < model.nbodies; ++b) {
    if (model.nv_joint[b] == 0) continue;
    ASSERT_EQ(model.nv_joint[b], 1);
    const std::string& name = model.joint_names[b];
    mj_q[model.idx_v[b]] = mj.qposOf(name);
    mj_v[model.idx_v[b]] = mj.dofOf(name);
  }

  // What MuJoCo's compiler did to the inertias: each body's tensor about its
  // centre of mass rebuilt from the principal frame (body_iquat) and moments
  // (body_inertia), against modyn's (the URDF's, fused links merged), relative
  // to the body's largest moment. This is the perturbation the MuJoCo errors
  // below are explained by.
  double inertia_err = 0.0, com_err = 0.0, mass_err = 0.0;
  for (int b = 1; b < model.nbodies; ++b) {
    const int mb = mj_name2id(m, mjOBJ_BODY, model.body_names[b].c_str());
    ASSERT_GE(mb, 1) << model.body_names[b];
    mjtNum R[9];
    mju_quat2Mat(R, m->body_iquat + 4 * mb);
    const Inertia& I = model.inertia[b];
    double d = 0.0;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        double x = 0.0;
        for (int k = 0; k < 3; ++k) x += R[3 * r + k] * m->body_inertia[3 * mb + k] * R[3 * c + k];
        d = std::max(d, std::abs(x - I.I_com(r, c)));
      }
      com_err = std::max(com_err, std::abs(m->body_ipos[3 * mb + r] - I.com(r)));
    }
    inertia_err = std::max(inertia_err, d / I.I_com.cwiseAbs().maxCoeff());
    mass_err = std::max(mass_err, std::abs(m->body_mass[mb] - I.mass) / I.mass);
  }
  EXPECT_LT(inertia_err, robot.tol.mj_inertia);
  EXPECT_LT(mass_err, 1e-15);
  EXPECT_LT(com_err, 1e-15);
  std::printf("%-7s MuJoCo's compiled inertias vs the URDF's: tensor %.1e relative, com %.1e m, mass %.1e relative\n",
              robot.name.c_str(), inertia_err, com_err, mass_err);

  double worst[6] = {0, 0, 0, 0, 0, 0};  // KDL tau, M, ddq; MuJoCo tau, M, ddq
  std::mt19937_64 rng(7001 + n);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<mjtNum> mjM(n * n), mjtau(n);
  for (int trial = 0; trial < 100; ++trial) {
    const VectorX q = randomConfiguration(model, rng);
    VectorX v(n), a(n);
    for (int k = 0; k < n; ++k) v(k) = u(rng), a(k) = u(rng);

    const VectorX tau = rnea(model, data, q, v, a);
    const MatrixX M = crba(model, data, q);
    const VectorX ddq = aba(model, data, q, v, tau);

    // KDL, in its coordinate order, results mapped back to modyn's.
    KDL::JntArray qk(n), vk(n), ak(n), tk(n), dk(n);
    for (int k = 0; k < n; ++k) qk(k) = q(kdl_v[k]), vk(k) = v(kdl_v[k]), ak(k) = a(kdl_v[k]);
    VectorX tau_kdl(n), ddq_kdl(n);
    MatrixX M_kdl(n, n);
    if (serial) {
      const KDL::Wrenches fext(chain.getNrOfSegments(), KDL::Wrench::Zero());
      ASSERT_GE(kdl_rne->CartToJnt(qk, vk, ak, fext, tk), 0);
      KDL::JntSpaceInertiaMatrix Mk(n);
      ASSERT_GE(kdl_dyn->JntToMass(qk, Mk), 0);
      KDL::JntArray tin(n);
      for (int k = 0; k < n; ++k) tin(k) = tau(kdl_v[k]);
      ASSERT_GE(kdl_fd->CartToJnt(qk, vk, tin, fext, dk), 0);
      for (int r = 0; r < n; ++r) {
        tau_kdl(kdl_v[r]) = tk(r);
        ddq_kdl(kdl_v[r]) = dk(r);
        for (int c = 0; c < n; ++c) M_kdl(kdl_v[r], kdl_v[c]) = Mk(r, c);
      }
      worst[1] = std::max(worst[1], relErr(M, M_kdl));
      worst[2] = std::max(worst[2], relErr(ddq, ddq_kdl));
    } else {
      ASSERT_GE(kdl_tree_rne->CartToJnt(qk, vk, ak, KDL::WrenchMap(), tk), 0);
      for (int r = 0; r < n; ++r) tau_kdl(kdl_v[r]) = tk(r);
    }
    worst[0] = std::max(worst[0], relErr(tau, tau_kdl));

    // MuJoCo inverse dynamics: mj_rne reads cinert, cdof (mj_comPos), cvel,
    // cdof_dot (mj_comVel) and qacc; gravity enters as the world's acceleration.
    mju_copy(d->qpos, m->qpos0, m->nq);
    mju_zero(d->qvel, m->nv);
    mju_zero(d->qacc, m->nv);
    for (int k = 0; k < n; ++k) {
      d->qpos[mj_q[k]] = q(k);
      d->qvel[mj_v[k]] = v(k);
      d->qacc[mj_v[k]] = a(k);
    }
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_comVel(m, d);
    mj_rne(m, d, 1, mjtau.data());
    mj_crb(m, d);
    mj_fullM(m, mjM.data(), d->qM);
    VectorX tau_mj(n);
    MatrixX M_mj(n, n);
    for (int r = 0; r < n; ++r) {
      tau_mj(r) = mjtau[mj_v[r]];
      for (int c = 0; c < n; ++c) M_mj(r, c) = mjM[mj_v[r] * n + mj_v[c]];
    }
    worst[3] = std::max(worst[3], relErr(tau, tau_mj));
    worst[4] = std::max(worst[4], relErr(M, M_mj));

    // MuJoCo forward dynamics: qacc_smooth = M^-1 (qfrc_applied - qfrc_bias),
    // the acceleration before constraints (none is active inside the limits
    // anyway; the URDFs have no collision geometry).
    mju_zero(d->qfrc_applied, m->nv);
    for (int k = 0; k < n; ++k) d->qfrc_applied[mj_v[k]] = tau(k);
    mj_forward(m, d);
    VectorX ddq_mj(n);
    for (int k = 0; k < n; ++k) ddq_mj(k) = d->qacc_smooth[mj_v[k]];
    worst[5] = std::max(worst[5], relErr(ddq, ddq_mj));
  }
  char kdl_M[16] = "n/a", kdl_ddq[16] = "n/a";  // KDL has no tree mass matrix or tree FD
  if (serial) std::snprintf(kdl_M, sizeof kdl_M, "%.1e", worst[1]), std::snprintf(kdl_ddq, sizeof kdl_ddq, "%.1e", worst[2]);
  std::printf("%-7s worst relative error over 100 states: KDL tau %.1e M %s ddq %s | "
              "MuJoCo tau %.1e M %.1e ddq %.1e\n",
              robot.name.c_str(), worst[0], kdl_M, kdl_ddq, worst[3], worst[4], worst[5]);
  EXPECT_LT(worst[0], robot.tol.kdl_tau);
  if (serial) {
    EXPECT_LT(worst[1], robot.tol.kdl_M);
    EXPECT_LT(worst[2], robot.tol.kdl_ddq);
  }
  EXPECT_LT(worst[3], robot.tol.mj_tau);
  EXPECT_LT(worst[4], robot.tol.mj_M);
  EXPECT_LT(worst[5], robot.tol.mj_ddq);
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, DynamicsCompare, ::testing::ValuesIn(kRobots),
                         [](const auto& info) { return info.param.name; });

}  // namespace
