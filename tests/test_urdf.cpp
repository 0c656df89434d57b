// URDF import and export: the mapping onto components, the joint-order rule,
// closed-form kinematics and inertias, every parse error with its line, the
// inertia warnings of romeo_small, and export/re-import round trips.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

const double kPi = 3.14159265358979323846;

std::string dataPath(const std::string& name) {
  return test::sourcePath("tests/data/urdf/" + name);
}

// Message of the ParseError thrown by loading `xml`, and its line.
struct Failure {
  std::string message;
  int line = -1;
};
Failure parseFailure(const std::string& xml, const UrdfOptions& o = {}) {
  try {
    loadUrdfString(xml, o, "test.urdf");
  } catch (const ParseError& e) {
    return {e.what(), e.line()};
  } catch (const std::exception& e) {
    return {std::string("not a ParseError: ") + e.what(), -2};
  }
  return {"no error", -3};
}

// ----------------------------------------------------------------------------
// Mapping
// ----------------------------------------------------------------------------

// Two-link planar arm, joints listed before links and in reverse order.
const char* kPlanarArm = R"(<?xml version="1.0"?>
<robot name="planar">
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0.7 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="fore"/>
    <child link="tip"/>
    <origin xyz="0.4 0 0"/>
  </joint>
  <joint name="shoulder" type="continuous">
    <parent link="base_link"/>
    <child link="upper"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="base_link"/>
  <link name="upper">
    <inertial><origin xyz="0.35 0 0"/><mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.2 0 0"/><mass value="1"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="tip"/>
</robot>)";

TEST(UrdfImport, PlanarArmMatchesClosedForm) {
  auto robot = loadUrdfString(kPlanarArm);
  const Model& m = robot->model();
  EXPECT_EQ(m.name, "planar");
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"shoulder", "elbow"}));
  EXPECT_EQ(m.joint_type[1], JointType::RevoluteZ);
  EXPECT_TRUE(std::isinf(m.limits[1].lower) && std::isinf(m.limits[1].upper));  // continuous
  EXPECT_EQ(m.limits[2].lower, -2.0);
  EXPECT_EQ(m.limits[2].upper, 2.0);
  EXPECT_EQ(m.limits[2].effort, 10.0);
  EXPECT_EQ(m.limits[2].velocity, 3.0);
  // A frame for the base, every link and every joint.
  for (const char* f :
       {"world", "base_link", "upper", "fore", "tip", "shoulder", "elbow", "tip_joint"})
    EXPECT_TRUE(m.hasFrame(f)) << f;
  EXPECT_EQ(m.frames[m.frameId("world")].kind, FrameKind::Base);
  EXPECT_EQ(m.frames[m.frameId("tip")].kind, FrameKind::Link);
  EXPECT_EQ(m.body_names[1], "upper");
  EXPECT_EQ(m.body_names[2], "fore");
  EXPECT_EQ(m.inertia[2].mass, 1.0);

  Data d(m);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 10; ++k) {
    const double q1 = u(rng), q2 = u(rng);
    forwardKinematics(m, d, Eigen::Vector2d(q1, q2));
    updateFramePlacements(m, d);
    const Transform& tip = d.oMf[m.frameId("tip")];
    const Vector3 p(0.7 * std::cos(q1) + 0.4 * std::cos(q1 + q2),
                    0.7 * std::sin(q1) + 0.4 * std::sin(q1 + q2), 0.3);
    EXPECT_LT((tip.p - p).norm(), 1e-14);
    EXPECT_NEAR(std::atan2(tip.R(1, 0), tip.R(0, 0)), std::remainder(q1 + q2, 2 * kPi), 1e-14);
  }
}

TEST(UrdfImport, EdgeCasesFile) {
  auto robot = loadUrdf(dataPath("edge_cases.urdf"));
  const Model& m = robot->model();
  // A link is called "world": the base is "__world__", the link keeps its name.
  EXPECT_EQ(m.frames[0].name, "__world__");
  EXPECT_EQ(m.frames[0].kind, FrameKind::Base);
  EXPECT_EQ(m.frames[m.frameId("world")].kind, FrameKind::Link);
  // Root is "root"; children of "world" in byte order of joint names: a_spin, z_slide.
  // z_slide mimics a_spin: coupled, it has no coordinate of its own.
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"a_spin", "free"}));
  EXPECT_EQ(m.nq, 1 + 7);
  EXPECT_EQ(m.nv, 1 + 6);
  EXPECT_EQ(m.nq_tree, 1 + 1 + 7);
  ASSERT_EQ(m.couplings.size(), 1u);
  EXPECT_EQ(m.couplings[0].body, m.jointId("z_slide"));
  EXPECT_EQ(m.couplings[0].master, m.jointId("a_spin"));
  // Kept independent on request, in the model's depth-first order.
  UrdfOptions loose;
  loose.couple_mimics = false;
  auto independent = loadUrdf(dataPath("edge_cases.urdf"), loose);
  EXPECT_EQ(independent->model().jointNamesInOrder(),
            (std::vector<std::string>{"a_spin", "z_slide", "free"}));
  EXPECT_EQ(independent->model().nq, 1 + 1 + 7);
  EXPECT_TRUE(independent->model().couplings.empty());
  EXPECT_EQ(m.joint_type[m.jointId("a_spin")], JointType::RevoluteX);    // default axis 1 0 0
  EXPECT_EQ(m.joint_type[m.jointId("z_slide")], JointType::PrismaticZ);  // "0 0 2" normalised
  EXPECT_EQ(m.joint_type[m.jointId("free")], JointType::FreeFlyer);
  const JointLimits& cont = m.limits[m.jointId("a_spin")];
  EXPECT_TRUE(std::isinf(cont.lower) && cont.lower < 0 && std::isinf(cont.upper) && cont.upper > 0);
  EXPECT_EQ(cont.effort, 3.0);
  EXPECT_EQ(cont.velocity, 4.0);
  const JointLimits& slide = m.limits[m.jointId("z_slide")];
  EXPECT_EQ(slide.lower, -0.5);
  EXPECT_EQ(slide.upper, 0.5);
  EXPECT_TRUE(std::isinf(slide.effort));  // no effort given
  ASSERT_EQ(m.mimics.size(), 1u);
  EXPECT_EQ(m.mimics[0].joint, "z_slide");
  EXPECT_EQ(m.mimics[0].mimicked, "a_spin");
  EXPECT_EQ(m.mimics[0].multiplier, -2.0);
  EXPECT_EQ(m.mimics[0].offset, 0.25);

  // Inertial rotated by yaw pi/2: diag(1, 2, 2.5) in the inertial frame is
  // diag(2, 1, 2.5) in link axes; the com is the inertial origin.
  const Inertia& wheel = m.inertia[m.jointId("a_spin")];
  EXPECT_EQ(wheel.mass, 2.0);
  EXPECT_LT((wheel.com - Vector3(0.1, 0.2, 0.3)).norm(), 1e-15);
  EXPECT_LT(
      (wheel.I_com - Vector3(2.0, 1.0, 2.5).asDiagonal().toDenseMatrix()).cwiseAbs().maxCoeff(),
      1e-15);

  // The "world" link sits at (0, 0, 1) rotated by yaw pi/2; a_spin at x = 1 in it.
  Data d(m);
  forwardKinematics(m, d, neutralConfiguration(m));
  updateFramePlacements(m, d);
  EXPECT_LT((d.oMf[m.frameId("wheel")].p - Vector3(0, 1, 1)).norm(), 1e-15);
  // z_slide follows a_spin: -2 * 0 + 0.25 m along its axis (z).
  EXPECT_LT((d.oMf[m.frameId("drone")].p - Vector3(0, 0, 1.25)).norm(), 1e-15);
  // Without the coupling it stays at its zero.
  const Model& mi = independent->model();
  Data di(mi);
  forwardKinematics(mi, di, neutralConfiguration(mi));
  updateFramePlacements(mi, di);
  EXPECT_LT((di.oMf[mi.frameId("drone")].p - Vector3(0, 0, 1)).norm(), 1e-15);
}

