// The universal joint (UniversalJoint, YAML `type: universal`), checked against
// the same robot written with two explicit revolute joints and a massless link:
//  - a serial arm: every frame's pose, the Jacobian, RNEA, CRBA and ABA agree
//    to 1e-12, and the Jacobian matches finite differences of the poses;
//  - on a loop: the Stewart platform with its legs written out
//    (tests/data/yaml/stewart_explicit.yaml) and one leg's two dependent revolute joints
//    written as one dependent universal joint gives the same platform pose,
//    Jacobian, inverse dynamics and cut forces;
//  - URDF: the arm is written as two revolute joints with a massless link
//    between them and re-imports to the same model;
//  - bad input: parallel or zero axes, a taken generated name, YAML errors at
//    their file:line.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "modyn/math/lie.hpp"
#include "modyn/modyn.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

const Vector3 kUAxis1 = Vector3(1.0, 0.2, -0.1).normalized();
const Vector3 kUAxis2 = Vector3(0.1, 1.0, 0.3).normalized();  // not perpendicular: general

// base - r0 - l0 - U (or U.1, U.cross, U.2) - l1 - p - l2 - tool
std::unique_ptr<Manipulator> universalArm(bool explicit_revolutes) {
  auto robot = std::make_unique<Manipulator>("uarm");
  auto& base = robot->add<Base>("base");
  auto& r0 = robot->add<RevoluteJoint>(Axis::Z, "r0");
  auto& l0 = robot->add<Link>(
      Transform(expSO3(Vector3(0.1, -0.2, 0.3)), Vector3(0.05, 0.0, 0.3)),
      MassProperties{2.0, Vector3(0.01, 0.02, 0.15), Vector3(0.03, 0.04, 0.02).asDiagonal()}, "l0");
  auto& l1 = robot->add<Link>(
      Transform(expSO3(Vector3(-0.3, 0.1, 0.2)), Vector3(0.0, 0.1, 0.4)),
      MassProperties{1.5, Vector3(0.02, 0.05, 0.2), Vector3(0.02, 0.03, 0.01).asDiagonal()}, "l1");
  auto& p = robot->add<PrismaticJoint>(Vector3(0.3, 0.0, 1.0), DRIVEN, "p");
  auto& l2 = robot->add<Link>(
      Transform::Translation(Vector3(0.0, 0.0, 0.2)),
      MassProperties{0.7, Vector3(0.0, 0.01, 0.1), Vector3(0.004, 0.005, 0.003).asDiagonal()},
      "l2");
  auto& tool = robot->add<Body>(0.3, Vector3(0.01, 0.0, 0.02), Matrix3::Identity() * 1e-3, "tool");
  connect(base.frame_b, r0.frame_a);
  connect(r0.frame_b, l0.frame_a);
  if (explicit_revolutes) {
    auto& u1 = robot->add<RevoluteJoint>(kUAxis1, DRIVEN, "U.1");
    auto& cross = robot->add<Link>(Transform::Identity(), MassProperties{}, "U.cross");
    auto& u2 = robot->add<RevoluteJoint>(kUAxis2, DRIVEN, "U.2");
    u1.setLimits({-1.0, 1.2, 2.0, 30.0});
    u2.setLimits({-0.8, 0.9, 3.0, 20.0});
    connect(l0.frame_b, u1.frame_a);
    connect(u1.frame_b, cross.frame_a);
    connect(cross.frame_b, u2.frame_a);
    connect(u2.frame_b, l1.frame_a);
  } else {
    auto& u = robot->add<UniversalJoint>(kUAxis1, kUAxis2, DRIVEN, "U");
    u.setLimits(1, {-1.0, 1.2, 2.0, 30.0}).setLimits(2, {-0.8, 0.9, 3.0, 20.0});
    connect(l0.frame_b, u.frame_a);
    connect(u.frame_b, l1.frame_a);
  }
  connect(l1.frame_b, p.frame_a);
  connect(p.frame_b, l2.frame_a);
  connect(l2.frame_b, tool.frame_a);
  connect(*robot, base);
  robot->init();
  return robot;
}

