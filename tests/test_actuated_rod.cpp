// The actuated rod (ActuatedRod, YAML `type: actuated_rod`): a linear
// actuator between two spherical joints whose coordinate is the distance
// between their centres. Checked against
//  - tests/data/yaml/stewart_explicit.yaml, whose legs are written out joint
//    by joint: the same platform written with six actuated rods
//    (models/stewart.yaml, the same masses in rod axes) gives the same
//    platform pose, Jacobian, inverse dynamics and cut forces (and passes the
//    closed-form checks of tests/test_parallel_robots.cpp);
//  - a closed form: a boom turned by a rod from the base, whose angle follows
//    from the rod length by the triangle of the pivot, the rod's base point and
//    the boom's rod point; its power balance and a passive motion's energy;
//  - bad input: both ends on one body, limits, YAML errors at their file:line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "modyn/ik/analytic_ik.hpp"
#include "modyn/modyn.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

std::string rodText(const std::string& relative) {
  std::ifstream f(test::sourcePath(relative));
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
std::string rodReplaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}
int rodLineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}
void expectRodYamlError(const std::string& text, int line, const std::string& part) {
  try {
    loadYamlString(text, {}, "rod.yaml");
    ADD_FAILURE() << "loaded; expected an error at line " << line;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("rod.yaml:" + std::to_string(line) + ": ", 0), 0u)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(ActuatedRod, StewartWithSixRodsIsTheExplicitStewart) {
  const auto ref = loadYaml(test::sourcePath("tests/data/yaml/stewart_explicit.yaml"));
  const auto rods = loadYaml(test::sourcePath("models/stewart.yaml"));
  const Model &mr = ref->model(), &ma = rods->model();
  ASSERT_EQ(ma.nbodies, mr.nbodies);
  EXPECT_EQ(ma.jointNamesInOrder(), mr.jointNamesInOrder());  // leg1 .. leg6
  EXPECT_EQ(ma.closure_rows, 18);
  EXPECT_TRUE(ma.warnings.empty());
  // Generated names of leg 1.
  EXPECT_EQ(ma.joint_names[1], "leg1.u1");
  EXPECT_EQ(ma.joint_names[2], "leg1.u2");
  EXPECT_EQ(ma.joint_names[3], "leg1");
  EXPECT_EQ(ma.body_names[1], "leg1.cross");
  EXPECT_EQ(ma.body_names[2], "leg1.cylinder");
  EXPECT_EQ(ma.body_names[3], "leg1.piston");
  EXPECT_EQ(ma.loops[0].rod, "leg1.cut");
  EXPECT_EQ(ma.loops[0].body_a, 3);
  EXPECT_EQ(ma.loops[0].body_b, ma.jointId("platform_joint"));
  for (const char* f : {"leg1", "leg1.u1", "leg1.u2", "leg1.frame_a1", "leg1.frame_a2"})
    EXPECT_TRUE(ma.hasFrame(f)) << f;
  EXPECT_EQ(ma.massComponentId("leg1.piston"), ma.massComponentId("leg1.cylinder") + 1);
  EXPECT_EQ(ma.limits[3].upper, 1.1);
  Data dr(mr), da(ma);
  // The platform and the legs' masses where the explicit model has them (in
  // the world: the rods' bodies have rod axes, the explicit legs' the world's).
  const VectorX home = VectorX::Constant(6, 0.8586587807083299);
  forwardKinematics(mr, dr, home);
  forwardKinematics(ma, da, home);
  for (int b = 1; b < mr.nbodies; ++b) {
    EXPECT_EQ(ma.inertia[b].mass, mr.inertia[b].mass) << b;
    EXPECT_LT((ma.inertia[b].transformed(da.oMi[b]).matrix() -
               mr.inertia[b].transformed(dr.oMi[b]).matrix())
                  .norm(),
              1e-12)
        << b;
  }
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> leg(0.80, 0.92), rate(-0.3, 0.3);
  const int pr = mr.frameId("platform"), pa = ma.frameId("platform");
  for (int k = 0; k < 8; ++k) {
    VectorX q(6), v(6), a(6);
    for (int i = 0; i < 6; ++i) {
      q(i) = leg(rng);
      v(i) = rate(rng);
      a(i) = rate(rng);
    }
    const Transform Tr = framePlacement(mr, dr, q, pr);
    const Transform Ta = framePlacement(ma, da, q, pa);
    EXPECT_LT((Tr.p - Ta.p).norm() + (Tr.R - Ta.R).norm(), 1e-9);
    // The rod's frame "leg1" is its frame_a2 centre: the platform point b_1.
    EXPECT_LT((framePlacement(ma, da, q, ma.frameId("leg1")).p -
               framePlacement(ma, da, q, ma.frameId("leg1.frame_a2")).p)
                  .norm(),
              1e-9);
    EXPECT_LT(test::maxAbsDiff(computeFrameJacobian(mr, dr, q, pr, ReferenceFrame::WorldAligned),
                               computeFrameJacobian(ma, da, q, pa, ReferenceFrame::WorldAligned)),
              1e-9);
    EXPECT_LT(test::maxAbsDiff(rnea(mr, dr, q, v, a), rnea(ma, da, q, v, a)), 1e-9);
    EXPECT_LT(
        test::maxAbsDiff(constraintForces(mr, dr, q, v, a), constraintForces(ma, da, q, v, a)),
        1e-9);
  }
  // The closed-form Stewart IK recognises the rods' model too.
  const std::unique_ptr<AnalyticIk> ik = findAnalyticIk(ma, pa);
  ASSERT_NE(ik, nullptr);
  EXPECT_STREQ(ik->name(), "stewart");
}

TEST(ActuatedRod, LengthNotGivenIsTheDistanceAtTheAssembly) {
  // Without `assembly:` the legs' lengths at the assembly configuration are
  // the distances of their ends there (the platform at home: 0.8587 m).
  std::string text = rodText("models/stewart.yaml");
  for (int k = 0; k < 6; ++k) text = rodReplaced(text, "    assembly: 0.8586587807083299\n", "");
  const auto robot = loadYamlString(text, {}, "rods.yaml");
  const Model& m = robot->model();
  EXPECT_NEAR(m.assembly_q_tree(m.idx_q[m.jointId("leg4")]), 0.8586587807083299, 1e-15);
}

// A boom on a revolute joint about z at the origin, turned by a rod from the
// base point A to the boom point at r along the boom; gravity along -y.
const char* const kBoomYaml = R"(name: boom
gravity: [0, -9.81, 0]
components:
  - {name: base, type: base}
  - {name: pivot, type: revolute, axis: z, mode: dependent}
  - name: boom
    type: link
    mass: 3.0
    com: [0.4, 0, 0]
    inertia: {ixx: 0.001, iyy: 0.1, izz: 0.1}
    ports:
      eye: {xyz: [0.5, 0, 0]}
  - {name: mount, type: fixed, placement: {xyz: [0.2, -0.3, 0], rotation: [[0, 0.7071067811865476, 0.7071067811865476], [0, -0.7071067811865476, 0.7071067811865476], [1, 0, 0]]}}
  - name: ram
    type: actuated_rod
    limits: {lower: 0.3, upper: 0.7}
    cylinder: {mass: 1.0, com: [0, 0, 0.1], inertia: {ixx: 0.004, iyy: 0.004, izz: 0.0005}}
    piston: {mass: 0.5, com: [0, 0, -0.1], inertia: {ixx: 0.002, iyy: 0.002, izz: 0.0002}}
connect:
  - [base, pivot, boom]
  - [base, mount, ram.frame_a1]
  - [boom.eye, ram.frame_a2]
)";

