// Coupled (mimic) joints: q_joint = ratio * q_master + offset, the joint has no
// coordinate of its own. Checked
//  - against the closed-form Lagrangian of a planar 2R arm whose elbow follows
//    its shoulder (M, tau, ABA, Jacobian, energy);
//  - on random trees, against the same tree without couplings and the explicit
//    reduction G = d q_tree / d q built here from joint names: poses, J = J_tree G,
//    tau = G^T tau_tree(G q + o, G v, G a), M = G^T M_tree G, Y = G^T Y_tree, ABA
//    inverts RNEA, energies;
//  - URDF <mimic> honoured (and kept independent on request), compile errors, and
//    no allocation in the algorithms.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "modyn/ik/numerical_ik.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;
using modyn::test::expectInitError;

namespace {

using test::vec1;

// Planar 2R arm in the vertical x-y plane (joints about z, gravity -y); the
// elbow q2 = r q1 + o. Link k: mass m_k at distance l_k along it (at the end of
// the link), rotational inertia Ic_k about z at its centre of mass.
struct MimicArm {
  double l1 = 0.7, l2 = 0.5, m1 = 2.0, m2 = 1.3, Ic1 = 0.04, Ic2 = 0.02;
  double r = -1.5, o = 0.3, g = 9.81;
  double armature1 = 0.01, armature2 = 0.02;  // rotor inertias reflected to each joint

  std::unique_ptr<Manipulator> build() const {
    auto robot = std::make_unique<Manipulator>();
    auto& base = robot->add<Base>("base");
    auto& j1 = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "shoulder");
    auto& a1 = robot->add<Link>(
        Transform::Translation({l1, 0, 0}),
        MassProperties{m1, Vector3(l1, 0, 0), Vector3(0.6 * Ic1, 0.6 * Ic1, Ic1).asDiagonal()},
        "upper");
    auto& j2 = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "elbow");
    auto& a2 = robot->add<Link>(
        Transform::Translation({l2, 0, 0}),
        MassProperties{m2, Vector3(l2, 0, 0), Vector3(0.6 * Ic2, 0.6 * Ic2, Ic2).asDiagonal()},
        "fore");
    j1.setGear({.ratio = 10.0, .rotor_inertia = armature1 / 100.0});
    j2.setGear({.ratio = 10.0, .rotor_inertia = armature2 / 100.0});
    j2.couple(j1, r, o);
    connect(base.frame_b, j1.frame_a);
    connect(j1.frame_b, a1.frame_a);
    connect(a1.frame_b, j2.frame_a);
    connect(j2.frame_b, a2.frame_a);
    connect(*robot, base);
    robot->options().gravity = Vector3(0, -g, 0);
    robot->init();
    return robot;
  }
  // Lagrangian of the one-coordinate system: T = M(q) qd^2 / 2, V(q).
  double M(double q) const {
    const double k = 1.0 + r;
    return m1 * l1 * l1 + Ic1 + Ic2 * k * k +
           m2 * (l1 * l1 + l2 * l2 * k * k + 2 * l1 * l2 * k * std::cos(r * q + o)) + armature1 +
           armature2 * r * r;
  }
  double dM(double q) const { return -2.0 * m2 * l1 * l2 * (1.0 + r) * r * std::sin(r * q + o); }
  double V(double q) const {
    const double phi = (1.0 + r) * q + o;
    return g * (m1 * l1 * std::sin(q) + m2 * (l1 * std::sin(q) + l2 * std::sin(phi)));
  }
  double dV(double q) const {
    const double phi = (1.0 + r) * q + o;
    return g * (m1 * l1 * std::cos(q) + m2 * (l1 * std::cos(q) + l2 * (1.0 + r) * std::cos(phi)));
  }
  double tau(double q, double qd, double qdd) const {
    return M(q) * qdd + 0.5 * dM(q) * qd * qd + dV(q);
  }
  Vector3 tip(double q) const {
    const double phi = (1.0 + r) * q + o;
    return {l1 * std::cos(q) + l2 * std::cos(phi), l1 * std::sin(q) + l2 * std::sin(phi), 0.0};
  }
  Vector3 dtip(double q) const {
    const double phi = (1.0 + r) * q + o;
    return {-l1 * std::sin(q) - l2 * (1.0 + r) * std::sin(phi),
            l1 * std::cos(q) + l2 * (1.0 + r) * std::cos(phi), 0.0};
  }
};