TEST(UrdfImport, FloatingBaseOption) {
  auto fixed = loadUrdf(test::sharedPath("robots/solo12.urdf"));
  auto floating = loadUrdf(test::sharedPath("robots/solo12.urdf"), {.floating_base = true});
  const Model& a = fixed->model();
  const Model& b = floating->model();
  EXPECT_EQ(b.nq, a.nq + 7);
  EXPECT_EQ(b.nv, a.nv + 6);
  EXPECT_EQ(b.joint_type[1], JointType::FreeFlyer);
  EXPECT_EQ(b.joint_names[1], "root_joint");
  std::vector<std::string> names = a.jointNamesInOrder();
  names.insert(names.begin(), "root_joint");
  EXPECT_EQ(b.jointNamesInOrder(), names);
  // At a free-flyer pose T, every frame is T times its fixed-base pose.
  std::mt19937_64 rng(5);
  const VectorX qa = randomConfiguration(a, rng);
  VectorX qb = randomConfiguration(b, rng);
  qb.tail(a.nq) = qa;
  Data da(a), db(b);
  forwardKinematics(a, da, qa);
  updateFramePlacements(a, da);
  forwardKinematics(b, db, qb);
  updateFramePlacements(b, db);
  const Transform T(Eigen::Quaterniond(qb(6), qb(3), qb(4), qb(5)).toRotationMatrix(),
                    qb.head<3>());
  for (size_t f = 0; f < a.frames.size(); ++f) {
    const int g = b.frameId(a.frames[f].name);
    if (b.frames[g].body == 0) continue;  // the base frame stays at the world origin
    EXPECT_TRUE((T * da.oMf[f]).isApprox(db.oMf[g], 1e-12)) << a.frames[f].name;
  }
}

TEST(UrdfImport, LoadModelDispatchesUrdf) {
  auto robot = loadModel(test::sharedPath("robots/ur5.urdf"));
  EXPECT_EQ(robot->model().nq, 6);
  EXPECT_TRUE(robot->model().hasFrame("tool0"));
}

// ----------------------------------------------------------------------------
// Inertias
// ----------------------------------------------------------------------------

TEST(UrdfInertia, RomeoLoadsWithWarningsNamingTheArmLinks) {
  auto robot = loadUrdf(test::sharedPath("robots/romeo_small.urdf"));
  const Model& m = robot->model();
  ASSERT_EQ(m.warnings.size(), 2u);
  EXPECT_NE(m.warnings[0].find("link 'RShoulderYawLink'"), std::string::npos) << m.warnings[0];
  EXPECT_NE(m.warnings[1].find("link 'RElbowYawLink'"), std::string::npos) << m.warnings[1];
  for (const std::string& w : m.warnings)
    EXPECT_NE(w.find("triangle inequality"), std::string::npos) << w;

  // Independent check from the file's numbers: the largest principal moment of
  // RShoulderYawLink exceeds the sum of the other two (its izz looks like a
  // decimal slip: the mirror link LShoulderYawLink has ten times it, and passes).
  auto principal = [](const Matrix3& I) {
    return Eigen::SelfAdjointEigenSolver<Matrix3>(I).eigenvalues();
  };
  const Vector3 r = principal(Inertia::Tensor(0.000742356, 0.000617202, 5.98521e-06, 0.00649989,
                                              -1.07417e-06, 0.000664209));
  EXPECT_GT(r(2), r(0) + r(1));
  const Vector3 l = principal(Inertia::Tensor(0.000742818, -0.000617675, -7.28438e-05, 0.00650202,
                                              -1.25157e-05, 0.00664434));
  EXPECT_LE(l(2), l(0) + l(1));
}

TEST(UrdfInertia, StrictOptionRejectsNamingTheLink) {
  try {
    loadUrdf(test::sharedPath("robots/romeo_small.urdf"), {.strict_inertia = true});
    FAIL() << "strict_inertia accepted romeo_small";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("link 'RShoulderYawLink'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("triangle inequality"), std::string::npos) << e.what();
  }
  // Files with physical inertias load strictly, without warnings.
  for (const char* r : {"ur5", "panda", "iiwa14", "solo12"}) {
    auto robot =
        loadUrdf(test::sharedPath(std::string("robots/") + r + ".urdf"), {.strict_inertia = true});
    EXPECT_TRUE(robot->model().warnings.empty()) << r;
  }
}

TEST(UrdfInertia, NotPositiveDefiniteWarnsOrRejects) {
  const std::string xml = R"(<robot name="r"><link name="a"/><link name="flat">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="-1"/></inertial></link>
    <joint name="j" type="continuous"><parent link="a"/><child link="flat"/></joint></robot>)";
  auto robot = loadUrdfString(xml);
  ASSERT_EQ(robot->model().warnings.size(), 1u);
  EXPECT_NE(robot->model().warnings[0].find("link 'flat'"), std::string::npos);
  EXPECT_NE(robot->model().warnings[0].find("not positive definite"), std::string::npos);
  EXPECT_THROW(loadUrdfString(xml, {.strict_inertia = true}), ModelError);
}