TEST(ActuatedRod, BoomAngleFollowsTheTriangleOfTheRod) {
  const auto robot = loadYamlString(kBoomYaml, {}, "boom.yaml");
  const Model& m = robot->model();
  ASSERT_EQ(m.nq, 1);
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"ram"}));
  Data d(m);
  const Vector3 A(0.2, -0.3, 0.0);
  const double r = 0.5, dA = A.norm(), phiA = std::atan2(A.y(), A.x());
  for (double L : {0.35, 0.42, 0.5, 0.6}) {
    // |r (cos t, sin t) - A| = L: cos(t - phiA) = (r^2 + dA^2 - L^2) / (2 r dA),
    // the branch of the assembly (boom at t = 0, above A's direction).
    const double t = phiA + std::acos((r * r + dA * dA - L * L) / (2 * r * dA));
    const Transform& T = framePlacement(m, d, test::vec1(L), m.frameId("boom"));
    EXPECT_NEAR(std::atan2(T.R(1, 0), T.R(0, 0)), t, 1e-10) << L;
    EXPECT_NEAR((framePlacement(m, d, test::vec1(L), m.frameId("boom.eye")).p - A).norm(), L,
                1e-12);
  }
  std::mt19937_64 rng(52);
  std::uniform_real_distribution<double> leg(0.35, 0.6), rate(-0.5, 0.5);
  for (int k = 0; k < 10; ++k) {
    const VectorX q = test::vec1(leg(rng)), v = test::vec1(rate(rng)), a = test::vec1(rate(rng));
    const VectorX tau = rnea(m, d, q, v, a);
    EXPECT_LT(test::powerBalanceError(m, d, q, v, a, tau), 1e-7);
    EXPECT_NEAR(aba(m, d, q, v, tau)(0), a(0), 1e-9);
    const double h = 1e-6;
    EXPECT_NEAR(
        computeGeneralizedGravity(m, d, q)(0),
        (potentialEnergy(m, d, q + test::vec1(h)) - potentialEnergy(m, d, q - test::vec1(h))) /
            (2 * h),
        1e-6);
  }
  // Released, the boom falls keeping its energy.
  Simulator sim(m, Integrator::RK4, 2e-4);
  sim.setState(test::vec1(0.5), VectorX::Zero(1));
  const double e0 = test::totalEnergy(m, d, sim.q(), sim.v());
  for (int k = 0; k < 300; ++k) sim.step();
  EXPECT_GT(std::abs(sim.v()(0)), 0.05);
  EXPECT_NEAR(test::totalEnergy(m, d, sim.q(), sim.v()), e0, 1e-8 * (1 + std::abs(e0)));
}