TEST(Coupling, MimicArmHasOneCoordinate) {
  const MimicArm arm;
  const auto robot = arm.build();
  const Model& m = robot->model();
  EXPECT_EQ(m.nq, 1);
  EXPECT_EQ(m.nv, 1);
  EXPECT_EQ(m.nq_tree, 2);
  EXPECT_EQ(m.jointNamesInOrder(), std::vector<std::string>{"shoulder"});
  ASSERT_EQ(m.couplings.size(), 1u);
  EXPECT_EQ(m.joint_names[m.couplings[0].body], "elbow");
  EXPECT_EQ(m.joint_names[m.couplings[0].master], "shoulder");
  ASSERT_EQ(m.mimics.size(), 1u);  // recorded for URDF export as well
  EXPECT_EQ(m.mimics[0].joint, "elbow");
  EXPECT_EQ(m.mimics[0].mimicked, "shoulder");
}

TEST(Coupling, MimicArmMatchesClosedFormLagrangian) {
  const MimicArm arm;
  const auto robot = arm.build();
  const Model& m = robot->model();
  Data d(m);
  const int tool = m.frameId("fore");
  for (double q : {-2.0, -0.4, 0.0, 0.9, 2.7}) {
    const double qd = 0.8, qdd = -1.1;
    // Tip pose (the link's frame is at its end, frame_b) and its Jacobian:
    // position rows d tip / dq, angular velocity (1 + r) qd about z.
    const Transform& T = framePlacement(m, d, vec1(q), tool);
    EXPECT_LT((T.p - arm.tip(q)).norm(), 1e-14);
    const Matrix6X& J = computeFrameJacobian(m, d, vec1(q), tool);
    ASSERT_EQ(J.cols(), 1);
    const Vector3 w(0, 0, 1.0 + arm.r);
    EXPECT_LT((J.col(0).head<3>() - arm.dtip(q)).norm(), 1e-14);
    EXPECT_LT((J.col(0).tail<3>() - w).norm(), 1e-15);
    // Dynamics.
    const double expected = arm.tau(q, qd, qdd);
    EXPECT_NEAR(rnea(m, d, vec1(q), vec1(qd), vec1(qdd))(0), expected,
                1e-12 * (1 + std::abs(expected)));
    EXPECT_NEAR(crba(m, d, vec1(q))(0, 0), arm.M(q), 1e-13);
    EXPECT_NEAR(computeGeneralizedGravity(m, d, vec1(q))(0), arm.dV(q), 1e-12);
    EXPECT_NEAR(nonLinearEffects(m, d, vec1(q), vec1(qd))(0), 0.5 * arm.dM(q) * qd * qd + arm.dV(q),
                1e-12);
    EXPECT_NEAR(aba(m, d, vec1(q), vec1(qd), vec1(expected))(0), qdd, 1e-12);
    EXPECT_NEAR(forwardDynamicsCholesky(m, d, vec1(q), vec1(qd), vec1(expected))(0), qdd, 1e-12);
    EXPECT_NEAR(kineticEnergy(m, d, vec1(q), vec1(qd)), 0.5 * arm.M(q) * qd * qd, 1e-13);
    // V is defined up to a constant: modyn's is relative to the world origin, like arm.V.
    EXPECT_NEAR(potentialEnergy(m, d, vec1(q)), arm.V(q), 1e-12);
  }
}