// ----------------------------------------------------------------------------
// Drives: <transmission>, <dynamics> and <modyn:spring>
// ----------------------------------------------------------------------------

// A pendulum (point mass m at distance l below a y-axis joint, plus a
// rod inertia about its centre) on a geared drive with friction and a spring.
std::string pendulum(const std::string& joint_extra, const std::string& robot_extra) {
  return R"(<robot name="pendulum" xmlns:modyn="urn:modyn:urdf">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.4"/><mass value="2"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="swing" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3"/>)" +
         joint_extra + R"(
  </joint>)" +
         robot_extra + "\n</robot>";
}

TEST(UrdfDrives, TransmissionDynamicsAndSpringMakeTheDrive) {
  const std::string xml = pendulum(
      R"(<dynamics damping="0.7" friction="0.25"/><modyn:spring stiffness="12" rest="0.1"/>)",
      R"(<transmission name="swing_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="swing"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="swing_motor">
      <mechanicalReduction>-40</mechanicalReduction>
      <modyn:rotorInertia>2.5e-5</modyn:rotorInertia>
    </actuator>
  </transmission>)");
  auto robot = loadUrdfString(xml, {}, "pendulum.urdf");
  const Model& m = robot->model();
  ASSERT_EQ(m.nv, 1);
  EXPECT_EQ(m.gear_ratio[1], -40.0);
  EXPECT_DOUBLE_EQ(m.armature[1], 1600 * 2.5e-5);
  EXPECT_EQ(m.damping[1], 0.7);
  EXPECT_EQ(m.coulomb[1], 0.25);
  EXPECT_EQ(m.stiffness[1], 12.0);
  EXPECT_EQ(m.rest[1], 0.1);
  EXPECT_TRUE(m.warnings.empty());
  // Closed form: (m l^2 + Iyy + r^2 J) qdd + m g l sin q + damping qd +
  // friction sign(qd) + stiffness (q - rest) = tau.
  Data d(m);
  const double mass = 2, l = 0.4, I = 0.03 + mass * l * l + 1600 * 2.5e-5, g = 9.81;
  for (const double q : {-1.2, 0.0, 0.4, 2.0})
    for (const double v : {-0.8, 0.6}) {
      const double a = 1.3 - q;
      const double tau =
          I * a + mass * g * l * std::sin(q) + 0.7 * v + 0.25 * (v > 0 ? 1 : -1) + 12 * (q - 0.1);
      const VectorX tq =
          rnea(m, d, VectorX::Constant(1, q), VectorX::Constant(1, v), VectorX::Constant(1, a));
      EXPECT_NEAR(tq[0], tau, 1e-12) << q << " " << v;
      EXPECT_NEAR(crba(m, d, VectorX::Constant(1, q))(0, 0), I, 1e-14);
    }
}

// ROS 1's old format: type attribute, <mechanicalReduction> under <transmission>.
TEST(UrdfDrives, OldStyleTransmission) {
  auto robot = loadUrdfString(pendulum("", R"(
  <transmission name="t" type="pr2_mechanism_model/SimpleTransmission">
    <joint name="swing"/><actuator name="motor"/>
    <mechanicalReduction>80</mechanicalReduction>
  </transmission>)"));
  EXPECT_EQ(robot->model().gear_ratio[1], 80.0);
  EXPECT_EQ(robot->model().armature[1], 0.0);  // no rotor inertia given: a ratio alone adds none
}

// Differentials and other multi-joint transmissions are not modelled: the model
// loads without them and says so in Model::warnings, naming file and line.
TEST(UrdfDrives, OtherTransmissionsAreWarnings) {
  auto robot = loadUrdfString(pendulum("", R"(
  <transmission name="wrist">
    <type>transmission_interface/DifferentialTransmission</type>
    <joint name="swing"/><joint name="swing"/>
    <actuator name="m1"><mechanicalReduction>10</mechanicalReduction></actuator>
    <actuator name="m2"><mechanicalReduction>10</mechanicalReduction></actuator>
  </transmission>)"),
                              {}, "diff.urdf");
  const Model& m = robot->model();
  EXPECT_EQ(m.gear_ratio[1], 1.0);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.warnings[0],
            "diff.urdf:11: transmission 'wrist' (transmission_interface/DifferentialTransmission, "
            "2 joints, 2 "
            "actuators) is not a simple transmission; modyn ignores it (no gear on its joints)");
}

// ----------------------------------------------------------------------------
// Errors: each ParseError names the file, the line and the element
// ----------------------------------------------------------------------------

struct ErrorCase {
  const char* name;
  std::string xml;
  int line;
  std::vector<std::string> expected;  // substrings of the message
};

std::string robot(const std::string& body) {
  return "<robot name=\"r\">\n" + body + "\n</robot>";
}
// line 2: link a, line 3: link b, line 4 the body.
std::string ab(const std::string& body) {
  return robot("<link name=\"a\"/>\n<link name=\"b\"/>\n" + body);
}
std::string joint(const std::string& attrs, const std::string& inner) {
  return "<joint " + attrs + ">" + inner + "</joint>";
}
const std::string kPC = "<parent link=\"a\"/><child link=\"b\"/>";

class UrdfErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(UrdfErrors, MessageNamesLineAndProblem) {
  const ErrorCase& c = GetParam();
  const Failure f = parseFailure(c.xml);
  EXPECT_EQ(f.line, c.line) << f.message;
  EXPECT_EQ(f.message.rfind("test.urdf:" + std::to_string(c.line) + ": ", 0), 0u) << f.message;
  for (const std::string& s : c.expected)
    EXPECT_NE(f.message.find(s), std::string::npos) << f.message << "\n  lacks: " << s;
}

const std::string kRev = "name=\"j\" type=\"revolute\"";
const std::string kLim = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
// Revolute joint j (line 4) driven by transmission t whose actuator's content
// `inner` starts on line 6.
std::string actuator(const std::string& inner) {
  return ab(joint(kRev, kPC + kLim) +
            "\n<transmission name=\"t\"><joint name=\"j\"/><actuator name=\"m\">\n" + inner +
            "</actuator></transmission>");
}