TEST(UniversalJoint, IsTwoRevoluteJointsWithAMasslessCross) {
  const auto ua = universalArm(false), ra = universalArm(true);
  const Model &mu = ua->model(), &mr = ra->model();
  ASSERT_EQ(mu.nq, 4);
  ASSERT_EQ(mr.nq, 4);
  EXPECT_EQ(mu.jointNamesInOrder(), (std::vector<std::string>{"r0", "U.1", "U.2", "p"}));
  EXPECT_EQ(mu.jointNamesInOrder(), mr.jointNamesInOrder());
  EXPECT_EQ(mu.body_names[mu.jointId("U.1")], "U.cross");
  EXPECT_EQ(mu.limits[mu.jointId("U.2")].upper, 0.9);
  // The same frames, by name, on the same bodies.
  ASSERT_EQ(mu.frames.size(), mr.frames.size());
  for (const Frame& f : mr.frames) {
    ASSERT_TRUE(mu.hasFrame(f.name)) << f.name;
    EXPECT_EQ(mu.frames[mu.frameId(f.name)].body, f.body) << f.name;
  }
  Data du(mu), dr(mr);
  std::mt19937_64 rng(41);
  for (int k = 0; k < 20; ++k) {
    const VectorX q = test::randomVector(rng, 4), v = test::randomVector(rng, 4),
                  a = test::randomVector(rng, 4);
    for (const Frame& f : mr.frames) {
      const Transform& Tu = framePlacement(mu, du, q, mu.frameId(f.name));
      const Transform& Tr = framePlacement(mr, dr, q, mr.frameId(f.name));
      EXPECT_LT((Tu.p - Tr.p).norm() + (Tu.R - Tr.R).norm(), 1e-12) << f.name;
    }
    const Matrix6X Ju = computeFrameJacobian(mu, du, q, mu.frameId("tool"));
    const Matrix6X Jr = computeFrameJacobian(mr, dr, q, mr.frameId("tool"));
    EXPECT_LT(test::maxAbsDiff(Ju, Jr), 1e-12);
    const VectorX tau = rnea(mu, du, q, v, a);
    EXPECT_LT(test::maxAbsDiff(tau, rnea(mr, dr, q, v, a)), 1e-12);
    EXPECT_LT(test::maxAbsDiff(crba(mu, du, q), crba(mr, dr, q)), 1e-12);
    EXPECT_LT(test::maxAbsDiff(aba(mu, du, q, v, tau), aba(mr, dr, q, v, tau)), 1e-12);
    EXPECT_LT(test::maxAbsDiff(aba(mu, du, q, v, tau), a), 1e-10);
  }
}

TEST(UniversalJoint, JacobianMatchesFiniteDifferencesOfThePose) {
  const auto robot = universalArm(false);
  const Model& m = robot->model();
  Data d(m);
  const int tool = m.frameId("tool");
  std::mt19937_64 rng(42);
  for (int k = 0; k < 10; ++k) {
    const VectorX q = test::randomVector(rng, 4);
    const Matrix6X J = computeFrameJacobian(m, d, q, tool, ReferenceFrame::WorldAligned);
    for (int c = 0; c < 4; ++c) {
      const double h = 1e-6;
      VectorX qp = q, qm = q;
      qp(c) += h;
      qm(c) -= h;
      const Transform Tp = framePlacement(m, d, qp, tool);
      const Transform Tm = framePlacement(m, d, qm, tool);
      Vector6 fd;
      fd.head<3>() = (Tp.p - Tm.p) / (2 * h);
      fd.tail<3>() = logSO3(Tp.R * Tm.R.transpose()) / (2 * h);
      EXPECT_LT((fd - J.col(c)).norm(), 1e-8) << "column " << c;
    }
    // The tool turns about axis1 (moved by r0) and axis2 (moved by U.1 too).
    const Transform& Ta = framePlacement(m, d, q, m.frameId("U.1"));
    const Transform& Tb = framePlacement(m, d, q, m.frameId("U.cross"));
    EXPECT_LT((J.col(1).tail<3>() - Ta.R * kUAxis1).norm(), 1e-12);
    EXPECT_LT((J.col(2).tail<3>() - Tb.R * kUAxis2).norm(), 1e-12);
  }
}