TEST(Coupling, PassiveSimulationOfTheMimicArmConservesEnergy) {
  const MimicArm arm;
  const auto robot = arm.build();
  const Model& m = robot->model();
  Simulator sim(m, Integrator::RK4, 1e-3);
  sim.setState(vec1(0.4), vec1(0.0));
  Data d(m);
  const double e0 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  for (int k = 0; k < 2000; ++k) sim.step();
  const double e1 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  EXPECT_GT(std::abs(sim.q()(0) - 0.4), 0.1);  // it moved
  EXPECT_NEAR(e1, e0, 1e-8 * (1.0 + std::abs(e0)));
  // And along the closed-form Lagrangian: the energy function of (q, qd) is the same.
  EXPECT_NEAR(0.5 * arm.M(sim.q()(0)) * sim.v()(0) * sim.v()(0) + arm.V(sim.q()(0)), e0,
              1e-8 * (1.0 + std::abs(e0)));
}

// --- random trees: coupled model against the uncoupled one and an explicit G ---

struct CoupledPair {
  std::unique_ptr<Manipulator> free_robot, coupled_robot;
  MatrixX G;  // v_free = G v (nv_free x nv)
  VectorX o;  // q_free = G q + o (free model: one-coordinate joints only)
};

CoupledPair makePair(std::uint64_t seed, int joints) {
  CoupledPair p;
  std::mt19937_64 rng_a(seed), rng_b(seed);
  p.free_robot = test::randomTree(rng_a, {.joints = joints, .free_flyer = false});
  p.coupled_robot = test::randomTree(rng_b, {.joints = joints, .free_flyer = false});
  const Model& mf = p.free_robot->model();
  // Couple about a third of the joints, some to joints that are themselves
  // coupled (chains), masters before or after the coupled joint in the tree.
  std::mt19937_64 rng(seed + 1);
  const int n = mf.nbodies - 1;
  std::vector<int> master(mf.nbodies, -1);
  std::vector<double> ratio(mf.nbodies, 1.0), offset(mf.nbodies, 0.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int b = 1; b <= n; ++b) {
    if (std::uniform_int_distribution<int>(0, 2)(rng) != 0) continue;
    const int c = std::uniform_int_distribution<int>(1, n)(rng);
    if (c == b) continue;
    // No cycles: follow c's chain; skip if it leads back to b.
    bool cycle = false;
    for (int x = c; x >= 0; x = master[x]) cycle |= x == b;
    if (cycle) continue;
    master[b] = c;
    ratio[b] = 2.0 * u(rng);
    offset[b] = u(rng);
    p.coupled_robot->options().mimics.push_back(
        {mf.joint_names[b], mf.joint_names[c], ratio[b], offset[b]});
  }
  p.coupled_robot->init();
  const Model& mc = p.coupled_robot->model();
  // G and o by resolving the chains here, independently of compile().
  p.G = MatrixX::Zero(mf.nv, mc.nv);
  p.o = VectorX::Zero(mf.nq);
  for (int b = 1; b <= n; ++b) {
    double R = 1.0, O = 0.0;
    int x = b;
    while (master[x] >= 0) {
      O = R * offset[x] + O;
      R *= ratio[x];
      x = master[x];
    }
    const int col = mc.idx_v[mc.jointId(mf.joint_names[x])];
    p.G(mf.idx_v[b], col) = R;
    p.o(mf.idx_q[b]) = O;
  }
  return p;
}