INSTANTIATE_TEST_SUITE_P(
    All, UrdfErrors,
    ::testing::Values(
        ErrorCase{"MalformedXml",
                  "<robot name=\"r\">\n<link name=\"a\">\n</robot>",
                  2,
                  {"malformed XML: mismatched element (XMLElement name=link)"}},
        ErrorCase{"EmptyDocument", "", 1, {"malformed XML: empty document"}},
        ErrorCase{"NotRobot",
                  "<?xml version=\"1.0\"?>\n<model/>",
                  2,
                  {"root element is <model>", "<robot>"}},
        ErrorCase{"NoLinks", "<robot name=\"r\">\n</robot>", 1, {"no <link>"}},
        ErrorCase{"LinkWithoutName", robot("<link/>"), 2, {"<link> has no 'name' attribute"}},
        ErrorCase{
            "DuplicateLink", ab("<link name=\"a\"/>"), 4, {"link 'a' is defined twice", "line 2"}},
        ErrorCase{"JointWithoutName",
                  ab(joint("type=\"fixed\"", kPC)),
                  4,
                  {"<joint> has no 'name' attribute"}},
        ErrorCase{"JointWithoutType",
                  ab(joint("name=\"j\"", kPC)),
                  4,
                  {"joint 'j' has no 'type' attribute"}},
        ErrorCase{"UnknownType",
                  ab(joint("name=\"j\" type=\"ball\"", kPC)),
                  4,
                  {"joint 'j' has unknown type 'ball'",
                   "revolute, continuous, prismatic, fixed or floating"}},
        ErrorCase{"PlanarRejected",
                  ab(joint("name=\"j\" type=\"planar\"", kPC)),
                  4,
                  {"joint 'j'", "planar joints are not supported"}},
        ErrorCase{"JointWithoutParent",
                  ab(joint("name=\"j\" type=\"fixed\"", "<child link=\"b\"/>")),
                  4,
                  {"joint 'j' has no <parent> element"}},
        ErrorCase{"JointWithoutChild",
                  ab(joint("name=\"j\" type=\"fixed\"", "<parent link=\"a\"/>")),
                  4,
                  {"joint 'j' has no <child> element"}},
        ErrorCase{"ParentWithoutLink",
                  ab(joint("name=\"j\" type=\"fixed\"", "\n<parent/><child link=\"b\"/>")),
                  5,
                  {"<parent> of joint 'j' has no 'link' attribute"}},
        ErrorCase{"UnknownParent",
                  ab(joint("name=\"j\" type=\"fixed\"", "<parent link=\"x\"/><child link=\"b\"/>")),
                  4,
                  {"joint 'j': parent link 'x' is not defined"}},
        ErrorCase{"UnknownChild",
                  ab(joint("name=\"j\" type=\"fixed\"", "<parent link=\"a\"/><child link=\"y\"/>")),
                  4,
                  {"joint 'j': child link 'y' is not defined"}},
        ErrorCase{"SelfJoint",
                  ab(joint("name=\"j\" type=\"fixed\"", "<parent link=\"a\"/><child link=\"a\"/>")),
                  4,
                  {"joint 'j' has link 'a' as both parent and child"}},
        ErrorCase{"DuplicateJoint",
                  ab(joint("name=\"j\" type=\"fixed\"", kPC) + "\n" +
                     joint("name=\"j\" type=\"fixed\"", kPC)),
                  5,
                  {"joint 'j' is defined twice (first at line 4)"}},
        ErrorCase{"JointNamedLikeLink",
                  ab(joint("name=\"b\" type=\"fixed\"", kPC)),
                  4,
                  {"joint 'b' has the name of the link defined at line 3"}},
        ErrorCase{"TwoRoots",
                  ab("<link name=\"c\"/>\n" + joint("name=\"j\" type=\"fixed\"", kPC)),
                  4,
                  {"2 links are not the child of any joint", "'a' (line 2)", "'c' (line 4)",
                   "exactly one root"}},
        ErrorCase{
            "CycleWithoutRoot",
            ab(joint("name=\"ab\" type=\"fixed\"", kPC) + "\n" +
               joint("name=\"ba\" type=\"fixed\"", "<parent link=\"b\"/><child link=\"a\"/>")),
            4,
            {"joints 'ab', 'ba' form a cycle", "no link is the root"}},
        ErrorCase{"NonNumericXyz",
                  ab(joint(kRev, kPC + "\n<origin xyz=\"0 abc 0\"/>" + kLim)),
                  5,
                  {"<origin> of joint 'j'", "xyz=\"0 abc 0\"", "'abc' is not a number"}},
        ErrorCase{"TwoNumbersXyz",
                  ab(joint(kRev, kPC + "\n<origin xyz=\"0 1\"/>" + kLim)),
                  5,
                  {"<origin> of joint 'j'", "has 2 numbers; expected 3"}},
        ErrorCase{"FourNumbersRpy",
                  ab(joint(kRev, kPC + "\n<origin rpy=\"0 1 2 3\"/>" + kLim)),
                  5,
                  {"rpy=\"0 1 2 3\" has 4 numbers; expected 3"}},
        ErrorCase{"NanAxis",
                  ab(joint(kRev, kPC + "\n<axis xyz=\"0 nan 1\"/>" + kLim)),
                  5,
                  {"<axis> of joint 'j'", "'nan' is not a number"}},
        ErrorCase{"InfiniteOrigin",
                  ab(joint(kRev, kPC + "\n<origin xyz=\"inf 0 0\"/>" + kLim)),
                  5,
                  {"'inf' is not finite"}},
        ErrorCase{"ZeroAxis",
                  ab(joint(kRev, kPC + "\n<axis xyz=\"0 0 0\"/>" + kLim)),
                  5,
                  {"<axis> of joint 'j' has zero length"}},
        ErrorCase{"RevoluteWithoutLimit",
                  ab(joint(kRev, kPC)),
                  4,
                  {"joint 'j' (revolute) has no <limit>"}},
        ErrorCase{"LowerAboveUpper",
                  ab(joint(kRev, kPC + "\n<limit lower=\"1\" upper=\"-1\"/>")),
                  5,
                  {"<limit> of joint 'j': lower 1 is above upper -1"}},
        ErrorCase{"NonNumericLimit",
                  ab(joint(kRev, kPC + "\n<limit lower=\"-1\" upper=\"one\"/>")),
                  5,
                  {"<limit> of joint 'j'", "'one' is not a number"}},
        ErrorCase{"NegativeEffort",
                  ab(joint(kRev, kPC + "\n<limit lower=\"-1\" upper=\"1\" effort=\"-3\"/>")),
                  5,
                  {"<limit> of joint 'j': effort and velocity must be >= 0"}},
        ErrorCase{"MimicUnknownJoint",
                  ab(joint(kRev, kPC + kLim + "\n<mimic joint=\"nobody\"/>")),
                  5,
                  {"<mimic> of joint 'j' names joint 'nobody', which is not defined"}},
        ErrorCase{"MimicWithoutJoint",
                  ab(joint(kRev, kPC + kLim + "\n<mimic multiplier=\"2\"/>")),
                  5,
                  {"<mimic> of joint 'j' has no 'joint' attribute"}},
        ErrorCase{"MimicOfFixed",
                  robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\n" +
                        joint("name=\"f\" type=\"fixed\"", kPC) + "\n" +
                        joint("name=\"j\" type=\"continuous\"",
                              "<parent link=\"b\"/><child link=\"c\"/>\n<mimic joint=\"f\"/>")),
                  5,
                  {"<mimic> of joint 'j' (continuous) mimics 'f' (fixed)"}},
        ErrorCase{"InertialWithoutMass",
                  robot("<link name=\"a\">\n<inertial>\n<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
                        "iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
                        "</inertial></link>"),
                  3,
                  {"<inertial> of link 'a' has no <mass> element"}},
        ErrorCase{"InertiaMissingIzz",
                  robot("<link name=\"a\"><inertial><mass value=\"1\"/>\n<inertia ixx=\"1\" "
                        "ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\"/>"
                        "</inertial></link>"),
                  3,
                  {"<inertia> of link 'a' has no 'izz' attribute"}},
        ErrorCase{"NonNumericMass",
                  robot("<link name=\"a\"><inertial>\n<mass value=\"heavy\"/></inertial></link>"),
                  3,
                  {"<mass> of link 'a'", "'heavy' is not a number"}},
        ErrorCase{"NegativeMass",
                  robot("<link name=\"a\"><inertial>\n<mass value=\"-2\"/><inertia ixx=\"1\" "
                        "ixy=\"0\" ixz=\"0\" iyy=\"1\" "
                        "iyz=\"0\" izz=\"1\"/></inertial></link>"),
                  3,
                  {"<mass> of link 'a' is -2 kg; a mass must be >= 0"}},
        ErrorCase{"NegativeDamping",
                  ab(joint(kRev, kPC + kLim + "\n<dynamics damping=\"-0.1\"/>")),
                  5,
                  {"<dynamics> of joint 'j' damping is -0.1; it must be >= 0"}},
        ErrorCase{"NonNumericFriction",
                  ab(joint(kRev, kPC + kLim + "\n<dynamics friction=\"some\"/>")),
                  5,
                  {"<dynamics> of joint 'j'", "'some' is not a number"}},
        ErrorCase{"NegativeSpringStiffness",
                  ab(joint(kRev, kPC + kLim + "\n<modyn:spring stiffness=\"-5\"/>")),
                  5,
                  {"<modyn:spring> of joint 'j' stiffness is -5; it must be >= 0"}},
        ErrorCase{"TransmissionOfUnknownJoint",
                  ab(joint(kRev, kPC + kLim) +
                     "\n<transmission name=\"t\">\n<joint name=\"nobody\"/></transmission>"),
                  6,
                  {"transmission 't' names joint 'nobody', which is not defined"}},
        ErrorCase{
            "TransmissionJointWithoutName",
            ab(joint(kRev, kPC + kLim) + "\n<transmission name=\"t\">\n<joint/></transmission>"),
            6,
            {"<joint> of transmission 't' has no 'name' attribute"}},
        ErrorCase{"TransmissionOfFixedJoint",
                  ab(joint("name=\"j\" type=\"fixed\"", kPC) +
                     "\n<transmission>\n<joint name=\"j\"/></transmission>"),
                  6,
                  {"<transmission> at line 5 drives joint 'j' (fixed)",
                   "revolute, continuous or prismatic"}},
        ErrorCase{"JointDrivenTwice",
                  ab(joint(kRev, kPC + kLim) +
                     "\n<transmission name=\"t1\"><joint name=\"j\"/></transmission>" +
                     "\n<transmission name=\"t2\"><joint name=\"j\"/></transmission>"),
                  6,
                  {"transmission 't2' drives joint 'j', which the transmission at line 5 already "
                   "drives"}},
        ErrorCase{
            "ZeroReduction",
            actuator("<mechanicalReduction>0</mechanicalReduction>"),
            6,
            {"<mechanicalReduction> of transmission 't' is 0; a gear ratio must be non-zero"}},
        ErrorCase{"NonNumericReduction",
                  actuator("<mechanicalReduction>fifty</mechanicalReduction>"),
                  6,
                  {"<mechanicalReduction> of transmission 't' \"fifty\": 'fifty' is not a number"}},
        ErrorCase{"EmptyReduction",
                  actuator("<mechanicalReduction/>"),
                  6,
                  {"<mechanicalReduction> of transmission 't' has 0 numbers; expected one"}},
        ErrorCase{"NegativeRotorInertia",
                  actuator("<modyn:rotorInertia>-1e-5</modyn:rotorInertia>"),
                  6,
                  {"<modyn:rotorInertia> of transmission 't' is -1e-05; it must be >= 0"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(UrdfErrorFiles, MessagesNameTheFileAndLine) {
  struct FileCase {
    const char* file;
    int line;
    std::vector<std::string> expected;
  };
  const std::vector<FileCase> cases = {
      {"malformed_xml.urdf", 4, {"malformed XML: mismatched element (XMLElement name=inertial)"}},
      {"cycle.urdf", 8, {"joints 'bc', 'cd', 'db' form a cycle"}},
      {"bad_number.urdf", 8, {"<origin> of joint 'shoulder'", "'abc' is not a number"}},
      {"two_parents.urdf",
       8,
       {"link 'tool' is the child of joint 'left_tool' (line 7) and of joint 'base_tool'",
        "at most one parent"}},
  };
  for (const FileCase& c : cases) {
    const std::string path = dataPath(c.file);
    try {
      loadUrdf(path);
      ADD_FAILURE() << c.file << " loaded";
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(msg.rfind(path + ":" + std::to_string(c.line) + ": ", 0), 0u) << msg;
      for (const std::string& s : c.expected)
        EXPECT_NE(msg.find(s), std::string::npos) << msg << "\n  lacks: " << s;
    }
  }
}

// A chain of n continuous joints, one link and joint per line after the first.
std::string chain(int n) {
  std::string x = "<robot name=\"chain\"><link name=\"l0\"/>\n";
  for (int i = 1; i <= n; ++i) {
    const std::string k = std::to_string(i), p = std::to_string(i - 1);
    x += "<link name=\"l" + k + "\"/><joint name=\"j" + k +
         "\" type=\"continuous\"><parent link=\"l" + p + "\"/><child link=\"l" + k +
         "\"/><origin xyz=\"0 0 0.1\"/></joint>\n";
  }
  return x + "</robot>";
}

// A 10,000-joint chain (no recursion anywhere: compile() keeps its own stack)
// loads and evaluates; the tip of a straight chain of 0.1 m links is at n/10 m.
TEST(UrdfErrors, TreeDepthIsBounded) {
  const int n = 10000;
  auto robot = loadUrdfString(chain(n));
  EXPECT_EQ(robot->model().nq, n);
  Data d(robot->model());
  const Transform& tip =
      framePlacement(robot->model(), d, VectorX::Zero(n), robot->model().frameId("l10000"));
  EXPECT_NEAR(tip.p.z(), 1000.0, 1e-9);
  const Failure f = parseFailure(chain(20001));
  EXPECT_EQ(f.line, 20002) << f.message;
  EXPECT_NE(f.message.find("the link tree is deeper than 20000 joints at joint 'j20001'"),
            std::string::npos)
      << f.message;
}

// The depth is checked before the elements are read (a 100000-joint chain
// fails in the time tinyxml2 takes to parse it): a later element's error is
// not reached, and the joints may come in any order.
TEST(UrdfErrors, TreeDepthIsCheckedBeforeTheElementsAreRead) {
  std::string x = chain(20100);
  x.insert(x.size() - std::string("</robot>").size(),
           "<link name=\"late\"><inertial><mass value=\"heavy\"/></inertial></link>\n");
  const Failure f = parseFailure(x);
  EXPECT_EQ(f.line, 20002) << f.message;
  EXPECT_NE(f.message.find("the link tree is deeper than 20000 joints at joint 'j20001'"),
            std::string::npos)
      << f.message;
  // A short chain with the bad element: that element's own error.
  std::string ok = chain(300);
  ok.insert(ok.size() - std::string("</robot>").size(),
            "<link name=\"late\"><inertial><mass value=\"heavy\"/></inertial></link>\n");
  EXPECT_NE(parseFailure(ok).message.find("'heavy' is not a number"), std::string::npos)
      << parseFailure(ok).message;
}

// Errors init() finds (not the parser) are placed at the URDF element they are
// about: the ModelError names the component, the reader adds file:line.
TEST(UrdfErrorFiles, CompileTimeErrorsReportTheElementLine) {
  const std::string flat = R"(<robot name="r">
  <link name="a"/>
  <link name="flat">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"/></inertial>
  </link>
  <joint name="j" type="continuous"><parent link="a"/><child link="flat"/></joint>
</robot>)";
  try {
    loadUrdfString(flat, {.strict_inertia = true}, "t.urdf");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  "t.urdf:3: link 'flat': principal moments 1, 1, 3 break the triangle", 0),
              0u)
        << e.what();
    EXPECT_EQ(e.file(), "t.urdf");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.component(), "flat");
    EXPECT_EQ(e.kind(), ElementKind::Link);
  }
  // Two joints mimicking each other: a cycle of couplings, found when the
  // couplings are resolved.
  const std::string cycle = R"(<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="continuous"><parent link="a"/><child link="b"/>
    <mimic joint="j2"/></joint>
  <joint name="j2" type="continuous"><parent link="b"/><child link="c"/>
    <mimic joint="j1"/></joint>