TEST(UniversalJoint, BadAxesAndTakenNamesAreRefused) {
  auto make = [](const Vector3& a1, const Vector3& a2, const std::string& other) {
    auto robot = std::make_unique<Manipulator>();
    auto& base = robot->add<Base>("base");
    auto& u = robot->add<UniversalJoint>(a1, a2, DRIVEN, "U");
    auto& l =
        robot->add<Link>(Transform::Identity(),
                         MassProperties{1.0, Vector3::Zero(), Matrix3::Identity() * 0.01}, other);
    connect(base.frame_b, u.frame_a);
    connect(u.frame_b, l.frame_a);
    connect(*robot, base);
    return robot;
  };
  test::expectInitError(*make(Vector3::UnitX(), Vector3(-2.0, 0.0, 0.0), "l"),
                        "universal joint 'U': axis1 (1.000000, 0.000000, 0.000000) and axis2 "
                        "(-2.000000, 0.000000, 0.000000) are parallel");
  test::expectInitError(
      *make(Vector3::Zero(), Vector3::UnitY(), "l"),
      "universal joint 'U': axis1 (0.000000, 0.000000, 0.000000) has zero length");
  for (const char* taken : {"U.1", "U.2", "U.cross", "U"}) {
    const auto r = make(Vector3::UnitX(), Vector3::UnitY(), taken);
    test::expectInitError(*r, std::string("'") + taken + "'");
  }
  test::expectInitError(
      *make(Vector3::UnitX(), Vector3::UnitY(), "U.2"),
      "the name 'U.2' is taken twice: universal joint 'U' (its coordinate 2) gives it to a part "
      "of the model");
  UniversalJoint u(Axis::X, Axis::Y, "U");
  EXPECT_ERROR(u.setLimits(3, {}), ModelError, "universal joint 'U': axis 3 does not exist");
  EXPECT_EQ(u.coordinateName(2), "U.2");
  EXPECT_EQ(u.crossName(), "U.cross");
}