TEST(Coupling, RandomTreesEqualTheReducedUncoupledModel) {
  int coupled_total = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const CoupledPair p = makePair(seed, 9);
    const Model& mf = p.free_robot->model();
    const Model& mc = p.coupled_robot->model();
    coupled_total += static_cast<int>(mc.couplings.size());
    ASSERT_EQ(mc.nv + static_cast<int>(mc.couplings.size()), mf.nv);
    ASSERT_EQ(mc.nv_tree, mf.nv);
    Data df(mf), dc(mc);
    std::mt19937_64 rng(100 + seed);
    for (int trial = 0; trial < 5; ++trial) {
      const VectorX q = test::randomVector(rng, mc.nq) * 2.0, v = test::randomVector(rng, mc.nv),
                    a = test::randomVector(rng, mc.nv);
      const VectorX qf = p.G * q + p.o, vf = p.G * v, af = p.G * a;
      const double s = 1.0 + rnea(mf, df, qf, vf, af).norm();

      forwardKinematics(mf, df, qf, vf, af);
      forwardKinematics(mc, dc, q, v, a);
      for (int f = 0; f < static_cast<int>(mf.frames.size()); ++f) {
        const int fc = mc.frameId(mf.frames[f].name);
        const Transform Tf = df.oMi[mf.frames[f].body] * mf.frames[f].placement;
        const Transform Tc = dc.oMi[mc.frames[fc].body] * mc.frames[fc].placement;
        EXPECT_LT((Tf.matrix() - Tc.matrix()).norm(), 1e-12);
        EXPECT_LT((frameVelocity(mf, df, f).vector() - frameVelocity(mc, dc, fc).vector()).norm(),
                  1e-12);
        EXPECT_LT(
            (frameAcceleration(mf, df, f).vector() - frameAcceleration(mc, dc, fc).vector()).norm(),
            1e-11);
        EXPECT_LT((framePlacement(mc, dc, q, fc).matrix() - Tf.matrix()).norm(), 1e-12);
        const MatrixX Jf = computeFrameJacobian(mf, df, qf, f);
        EXPECT_LT(test::maxAbsDiff(computeFrameJacobian(mc, dc, q, fc), Jf * p.G), 1e-12);
        EXPECT_LT((frameAccelerationBias(mc, dc, q, v, fc).vector() -
                   frameAccelerationBias(mf, df, qf, vf, f).vector())
                      .norm(),
                  1e-11);
      }
      const VectorX tau_f = rnea(mf, df, qf, vf, af);
      const VectorX tau = rnea(mc, dc, q, v, a);
      EXPECT_LT((tau - p.G.transpose() * tau_f).norm(), 1e-12 * s);
      const MatrixX Mf = crba(mf, df, qf);
      const MatrixX M = crba(mc, dc, q);
      EXPECT_LT(test::maxAbsDiff(M, p.G.transpose() * Mf * p.G), 1e-12 * s);
      EXPECT_LT(test::maxAbsDiff(M, M.transpose()), 0.0 + 1e-15);
      // tau = M a + h in independent coordinates, and ABA inverts RNEA.
      EXPECT_LT((tau - M * a - nonLinearEffects(mc, dc, q, v)).norm(), 1e-11 * s);
      EXPECT_LT((computeGeneralizedGravity(mc, dc, q) -
                 p.G.transpose() * computeGeneralizedGravity(mf, df, qf))
                    .norm(),
                1e-12 * s);
      EXPECT_LT((aba(mc, dc, q, v, tau) - a).norm(), 1e-9);
      EXPECT_NEAR(kineticEnergy(mc, dc, q, v), kineticEnergy(mf, df, qf, vf), 1e-12 * s);
      EXPECT_NEAR(potentialEnergy(mc, dc, q), potentialEnergy(mf, df, qf), 1e-12 * s);
      // Regressor and one of its columns.
      const MatrixX Yf = jointTorqueRegressor(mf, df, qf, vf, af);
      const MatrixX Y = jointTorqueRegressor(mc, dc, q, v, a);
      EXPECT_LT(test::maxAbsDiff(Y, p.G.transpose() * Yf), 1e-11 * s);
      EXPECT_LT((Y * inertialParameters(mc) - tau).norm(), 1e-10 * s);
      const int body = 1 + trial % (mc.nbodies - 1);
      EXPECT_LT(
          (jointTorqueParameterDerivative(mc, dc, q, v, a, body, 3) - Y.col(10 * (body - 1) + 3))
              .norm(),
          1e-12 * s);
      // Kinematic parameters: the same bodies in both models.
      const int last = static_cast<int>(mc.frames.size()) - 1;
      const MatrixX Pf =
          frameKinematicParameterJacobian(mf, df, qf, mf.frameId(mc.frames[last].name));
      EXPECT_LT(test::maxAbsDiff(frameKinematicParameterJacobian(mc, dc, q, last), Pf), 1e-12);
    }
  }
  EXPECT_GT(coupled_total, 15);  // the trees did have couplings, chains among them
}