</robot>)";
  try {
    loadUrdfString(cycle, {}, "t.urdf");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("mimic couplings form a cycle"), std::string::npos) << msg;
    EXPECT_TRUE(msg.rfind("t.urdf:3: ", 0) == 0 || msg.rfind("t.urdf:5: ", 0) == 0) << msg;
    EXPECT_EQ(e.line(), e.component() == "j1" ? 3 : 5) << e.component();
    EXPECT_EQ(e.kind(), ElementKind::Joint);
  }
}

TEST(UrdfErrorFiles, DirectoryAndBinaryFile) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "modyn_test_urdf_dir.urdf").string();
  std::filesystem::create_directories(dir);
  try {
    loadUrdf(dir);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir + ": is a directory; give the path of a model file inside it");
  }
  std::filesystem::remove(dir);
  const std::string bin =
      (std::filesystem::temp_directory_path() / "modyn_test_urdf_binary.urdf").string();
  {
    std::ofstream out(bin, std::ios::binary);
    out << "<robot name=\"r\"><link name=\"a\"/>" << std::string(1, '\0') << "</robot>";
  }
  try {
    loadUrdf(bin);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        bin + ": is a binary file, not text (byte 32 is NUL); give a YAML or URDF model file");
  }
  std::filesystem::remove(bin);
}