TEST(ActuatedRod, TorqueDerivativeByItsPistonMassIsTheFiniteDifference) {
  // The cylinder and piston are mass components of their own: d tau / d m of
  // the piston against models that differ in that mass only.
  const auto robot = loadYamlString(kBoomYaml, {}, "boom.yaml");
  const std::string text = kBoomYaml;
  const double h = 1e-6;
  const auto plus =
      loadYamlString(rodReplaced(text, "mass: 0.5,", "mass: 0.500001,"), {}, "p.yaml");
  const auto minus =
      loadYamlString(rodReplaced(text, "mass: 0.5,", "mass: 0.499999,"), {}, "m.yaml");
  const Model &m = robot->model(), &mp = plus->model(), &mm = minus->model();
  Data d(m), dp(mp), dm(mm);
  const VectorX q = test::vec1(0.47), v = test::vec1(0.3), a = test::vec1(-0.2);
  const VectorX fd = (rnea(mp, dp, q, v, a) - rnea(mm, dm, q, v, a)) / (2 * h);
  const VectorX& dtau = jointTorqueComponentDerivative(
      m, d, q, v, a, m.massComponentId("ram.piston"), MassParameter::Mass);
  EXPECT_GT(std::abs(fd(0)), 0.1);
  EXPECT_NEAR(dtau(0), fd(0), 1e-7 * (1 + std::abs(fd(0))));
}