TEST(Coupling, ConfigurationFunctionsWorkOnIndependentCoordinates) {
  const CoupledPair p = makePair(5, 9);
  const Model& m = p.coupled_robot->model();
  ASSERT_GT(m.couplings.size(), 0u);
  std::mt19937_64 rng(3);
  const VectorX q0 = randomConfiguration(m, rng), q1 = randomConfiguration(m, rng);
  EXPECT_EQ(q0.size(), m.nq);
  EXPECT_EQ(neutralConfiguration(m).size(), m.nq);
  const VectorX dq = difference(m, q0, q1);
  EXPECT_LT((integrate(m, q0, dq) - q1).norm(), 1e-12);
}

TEST(Coupling, AlgorithmsAllocateNothing) {
  const CoupledPair p = makePair(7, 9);
  const Model& m = p.coupled_robot->model();
  ASSERT_GT(m.couplings.size(), 0u);
  Data d(m);
  std::mt19937_64 rng(4);
  const VectorX q = test::randomVector(rng, m.nq), v = test::randomVector(rng, m.nv),
                a = test::randomVector(rng, m.nv);
  const int frame = static_cast<int>(m.frames.size()) - 1;
  VectorX tau = rnea(m, d, q, v, a);
  const auto calls = [&] {
    forwardKinematics(m, d, q, v, a);
    framePlacement(m, d, q, frame);
    computeFrameJacobian(m, d, q, frame);
    frameAccelerationBias(m, d, q, v, frame);
    rnea(m, d, q, v, a);
    crba(m, d, q);
    aba(m, d, q, v, tau);
    nonLinearEffects(m, d, q, v);
    jointTorqueRegressor(m, d, q, v, a);
    jointTorqueParameterDerivative(m, d, q, v, a, 1, 0);
  };
  // The first calls size the mass-matrix and regressor workspaces (set-up,
  // Data::reserveMassMatrix / reserveRegressor); later calls allocate nothing.
  const std::size_t first = test::allocationsDuring(calls);
  if (test::countsMalloc()) {  // Eigen allocates through malloc
    EXPECT_GT(first, 0u);
  }
  const std::size_t n = test::allocationsDuring(calls);
  EXPECT_EQ(n, 0u);
}

// --- sources of couplings and their errors ---

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

const char* kGripperUrdf = R"(<robot name="gripper">
  <link name="palm"><inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="left"><inertial><origin xyz="0 0.02 0.04"/><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="right"><inertial><origin xyz="0 -0.02 0.04"/><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="finger_left" type="prismatic"><parent link="palm"/><child link="left"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>
  <joint name="finger_right" type="prismatic"><parent link="palm"/><child link="right"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_left" multiplier="1" offset="0"/></joint>
</robot>)";

TEST(Coupling, UrdfMimicIsHonouredOrKeptIndependentOnRequest) {
  const std::string path = writeTemp("modyn_gripper.urdf", kGripperUrdf);
  auto robot = loadUrdf(path);
  const Model& m = robot->model();
  EXPECT_EQ(m.nq, 1);
  EXPECT_EQ(m.jointNamesInOrder(), std::vector<std::string>{"finger_left"});
  Data d(m);
  // Opening by s moves both fingers apart by s: the right one along -y.
  forwardKinematics(m, d, vec1(0.01));
  EXPECT_NEAR(d.oMi[m.jointId("finger_left")].p.y(), 0.01, 1e-15);
  EXPECT_NEAR(d.oMi[m.jointId("finger_right")].p.y(), -0.01, 1e-15);
  // Symmetric fingers: gravity (along -z) needs no force; an acceleration needs both masses.
  EXPECT_NEAR(rnea(m, d, vec1(0.01), vec1(0.0), vec1(2.0))(0), 2.0 * 0.2, 1e-14);

  // The URDF round trip keeps the coupling.
  const std::string again = writeTemp("modyn_gripper_again.urdf", toUrdf(m));
  EXPECT_EQ(loadUrdf(again)->model().nq, 1);

  UrdfOptions independent;
  independent.couple_mimics = false;
  auto loose = loadUrdf(path, independent);
  EXPECT_EQ(loose->model().nq, 2);
  EXPECT_EQ(loose->model().mimics.size(), 1u);
}