std::string uText(const std::string& relative) {
  std::ifstream f(test::sourcePath(relative));
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
std::string uReplaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(UniversalJoint, DependentOnALoopIsTheStewartLegsTwoRevolutes) {
  const std::string text = uText("tests/data/yaml/stewart_explicit.yaml");
  std::string u =
      uReplaced(text,
                "  - {name: leg1_u1, type: revolute, mode: dependent, axis: [0.3814667341048968, "
                "-0.9243825673233695, 0]}\n"
                "  - {name: leg1_u2, type: revolute, mode: dependent, axis: [0.8612339039363901, "
                "0.3554070535820667, 0.3632657277732082]}\n",
                "  - {name: leg1_u, type: universal, mode: dependent, axis1: [0.3814667341048968, "
                "-0.9243825673233695, 0], axis2: [0.8612339039363901, 0.3554070535820667, "
                "0.3632657277732082]}\n");
  u = uReplaced(u, "leg1_u1, leg1_u2,", "leg1_u,");
  const auto ref = loadYamlString(text, {}, "stewart.yaml");
  const auto uni = loadYamlString(u, {}, "stewart_u.yaml");
  const Model &mr = ref->model(), &mu = uni->model();
  ASSERT_EQ(mu.nbodies, mr.nbodies);
  EXPECT_EQ(mu.joint_names[1], "leg1_u.1");
  EXPECT_EQ(mu.joint_names[2], "leg1_u.2");
  EXPECT_EQ(mu.jointNamesInOrder(), mr.jointNamesInOrder());
  Data dr(mr), du(mu);
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> leg(0.80, 0.92), rate(-0.3, 0.3);
  for (int k = 0; k < 5; ++k) {
    VectorX q(6), v(6), a(6);
    for (int i = 0; i < 6; ++i) {
      q(i) = leg(rng);
      v(i) = rate(rng);
      a(i) = rate(rng);
    }
    const Transform Tr = framePlacement(mr, dr, q, mr.frameId("platform"));
    const Transform Tu = framePlacement(mu, du, q, mu.frameId("platform"));
    EXPECT_LT((Tr.p - Tu.p).norm() + (Tr.R - Tu.R).norm(), 1e-9);
    EXPECT_LT(test::maxAbsDiff(computeFrameJacobian(mr, dr, q, mr.frameId("platform")),
                               computeFrameJacobian(mu, du, q, mu.frameId("platform"))),
              1e-9);
    EXPECT_LT(test::maxAbsDiff(rnea(mr, dr, q, v, a), rnea(mu, du, q, v, a)), 1e-9);
    EXPECT_LT(
        test::maxAbsDiff(constraintForces(mr, dr, q, v, a), constraintForces(mu, du, q, v, a)),
        1e-9);
  }
}

void expectUYamlError(const std::string& text, int line, const std::string& part) {
  try {
    loadYamlString(text, {}, "u.yaml");
    ADD_FAILURE() << "loaded; expected an error at line " << line;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("u.yaml:" + std::to_string(line) + ": ", 0), 0u)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

const char* const kUYaml = R"(name: uarm
components:
  - {name: base, type: base}
  - {name: U, type: universal, axis1: x, axis2: [0, 1, 0], limits1: {lower: -1, upper: 1}, assembly2: 0.1}
  - {name: arm, type: link, mass: 1.0, com: [0, 0, 0.2], inertia: {ixx: 0.01, iyy: 0.01, izz: 0.001}, placement: {xyz: [0, 0, 0.4]}}
connect:
  - [base, U, arm]
)";

TEST(UniversalJoint, YamlTypeUniversal) {
  const auto robot = loadYamlString(kUYaml, {}, "u.yaml");
  const Model& m = robot->model();
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"U.1", "U.2"}));
  EXPECT_EQ(m.joint_type[1], JointType::RevoluteX);
  EXPECT_EQ(m.joint_type[2], JointType::RevoluteY);
  EXPECT_EQ(m.limits[1].lower, -1.0);
  EXPECT_EQ(m.body_names[1], "U.cross");
  EXPECT_EQ(m.body_names[2], "arm");
  const std::string text = kUYaml;
  expectUYamlError(
      uReplaced(text, "axis2: [0, 1, 0]", "axis2: -x"), 4,
      "universal joint 'U': axis1 (1.000000, 0.000000, 0.000000) and axis2 (-1.000000");
  expectUYamlError(uReplaced(text, "axis2: [0, 1, 0]", "axis2: [2, 0, 0]"), 4,
                   "are parallel; a universal joint turns about two axes that are not");
  expectUYamlError(uReplaced(text, "axis1: x", "axis: x"), 4,
                   "unknown key 'axis' in universal 'U'");
  expectUYamlError(uReplaced(text, "axis1: x, ", ""), 4, "missing required key 'axis1'");
  expectUYamlError(uReplaced(text, "limits1: {lower: -1, upper: 1}", "limits: {lower: -1}"), 4,
                   "unknown key 'limits'");
}