TEST(UrdfErrorFiles, MissingFile) {
  try {
    loadUrdf("/nonexistent/robot.urdf");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/robot.urdf: cannot open the file: it does not exist");
  }
}

// ----------------------------------------------------------------------------
// Export and round trips
// ----------------------------------------------------------------------------

// Everything the algorithms see agrees between `a` and its re-import `b`:
// joint order, body inertias, limits, mimics, and at random configurations the
// pose and Jacobian of every frame of `a`.
void expectSameModel(const Model& a, const Model& b, std::mt19937_64& rng, bool same_frame_kinds) {
  ASSERT_EQ(a.jointNamesInOrder(), b.jointNamesInOrder());
  ASSERT_EQ(a.nq, b.nq);
  ASSERT_EQ(a.nv, b.nv);
  ASSERT_EQ(a.nbodies, b.nbodies);
  EXPECT_EQ(a.name, b.name);
  for (int i = 0; i < a.nbodies; ++i) {
    EXPECT_EQ(a.parent[i], b.parent[i]);
    EXPECT_EQ(a.joint_type[i], b.joint_type[i]) << a.joint_names[i];
    EXPECT_NEAR(a.inertia[i].mass, b.inertia[i].mass, 1e-12) << "body " << i;
    EXPECT_LT((a.inertia[i].com - b.inertia[i].com).cwiseAbs().maxCoeff(), 1e-12) << "body " << i;
    EXPECT_LT((a.inertia[i].I_com - b.inertia[i].I_com).cwiseAbs().maxCoeff(), 1e-12)
        << "body " << i;
    EXPECT_EQ(a.limits[i].lower, b.limits[i].lower);
    EXPECT_EQ(a.limits[i].upper, b.limits[i].upper);
    EXPECT_EQ(a.limits[i].effort, b.limits[i].effort);
    EXPECT_EQ(a.limits[i].velocity, b.limits[i].velocity);
    EXPECT_EQ(a.gear_ratio[i], b.gear_ratio[i]) << a.joint_names[i];
    EXPECT_NEAR(a.armature[i], b.armature[i], 1e-15 * a.armature[i]) << a.joint_names[i];
    EXPECT_EQ(a.damping[i], b.damping[i]) << a.joint_names[i];
    EXPECT_EQ(a.coulomb[i], b.coulomb[i]) << a.joint_names[i];
    EXPECT_EQ(a.stiffness[i], b.stiffness[i]) << a.joint_names[i];
    EXPECT_EQ(a.rest[i], b.rest[i]) << a.joint_names[i];
  }
  ASSERT_EQ(a.mimics.size(), b.mimics.size());
  for (size_t k = 0; k < a.mimics.size(); ++k) {
    EXPECT_EQ(a.mimics[k].joint, b.mimics[k].joint);
    EXPECT_EQ(a.mimics[k].mimicked, b.mimics[k].mimicked);
    EXPECT_EQ(a.mimics[k].multiplier, b.mimics[k].multiplier);
    EXPECT_EQ(a.mimics[k].offset, b.mimics[k].offset);
  }
  std::vector<int> map(a.frames.size());
  for (size_t f = 0; f < a.frames.size(); ++f) {
    ASSERT_TRUE(b.hasFrame(a.frames[f].name)) << a.frames[f].name;
    map[f] = b.frameId(a.frames[f].name);
    EXPECT_EQ(a.frames[f].body, b.frames[map[f]].body) << a.frames[f].name;
    if (same_frame_kinds) {
      EXPECT_EQ(a.frames[f].kind, b.frames[map[f]].kind) << a.frames[f].name;
    }
  }
  if (same_frame_kinds) {
    EXPECT_EQ(a.frames.size(), b.frames.size());
  }
  Data da(a), db(b);
  for (int trial = 0; trial < 5; ++trial) {
    const VectorX q = randomConfiguration(a, rng);
    forwardKinematics(a, da, q);
    updateFramePlacements(a, da);
    forwardKinematics(b, db, q);
    updateFramePlacements(b, db);
    for (size_t f = 0; f < a.frames.size(); ++f) {
      EXPECT_TRUE(da.oMf[f].isApprox(db.oMf[map[f]], 1e-12)) << a.frames[f].name;
      const Matrix6X Ja = computeFrameJacobian(a, da, q, static_cast<int>(f));
      const Matrix6X Jb = computeFrameJacobian(b, db, q, map[f]);
      EXPECT_LT(test::maxAbsDiff(Ja, Jb), 1e-12) << a.frames[f].name;
    }
    // The dynamics, drives included.
    const VectorX v = test::randomVector(rng, a.nv), acc = test::randomVector(rng, a.nv);
    const VectorX ta = rnea(a, da, q, v, acc);
    EXPECT_LT(test::maxAbsDiff(ta, rnea(b, db, q, v, acc)),
              1e-12 * std::max(1.0, ta.cwiseAbs().maxCoeff()));
    const MatrixX Ma = crba(a, da, q);
    EXPECT_LT(test::maxAbsDiff(Ma, crba(b, db, q)),
              1e-12 * std::max(1.0, Ma.cwiseAbs().maxCoeff()));
  }
}

class SharedRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedRoundTrip, ExportReimportIsTheSameModel) {
  for (bool floating : {false, true}) {
    auto original =
        loadUrdf(test::sharedPath("robots/" + GetParam() + ".urdf"), {.floating_base = floating});
    const std::string xml = toUrdf(original->model());
    auto again = loadUrdfString(xml, {}, "exported " + GetParam());
    std::mt19937_64 rng(17);
    // A floating base leaves no link at the world origin: the export adds a root link.
    expectSameModel(original->model(), again->model(), rng, !floating);
    EXPECT_EQ(original->model().warnings, again->model().warnings);
    // A second round trip keeps every frame (and adds none).
    auto third = loadUrdfString(toUrdf(again->model()), {}, "re-exported " + GetParam());
    expectSameModel(again->model(), third->model(), rng, true);
    expectSameModel(original->model(), third->model(), rng, !floating);
  }
}

INSTANTIATE_TEST_SUITE_P(Shared, SharedRoundTrip,
                         ::testing::Values("ur5", "panda", "iiwa14", "solo12", "romeo_small"),
                         [](const auto& info) { return info.param; });

TEST(UrdfRoundTrip, EdgeCasesFileAndSaveUrdf) {
  auto original = loadUrdf(dataPath("edge_cases.urdf"));
  const std::string path = ::testing::TempDir() + "modyn_edge_cases_roundtrip.urdf";
  saveUrdf(original->model(), path);
  auto again = loadUrdf(path);
  std::remove(path.c_str());
  std::mt19937_64 rng(23);
  expectSameModel(original->model(), again->model(), rng, true);
  EXPECT_THROW(saveUrdf(original->model(), "/nonexistent/dir/x.urdf"), Error);
}