TEST(Coupling, YamlMimicKeyCouplesJointsOfTheSameScope) {
  const std::string text = R"(name: belt
assemblies:
  finger:
    components:
      - {name: a, type: revolute, axis: z}
      - {name: la, type: link, placement: {xyz: [0.1, 0, 0]}, mass: 0.2, com: [0.05, 0, 0], inertia: {ixx: 1e-4, iyy: 1e-4, izz: 1e-4}}
      - {name: b, type: revolute, axis: z, mimic: {joint: a, multiplier: 0.5}}
      - {name: lb, type: link, placement: {xyz: [0.1, 0, 0]}, mass: 0.1, com: [0.05, 0, 0], inertia: {ixx: 1e-4, iyy: 1e-4, izz: 1e-4}}
    connect:
      - [a, la, b, lb]
    expose: {frame_a: a.frame_a}
components:
  - {name: base, type: base}
  - {name: one, type: finger}
  - {name: two, type: finger}
  - {name: slide, type: prismatic, axis: x, mimic: {joint: lift, multiplier: -1, offset: 0.2}}
  - {name: lift, type: prismatic, axis: z}
  - {name: cart, type: body, mass: 1.0, inertia: {ixx: 1e-2, iyy: 1e-2, izz: 1e-2}}
connect:
  - [base.frame_b, one.frame_a]
  - [base.frame_b, two.frame_a]
  - [base.frame_b, lift, slide, cart]
)";
  auto robot = loadYamlString(text);
  const Model& m = robot->model();
  EXPECT_EQ(m.nq, 3);  // one/a, two/a, lift
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"one/a", "two/a", "lift"}));
  ASSERT_EQ(m.couplings.size(), 3u);
  for (const JointCoupling& c : m.couplings) {
    const std::string& name = m.joint_names[c.body];
    if (name == "slide") {
      EXPECT_EQ(m.joint_names[c.master], "lift");
      EXPECT_EQ(c.ratio, -1.0);
      EXPECT_EQ(c.offset, 0.2);
    } else {
      EXPECT_EQ(m.joint_names[c.master], name.substr(0, 4) + "a");  // each finger's own a
      EXPECT_EQ(c.ratio, 0.5);
    }
  }
  const std::string bad = R"(name: bad
components:
  - {name: base, type: base}
  - {name: j, type: revolute, axis: z,
     mimic: {joint: base}}
  - {name: l, type: body, mass: 1.0, inertia: {ixx: 1e-2, iyy: 1e-2, izz: 1e-2}}
connect:
  - [base.frame_b, j, l]
)";
  try {
    loadYamlString(bad, {}, "bad.yaml");
    ADD_FAILURE() << "accepted a mimic of a base";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "bad.yaml:5: component 'j' 'mimic': 'base' is not a revolute, prismatic or "
                  "screw joint"),
              std::string::npos)
        << e.what();
  }
}

struct ChainRobot {
  Manipulator robot;
  RevoluteJoint* j[4];
  ChainRobot() {
    auto& base = robot.add<Base>("base");
    Connector* prev = &base.frame_b;
    for (int k = 0; k < 4; ++k) {
      const std::string index = std::to_string(k);
      j[k] = &robot.add<RevoluteJoint>(Axis::Z, DRIVEN, std::string("j").append(index));
      auto& l =
          robot.add<Link>(Transform::Translation({0.3, 0, 0}),
                          MassProperties{1.0, Vector3(0.15, 0, 0), Matrix3::Identity() * 1e-2},
                          std::string("l").append(index));
      connect(*prev, j[k]->frame_a);
      connect(j[k]->frame_b, l.frame_a);
      prev = &l.frame_b;
    }
    connect(robot, base);
  }
};