TEST(UniversalJoint, InAnAssemblyAndErrorsAboutItsCoordinates) {
  // In an assembly its names are qualified like any part's.
  const char* const text = R"(name: wrists
assemblies:
  wrist:
    components:
      - {name: U, type: universal, axis1: z, axis2: x}
      - {name: hand, type: link, mass: 0.5, com: [0, 0, 0.05], inertia: {ixx: 0.001, iyy: 0.001, izz: 0.0005}}
    connect:
      - [U, hand]
    expose: {frame_a: U.frame_a, frame_b: hand.frame_b}
components:
  - {name: base, type: base}
  - {name: left, type: wrist}
connect:
  - [base, left]
)";
  const auto robot = loadYamlString(text, {}, "u.yaml");
  const Model& m = robot->model();
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"left/U.1", "left/U.2"}));
  EXPECT_EQ(m.body_names[1], "left/U.cross");
  EXPECT_EQ(m.joint_type[1], JointType::RevoluteZ);
  // An error about one of its coordinates is reported at the joint's line:
  // dependent, on no loop.
  expectUYamlError(uReplaced(kUYaml, "type: universal,", "type: universal, mode: dependent,"), 4,
                   "joint 'U.1' is DEPENDENT but lies on no loop");
}

TEST(UniversalJoint, UrdfWritesTwoRevoluteJointsAndAMasslessLink) {
  const auto robot = universalArm(false);
  const Model& m = robot->model();
  const std::string xml = toUrdf(m);
  EXPECT_NE(xml.find("<joint name=\"U.1\" type=\"revolute\">"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<joint name=\"U.2\" type=\"revolute\">"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<link name=\"U.cross\"/>"), std::string::npos) << xml;  // massless
  const auto back = loadUrdfString(xml, {}, "uarm.urdf");
  const Model& mb = back->model();
  EXPECT_EQ(mb.jointNamesInOrder(), m.jointNamesInOrder());
  Data d(m), db(mb);
  std::mt19937_64 rng(44);
  for (int k = 0; k < 10; ++k) {
    const VectorX q = test::randomVector(rng, 4), v = test::randomVector(rng, 4),
                  a = test::randomVector(rng, 4);
    for (const char* f : {"U.1", "U.cross", "U.2", "l1", "tool"}) {
      const Transform& T = framePlacement(m, d, q, m.frameId(f));
      const Transform& Tb = framePlacement(mb, db, q, mb.frameId(f));
      EXPECT_LT((T.p - Tb.p).norm() + (T.R - Tb.R).norm(), 1e-12) << f;
    }
    EXPECT_LT(test::maxAbsDiff(rnea(m, d, q, v, a), rnea(mb, db, q, v, a)), 1e-12);
    EXPECT_LT(test::maxAbsDiff(crba(m, d, q), crba(mb, db, q)), 1e-12);
  }
  // Closed loops and spherical joints stay refused.
  const auto stewart = loadYaml(test::sourcePath("tests/data/yaml/stewart_explicit.yaml"));
  EXPECT_ERROR(toUrdf(stewart->model()), Error,
               "toUrdf: model 'stewart' has 6 closed loops (closed by spherical cut joint "
               "'leg1_top'), which URDF "
               "cannot express");
  const auto rods = loadYaml(test::sourcePath("models/stewart.yaml"));
  EXPECT_ERROR(toUrdf(rods->model()), Error,
               "closed loops (closed by spherical cut joint 'leg1.cut')");
  Manipulator ball("ball");
  auto& base = ball.add<Base>("base");
  auto& s = ball.add<SphericalJoint>("s");
  auto& l =
      ball.add<Link>(Transform::Identity(),
                     MassProperties{1.0, Vector3(0, 0, 0.1), Matrix3::Identity() * 0.01}, "l");
  connect(base.frame_b, s.frame_a);
  connect(s.frame_b, l.frame_a);
  connect(ball, base);
  ball.init();
  EXPECT_ERROR(toUrdf(ball.model()), Error,
               "joint 's' is a spherical joint, which URDF cannot express");
}

}  // namespace