// A hand-built model whose joint order is not the byte order of its joint
// names, with a non-identity base placement, ports, payloads and a mimic: the
// export keeps the order (adding fixed links where the names would not).
TEST(UrdfRoundTrip, HandBuiltModelKeepsJointOrder) {
  std::mt19937_64 rng(29);
  Manipulator robot("hand_built");
  Base& base = robot.add<Base>("pedestal", test::randomTransform(rng));
  connect(robot, base);
  auto& zeta = robot.add<RevoluteJoint>(Axis::Z, "zeta");
  auto& l1 = robot.add<Link>(test::randomTransform(rng), test::randomMassProperties(rng), "l1");
  connect(base.frame_b, zeta.frame_a);
  connect(zeta.frame_b, l1.frame_a);
  Connector& side = l1.addPort("side", test::randomTransform(rng));
  // Children of l1's body, connected in this order: yank, mount/alpha, beta (on the port).
  auto& yank = robot.add<PrismaticJoint>(Vector3(1, 2, 3), DRIVEN, "yank");
  yank.setLimits({-0.3, 0.4, 5.0, 6.0});
  auto& l2 = robot.add<Link>(test::randomTransform(rng), test::randomMassProperties(rng), "l2");
  connect(l1.frame_b, yank.frame_a);
  connect(yank.frame_b, l2.frame_a);
  auto& mount = robot.add<FixedJoint>(test::randomTransform(rng), "mount");
  auto& alpha = robot.add<RevoluteJoint>(Vector3(0.3, -0.2, 0.9), DRIVEN, "alpha");
  auto& l3 = robot.add<Link>(test::randomTransform(rng), test::randomMassProperties(rng), "l3");
  connect(l1.frame_b, mount.frame_a);
  connect(mount.frame_b, alpha.frame_a);
  connect(alpha.frame_b, l3.frame_a);
  auto& beta = robot.add<RevoluteJoint>(Axis::X, "beta");
  beta.setLimits({-1.0, 1.5, INFINITY, INFINITY});
  auto& l4 = robot.add<Link>(test::randomTransform(rng), test::randomMassProperties(rng), "l4");
  connect(side, beta.frame_a);
  connect(beta.frame_b, l4.frame_a);
  auto& tool = robot.add<Body>(test::randomMassProperties(rng), "tool");
  connect(l4.frame_b, tool.frame_a);
  auto& ff = robot.add<FreeFlyerJoint>("drone_joint");
  auto& drone =
      robot.add<Link>(test::randomTransform(rng), test::randomMassProperties(rng), "drone");
  connect(l2.frame_b, ff.frame_a);
  connect(ff.frame_b, drone.frame_a);
  robot.options().mimics.push_back({"beta", "alpha", 0.5, -0.1});
  // Drives of every kind URDF can carry: a gear with rotor inertia, friction, a spring.
  zeta.setGear({.ratio = 101.0, .rotor_inertia = 3.3e-5, .viscous = 0.4, .coulomb = 1.5});
  yank.setGear({.ratio = -7.0}).setSpring({.stiffness = 250.0, .rest = 0.05, .damping = 0.3});
  alpha.setGear({.ratio = 1.0, .rotor_inertia = 0.01});
  robot.init();
  const Model& m = robot.model();
  // beta follows alpha (coupled): not in q.
  ASSERT_EQ(m.jointNamesInOrder(),
            (std::vector<std::string>{"zeta", "yank", "drone_joint", "alpha"}));
  ASSERT_EQ(m.couplings.size(), 1u);

  const std::string xml = toUrdf(m);
  auto again = loadUrdfString(xml, {}, "exported hand_built");
  expectSameModel(m, again->model(), rng, false);
  EXPECT_EQ(again->model().mimics.size(), 1u);
  ASSERT_EQ(again->model().couplings.size(), 1u);
  EXPECT_EQ(again->model().joint_names[again->model().couplings[0].body], "beta");
  EXPECT_NE(xml.find("<mechanicalReduction>101</mechanicalReduction>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<dynamics damping=\"0.4\" friction=\"1.5\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<dynamics damping=\"0.3\" friction=\"0\"/>"), std::string::npos)
      << xml;  // the spring's
  EXPECT_NE(xml.find("<modyn:spring stiffness=\"250\" rest=\"0.05\"/>"), std::string::npos) << xml;
}

// What URDF cannot hold is refused with the reason, never dropped.
TEST(UrdfRoundTrip, RefusesLoopsSpringsAndLoads) {
  auto refusal = [](const Model& m) -> std::string {
    try {
      toUrdf(m);
    } catch (const Error& e) {
      return e.what();
    }
    return "exported";
  };
  auto palletizer = loadModel(test::sourcePath("models/palletizer.yaml"));
  EXPECT_NE(refusal(palletizer->model()).find("closed loops (closed by connecting rod '"),
            std::string::npos)
      << refusal(palletizer->model());

  for (int variant = 0; variant < 2; ++variant) {
    Manipulator robot("sprung");
    Base& base = robot.add<Base>("world");
    connect(robot, base);
    auto& j = robot.add<RevoluteJoint>(Axis::Z, "j");
    auto& l =
        robot.add<Link>(Transform::Translation(Vector3(0.5, 0, 0)),
                        MassProperties{1.0, Vector3::Zero(), Matrix3::Identity() * 0.01}, "l");
    connect(base.frame_b, j.frame_a);
    connect(j.frame_b, l.frame_a);
    if (variant == 0) {
      auto& s = robot.add<Spring>(10.0, 0.2, 0.0, "tendon");
      connect(base.frame_b, s.frame_a1);
      connect(l.frame_b, s.frame_a2);
    } else {
      auto& f = robot.add<ExtForce>(Vector3(0, 1, 0), ExternalLoad::Axes::World, "push");
      connect(l.frame_b, f.frame_a);
    }
    robot.init();
    EXPECT_EQ(
        refusal(robot.model()),
        variant == 0
            ? "toUrdf: model 'sprung' has spring 'tendon' between two bodies, which URDF cannot "
              "express"
            : "toUrdf: model 'sprung' has external load 'push', which URDF cannot express");
  }
}

// Random trees (joint names j<k> are not in depth-first byte order) round-trip;
// screw joints have no URDF counterpart and are refused with a clear error.
TEST(UrdfRoundTrip, RandomTrees) {
  std::mt19937_64 rng(31);
  int exported = 0, refused = 0;
  for (int trial = 0; trial < 60; ++trial) {
    auto robot = test::randomTree(rng, {.joints = 3 + trial % 8, .free_flyer = trial % 3 == 0});
    const Model& m = robot->model();
    bool screw = false;
    for (int b = 1; b < m.nbodies; ++b) screw = screw || m.joint_type[b] == JointType::Screw;
    if (screw) {
      try {
        toUrdf(m);
        ADD_FAILURE() << "screw joint exported";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("is a screw joint, which URDF cannot express"),
                  std::string::npos);
      }
      ++refused;
      continue;
    }
    auto again = loadUrdfString(toUrdf(m), {}, "exported random tree");
    expectSameModel(m, again->model(), rng, false);
    ++exported;
  }
  EXPECT_GE(exported, 15);
  EXPECT_GE(refused, 1);
  // Trees with ball joints (every one has at least one) are refused, naming the
  // first joint URDF cannot express.
  int spherical_refused = 0;
  for (int trial = 0; trial < 10; ++trial) {
    auto robot = test::randomTree(rng, {.joints = 2 + trial % 5, .spherical = true});
    const Model& m = robot->model();
    int first = 1;
    while (m.joint_type[first] != JointType::Screw && m.joint_type[first] != JointType::Spherical)
      ++first;
    const bool spherical = m.joint_type[first] == JointType::Spherical;
    spherical_refused += spherical ? 1 : 0;
    const std::string expected =
        "joint '" + m.joint_names[first] + "' is a " +
        (spherical ? "spherical joint, which URDF cannot express (URDF has no spherical joint)"
                   : "screw joint, which URDF cannot express");
    try {
      toUrdf(m);
      ADD_FAILURE() << "spherical joint exported";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
  EXPECT_GE(spherical_refused, 5);
}

}  // namespace