TEST(Coupling, ChainsResolveToTheIndependentJoint) {
  ChainRobot c;
  c.j[3]->couple(*c.j[2], 2.0, 0.1);  // q3 = 2 q2 + 0.1 = 2 (-0.5 q1 + 0.2) + 0.1
  c.j[2]->couple(*c.j[1], -0.5, 0.2);
  c.robot.init();
  const Model& m = c.robot.model();
  ASSERT_EQ(m.nq, 2);
  ASSERT_EQ(m.couplings.size(), 2u);
  const JointCoupling& k3 = m.couplings[1];
  EXPECT_EQ(m.joint_names[k3.body], "j3");
  EXPECT_EQ(m.joint_names[k3.master], "j1");
  EXPECT_DOUBLE_EQ(k3.ratio, -1.0);
  EXPECT_DOUBLE_EQ(k3.offset, 0.5);
}

TEST(Coupling, Errors) {
  {
    ChainRobot c;
    c.j[1]->couple(*c.j[2]);
    c.j[2]->couple(*c.j[1]);
    expectInitError(c.robot, "mimic couplings form a cycle (j1 -> j2 -> j1");
  }
  {
    ChainRobot c;
    c.j[1]->couple(*c.j[1]);
    expectInitError(c.robot, "joint 'j1': a joint cannot be coupled to itself");
  }
  {
    ChainRobot c;
    c.j[1]->couple(*c.j[0]);
    c.robot.options().mimics.push_back({"j1", "j3", 1.0, 0.0});
    expectInitError(c.robot, "joint 'j1' is coupled twice: to 'j0' and to 'j3'");
  }
  {
    ChainRobot c;
    RevoluteJoint outside(Axis::X, DRIVEN, "outside");
    c.j[1]->couple(outside);
    expectInitError(c.robot, "'outside', which is not part of the model");
  }
  {
    ChainRobot c;
    c.j[1]->couple(*c.j[0], std::nan(""));
    expectInitError(c.robot, "coupling ratio and offset must be finite");
  }
  {
    ChainRobot c;
    c.robot.options().mimics.push_back({"j1", "nobody", 1.0, 0.0});
    expectInitError(c.robot, "the model has no moving joint 'nobody'");
  }
  {
    Manipulator robot;
    auto& base = robot.add<Base>("base");
    auto& ff = robot.add<FreeFlyerJoint>("float");
    auto& body =
        robot.add<Link>(Transform::Identity(),
                        MassProperties{1.0, Vector3::Zero(), Matrix3::Identity() * 1e-2}, "trunk");
    auto& r = robot.add<RevoluteJoint>(Axis::Z, DRIVEN, "r");
    auto& l =
        robot.add<Link>(Transform::Identity(),
                        MassProperties{1.0, Vector3(0.1, 0, 0), Matrix3::Identity() * 1e-2}, "l");
    connect(base.frame_b, ff.frame_a);
    connect(ff.frame_b, body.frame_a);
    connect(body.frame_b, r.frame_a);
    connect(r.frame_b, l.frame_a);
    connect(robot, base);
    robot.options().mimics.push_back({"r", "float", 1.0, 0.0});
    expectInitError(robot, "joint 'float' is a free-flyer joint; only one-coordinate joints");
  }
}

TEST(Coupling, InverseKinematicsRefusesCoupledJointsOnThePath) {
  ChainRobot c;
  c.j[3]->couple(*c.j[2]);
  c.robot.init();
  try {
    NumericalIk ik(c.robot.model(), "l3");
    ADD_FAILURE() << "IK accepted a coupled joint";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'j3' on the path to frame 'l3' is coupled"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
