// modyn against KDL on the shared URDFs. KDL gets its models from urdfdom
// through an independent converter (support/kdl_from_urdf), which is itself
// checked first against the Pinocchio reference values of ../shared/robots/reference.
// Then, for 100 random states per robot: the tool pose and the world-aligned
// tool Jacobian of modyn (loadUrdf, framePlacement, computeFrameJacobian) vs
// KDL's ChainFkSolverPos_recursive and ChainJntToJacSolver, and the pose of
// every link (forwardKinematics) vs KDL's TreeFkSolverPos_recursive.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <random>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <nlohmann/json.hpp>

#include "modyn/modyn.hpp"
#include "support/kdl_from_urdf.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

struct Robot {
  std::string name;  // file stem in ../shared/robots
  std::string tip;   // tool link
};
std::ostream& operator<<(std::ostream& os, const Robot& r) { return os << r.name; }

const Robot kRobots[] = {{"ur5", "tool0"},
                         {"panda", "panda_hand_tcp"},
                         {"iiwa14", "iiwa_link_ee"},
                         {"solo12", "FL_FOOT"},
                         {"romeo_small", "l_gripper"}};

std::string urdfPath(const Robot& r) { return test::sharedPath("robots/" + r.name + ".urdf"); }

nlohmann::json readReference(const Robot& r) {
  const std::string path = test::sharedPath("robots/reference/" + r.name + ".json");
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

// Largest difference between a KDL frame and a row-major 4x4 (or a modyn Transform).
double frameDiff(const KDL::Frame& F, const std::vector<double>& rowmajor) {
  double d = 0.0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(F.M(r, c) - rowmajor[4 * r + c]));
    d = std::max(d, std::abs(F.p(r) - rowmajor[4 * r + 3]));
  }
  return d;
}
double frameDiff(const KDL::Frame& F, const Transform& T) {
  double d = 0.0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(F.M(r, c) - T.R(r, c)));
    d = std::max(d, std::abs(F.p(r) - T.p(r)));
  }
  return d;
}

// Index of each name in `names`; throws when missing.
std::vector<int> indicesOf(const std::vector<std::string>& wanted, const std::vector<std::string>& names) {
  std::vector<int> out;
  for (const std::string& w : wanted) {
    const auto it = std::find(names.begin(), names.end(), w);
    if (it == names.end()) throw std::runtime_error("joint '" + w + "' not found");
    out.push_back(static_cast<int>(it - names.begin()));
  }
  return out;
}

class KdlCompare : public ::testing::TestWithParam<Robot> {};

// KDL's RigidBodyInertia(m, c, Ic) takes the inertia about the centre of mass
// and stores it about the reference point (parallel-axis theorem), which is
// what the converter relies on.
TEST(KdlSemantics, RigidBodyInertiaTakesInertiaAboutTheCentreOfMass) {
  const double m = 2.0;
  const KDL::Vector c(0.1, -0.2, 0.3);
  const KDL::RotationalInertia Ic(0.5, 0.6, 0.7, 0.01, -0.02, 0.03);
  const KDL::RigidBodyInertia I(m, c, Ic);
  const KDL::RotationalInertia Io = I.getRotationalInertia();
  const double cv[3] = {c.x(), c.y(), c.z()};
  const double c2 = c.x() * c.x() + c.y() * c.y() + c.z() * c.z();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const double expected = Ic.data[3 * a + b] + m * ((a == b ? c2 : 0.0) - cv[a] * cv[b]);
      EXPECT_NEAR(Io.data[3 * a + b], expected, 1e-14) << a << "," << b;
    }
  EXPECT_NEAR((I.getCOG() - c).Norm(), 0.0, 1e-15);
}