TEST(ActuatedRod, BadInputIsRefusedAtItsLine) {
  const std::string text = kBoomYaml;
  const int ram = rodLineOf(text, "  - name: ram");
  expectRodYamlError(rodReplaced(text, "  - [boom.eye, ram.frame_a2]", "  - [base, ram.frame_a2]"),
                     ram,
                     "actuated rod 'ram': frame_a1 and frame_a2 are on the same rigid body 'base'");
  expectRodYamlError(rodReplaced(text, "lower: 0.3, upper: 0.7", "lower: 0.8, upper: 0.7"),
                     rodLineOf(text, "    limits: {lower: 0.3"), "lower");
  expectRodYamlError(rodReplaced(text, "    limits:", "    stroke:"),
                     rodLineOf(text, "    limits:"), "unknown key 'stroke' in actuated_rod 'ram'");
  expectRodYamlError(rodReplaced(text, "cylinder: {mass: 1.0,", "cylinder: {mas: 1.0,"),
                     rodLineOf(text, "    cylinder:"), "'cylinder'");
  expectRodYamlError(rodReplaced(text, "    limits:", "    assembly: 0\n    limits:"),
                     rodLineOf(text, "    limits:"), "must be > 0 m");
  expectRodYamlError(rodReplaced(text, "ram.frame_a1]", "ram]"),
                     rodLineOf(text, "  - [base, mount"), "frame_a");
  expectRodYamlError(rodReplaced(text, "mass: 0.5,", "mass: -0.5,"), rodLineOf(text, "    piston:"),
                     "'mass'");
}

TEST(ActuatedRod, BuiltInCpp) {
  // The boom in C++: the same model as the file.
  Manipulator robot("boom");
  auto& base = robot.add<Base>("base");
  auto& pivot = robot.add<RevoluteJoint>(Axis::Z, DEPENDENT, "pivot");
  auto& boom = robot.add<Link>(
      Transform::Identity(),
      MassProperties{3.0, Vector3(0.4, 0, 0), Vector3(0.001, 0.1, 0.1).asDiagonal()}, "boom");
  Connector& eye = boom.addPort("eye", Transform::Translation(Vector3(0.5, 0, 0)));
  Matrix3 R;
  R << 0, M_SQRT1_2, M_SQRT1_2, 0, -M_SQRT1_2, M_SQRT1_2, 1, 0, 0;
  auto& mount = robot.add<FixedJoint>(Transform(R, Vector3(0.2, -0.3, 0)), "mount");
  auto& ram = robot.add<ActuatedRod>("ram");
  ram.setLimits({0.3, 0.7})
      .setCylinder({1.0, Vector3(0, 0, 0.1), Vector3(0.004, 0.004, 0.0005).asDiagonal()})
      .setPiston({0.5, Vector3(0, 0, -0.1), Vector3(0.002, 0.002, 0.0002).asDiagonal()});
  connect(base.frame_b, pivot.frame_a);
  connect(pivot.frame_b, boom.frame_a);
  connect(base.frame_b, mount.frame_a);
  connect(mount.frame_b, ram.frame_a1);
  connect(eye, ram.frame_a2);
  connect(robot, base);
  robot.options().gravity = Vector3(0, -9.81, 0);
  robot.init();
  const auto file = loadYamlString(kBoomYaml, {}, "boom.yaml");
  const Model &m = robot.model(), &mf = file->model();
  Data d(m), df(mf);
  for (double L : {0.4, 0.55}) {
    const VectorX q = test::vec1(L), v = test::vec1(0.2), a = test::vec1(-0.1);
    EXPECT_LT(test::maxAbsDiff(rnea(m, d, q, v, a), rnea(mf, df, q, v, a)), 1e-12);
  }
  EXPECT_EQ(m.limits[m.jointId("ram")].lower, 0.3);
}

}  // namespace