// The converter: KDL's results on its models reproduce Pinocchio's reference
// pose, Jacobian and (for serial robots) mass matrix and inverse dynamics.
TEST_P(KdlCompare, ConverterReproducesReferenceValues) {
  const Robot& robot = GetParam();
  const nlohmann::json ref = readReference(robot);
  ASSERT_EQ(ref["end_effector_link"].get<std::string>(), robot.tip);
  const KDL::Tree tree = kdltest::treeFromUrdfFile(urdfPath(robot));
  const KDL::Chain chain = kdltest::chainToTip(tree, robot.tip);
  const auto ref_names = ref["joint_names"].get<std::vector<std::string>>();
  const std::vector<int> col = indicesOf(kdltest::chainJointNames(chain), ref_names);
  const unsigned n = chain.getNrOfJoints();
  ASSERT_EQ(col.size(), n);
  ASSERT_EQ(tree.getNrOfJoints(), ref_names.size());
  // Dynamics of the chain equal the robot's only when nothing hangs off it.
  const bool serial = std::abs(kdltest::chainMass(chain) - kdltest::treeMass(tree)) < 1e-12;
  if (robot.name == "ur5" || robot.name == "panda" || robot.name == "iiwa14") {
    ASSERT_TRUE(serial);
  }

  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::ChainDynParam dyn(chain, KDL::Vector(0, 0, -9.81));
  KDL::ChainIdSolver_RNE rne(chain, KDL::Vector(0, 0, -9.81));
  int states = 0;
  for (const auto& s : ref["states"]) {
    const auto q = s["q"].get<std::vector<double>>();
    const auto v = s["v"].get<std::vector<double>>();
    const auto a = s["a"].get<std::vector<double>>();
    KDL::JntArray qk(n), vk(n), ak(n);
    for (unsigned k = 0; k < n; ++k) {
      qk(k) = q[col[k]];
      vk(k) = v[col[k]];
      ak(k) = a[col[k]];
    }
    KDL::Frame F;
    ASSERT_GE(fk.JntToCart(qk, F), 0);
    EXPECT_LT(frameDiff(F, s["ee_pose"].get<std::vector<double>>()), 1e-9) << "state " << states;

    KDL::Jacobian J(n);
    ASSERT_GE(jac.JntToJac(qk, J), 0);
    const auto Jref = s["ee_jacobian"].get<std::vector<double>>();
    const size_t N = ref_names.size();
    double dj = 0.0;
    for (unsigned k = 0; k < n; ++k)
      for (int r = 0; r < 6; ++r) dj = std::max(dj, std::abs(J(r, k) - Jref[r * N + col[k]]));
    EXPECT_LT(dj, 1e-9) << "state " << states;

    if (serial) {
      KDL::JntSpaceInertiaMatrix M(n);
      ASSERT_GE(dyn.JntToMass(qk, M), 0);
      const auto Mref = s["mass_matrix"].get<std::vector<double>>();
      double dm = 0.0;
      for (unsigned r = 0; r < n; ++r)
        for (unsigned c = 0; c < n; ++c) dm = std::max(dm, std::abs(M(r, c) - Mref[col[r] * N + col[c]]));
      EXPECT_LT(dm, 1e-9) << "state " << states;

      KDL::JntArray tau(n);
      KDL::Wrenches fext(chain.getNrOfSegments(), KDL::Wrench::Zero());
      ASSERT_GE(rne.CartToJnt(qk, vk, ak, fext, tau), 0);
      const auto tref = s["tau_rnea"].get<std::vector<double>>();
      double dt = 0.0;
      for (unsigned k = 0; k < n; ++k) dt = std::max(dt, std::abs(tau(k) - tref[col[k]]));
      EXPECT_LT(dt, 1e-9) << "state " << states;
    }
    ++states;
  }
  EXPECT_GE(states, 10);
}

// modyn vs KDL on 100 random states within the joint limits.
TEST_P(KdlCompare, ToolPoseJacobianAndLinkPosesMatchKdl) {
  const Robot& robot = GetParam();
  const auto manip = loadUrdf(urdfPath(robot));
  const Model& model = manip->model();
  Data data(model), full(model);
  const int tool = model.frameId(robot.tip);

  const KDL::Tree tree = kdltest::treeFromUrdfFile(urdfPath(robot));
  const KDL::Chain chain = kdltest::chainToTip(tree, robot.tip);
  const unsigned n = chain.getNrOfJoints();
  // modyn's q index and J column of each chain joint.
  std::vector<int> iq, iv;
  for (const std::string& name : kdltest::chainJointNames(chain)) {
    const int body = model.jointId(name);
    ASSERT_EQ(model.nq_joint[body], 1) << name;
    iq.push_back(model.idx_q[body]);
    iv.push_back(model.idx_v[body]);
  }
  ASSERT_EQ(iq.size(), n);
  ASSERT_EQ(static_cast<unsigned>(model.nq), tree.getNrOfJoints());
  // The tree's coordinate of each modyn coordinate, by joint name.
  std::vector<int> tree_q(model.nq, -1);
  for (const auto& [seg_name, element] : tree.getSegments()) {
    const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
    if (j.getType() == KDL::Joint::Fixed) continue;
    tree_q[model.idx_q[model.jointId(j.getName())]] = static_cast<int>(GetTreeElementQNr(element));
  }
  for (int k = 0; k < model.nq; ++k) ASSERT_GE(tree_q[k], 0) << "coordinate " << k;
  // Links modyn knows as frames.
  std::vector<std::pair<std::string, int>> links;
  for (const auto& [seg_name, element] : tree.getSegments())
    if (model.hasFrame(seg_name)) links.emplace_back(seg_name, model.frameId(seg_name));
  EXPECT_EQ(links.size(), tree.getSegments().size()) << "every URDF link should be a modyn frame";

  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::TreeFkSolverPos_recursive tree_fk(tree);
  std::mt19937_64 rng(20240 + n);
  for (int trial = 0; trial < 100; ++trial) {
    const VectorX q = randomConfiguration(model, rng);
    KDL::JntArray qk(n), qt(tree.getNrOfJoints());
    for (unsigned k = 0; k < n; ++k) qk(k) = q(iq[k]);
    for (int k = 0; k < model.nq; ++k) qt(tree_q[k]) = q(k);

    KDL::Frame F;
    ASSERT_GE(fk.JntToCart(qk, F), 0);
    const Transform& T = framePlacement(model, data, q, tool);
    EXPECT_LT(frameDiff(F, T), 1e-9) << "trial " << trial;

    KDL::Jacobian Jk(n);
    ASSERT_GE(jac.JntToJac(qk, Jk), 0);
    const Matrix6X& J = computeFrameJacobian(model, data, q, tool);
    ASSERT_EQ(J.cols(), model.nv);
    // KDL's Jacobian: reference point at the tool origin, base (world) axes,
    // rows [v; w]: modyn's WorldAligned. Columns of joints off the chain are zero.
    Matrix6X Jexp = Matrix6X::Zero(6, model.nv);
    for (unsigned k = 0; k < n; ++k)
      for (int r = 0; r < 6; ++r) Jexp(r, iv[k]) = Jk(r, k);
    EXPECT_LT(test::maxAbsDiff(J, Jexp), 1e-9) << "trial " << trial;

    forwardKinematics(model, full, q);
    updateFramePlacements(model, full);
    double dl = 0.0;
    std::string worst;
    for (const auto& [name, f] : links) {
      KDL::Frame Fl;
      ASSERT_GE(tree_fk.JntToCart(qt, Fl, name), 0) << name;
      const double d = frameDiff(Fl, full.oMf[f]);
      if (d > dl) dl = d, worst = name;
    }
    EXPECT_LT(dl, 1e-9) << "trial " << trial << ", link " << worst;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, KdlCompare, ::testing::ValuesIn(kRobots),
                         [](const auto& info) { return info.param.name; });

}  // namespace
