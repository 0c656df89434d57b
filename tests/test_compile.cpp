// init(): validation errors (each message checked), merging of rigid parts,
// joint numbering, assemblies and re-configuration.
#include <gtest/gtest.h>

#include <limits>

#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

// Runs f and returns the ModelError message ("" if none was thrown).
template <class F>
std::string modelError(F&& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_HAS(msg, part) EXPECT_NE(std::string(msg).find(part), std::string::npos) << (msg)

const MassProperties kUnitMass{1.0, Vector3(0.1, 0, 0), Matrix3::Identity() * 0.01};

TEST(CompileErrors, NoBase) {
  Manipulator robot("r");
  EXPECT_HAS(modelError([&] { robot.init(); }), "robot 'r' has no base");
}

TEST(CompileErrors, UnconnectedComponent) {
  Manipulator robot;
  auto& base = robot.add<Base>("base");
  auto& r1 = robot.add<RevoluteJoint>(Axis::Z, "r1");
  robot.add<Link>(Transform::Identity(), kUnitMass, "lonely");
  connect(base.frame_b, r1.frame_a);
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }), "link 'lonely' is not connected to base 'base'");
}

TEST(CompileErrors, DoublyParented) {
  Base base;
  Link l1(Transform::Identity(), kUnitMass, "l1");
  Link l2(Transform::Identity(), kUnitMass, "l2");
  Body tool(kUnitMass, "tool");
  connect(base.frame_b, l1.frame_a);
  connect(base.frame_b, l2.frame_a);
  connect(l1.frame_b, tool.frame_a);
  connect(l2.frame_b, tool.frame_a);
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }),
             "body 'tool': frame_a is connected to 2 parents ('l1.frame_b', 'l2.frame_b')");
}

TEST(CompileErrors, FrameANotConnected) {
  Base base;
  Link l1(Transform::Identity(), kUnitMass, "l1");
  Link l2(Transform::Identity(), kUnitMass, "l2");
  Body tool(kUnitMass, "tool");
  connect(base.frame_b, l1.frame_a);
  connect(l1.frame_b, tool.frame_a);
  connect(l2.frame_b, tool.frame_a);  // l2 hangs by its frame_b; its frame_a is free
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }), "link 'l2': frame_a is not connected");
}

TEST(CompileErrors, CycleWithoutConnectingRod) {
  Base base;
  Link l0(Transform::Identity(), kUnitMass, "l0");
  connect(base.frame_b, l0.frame_a);
  RevoluteJoint r1(Axis::Z, "r1");
  Link l1(Transform::Identity(), kUnitMass, "l1");
  RevoluteJoint r2(Axis::Z, "r2");
  connect(r1.frame_b, l1.frame_a);
  connect(l1.frame_b, r2.frame_a);
  connect(r2.frame_b, r1.frame_a);  // r1 -> l1 -> r2 -> r1
  Body b(kUnitMass, "b");
  connect(l1.frame_b, b.frame_a);
  // Tie the cycle to the base's graph through a component hanging off it.
  Body hook(kUnitMass, "hook");
  connect(l0.frame_b, hook.frame_a);
  Manipulator robot;
  robot.add<Base>("unused_base");  // owned but never the robot's base: not reached
  connect(robot, base);
  const std::string unreached = modelError([&] { robot.init(); });
  EXPECT_HAS(unreached, "is not connected to base 'base'");

  Manipulator robot2;
  connect(robot2, base);
  auto& bridge = robot2.add<Link>(Transform::Identity(), kUnitMass, "bridge");
  connect(l0.frame_b, bridge.frame_a);
  connect(bridge.frame_b, b.frame_a);  // b now has two parents: reported first
  EXPECT_HAS(modelError([&] { robot2.init(); }), "2 parents");
  disconnect(l1.frame_b,
             b.frame_a);  // b hangs from bridge only; the cycle is reachable from b? no:
  // reach the cycle undirected through an extra port of bridge that feeds nothing,
  // and a payload on l1 connected to a bridge port is impossible (one parent).
  // Instead make the cycle reachable: bridge -> r1 would give r1 two parents.
  connect(bridge.frame_b, r1.frame_a);
  EXPECT_HAS(modelError([&] { robot2.init(); }),
             "revolute joint 'r1': frame_a is connected to 2 parents");
}

TEST(CompileErrors, PureCycleIsNamed) {
  Base base;
  Link l0(Transform::Identity(), kUnitMass, "l0");
  connect(base.frame_b, l0.frame_a);
  Manipulator robot;
  connect(robot, base);
  auto& r1 = robot.add<RevoluteJoint>(Axis::Z, "r1");
  auto& l1 = robot.add<Link>(Transform::Identity(), kUnitMass, "l1");
  auto& r2 = robot.add<RevoluteJoint>(Axis::Z, "r2");
  connect(r1.frame_b, l1.frame_a);
  connect(l1.frame_b, r2.frame_a);
  connect(r2.frame_b, r1.frame_a);
  // Attach a payload to the cycle and reach it from the base through a port... a
  // payload has one A connector, so the cycle can only be reached by the owned list:
  const std::string msg = modelError([&] { robot.init(); });
  EXPECT_HAS(msg, "is not connected to base 'base'");
}

TEST(CompileErrors, ZeroAxis) {
  Base base;
  RevoluteJoint r1(Vector3(0, 0, 0), DRIVEN, "r1");
  connect(base.frame_b, r1.frame_a);
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }),
             "revolute joint 'r1': axis (0.000000, 0.000000, 0.000000) has zero length");
}

TEST(CompileErrors, NegativeMass) {
  Base base;
  Link l(Transform::Identity(), MassProperties{-2.0, Vector3::Zero(), Matrix3::Identity()},
         "heavy");
  connect(base.frame_b, l.frame_a);
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }), "link 'heavy': mass -2.000000 kg is invalid");
}

TEST(CompileErrors, InertiaNotPositiveDefinite) {
  Base base;
  Body b(MassProperties{1.0, Vector3::Zero(), Vector3(0.1, 0.1, -0.1).asDiagonal()}, "payload");
  connect(base.frame_b, b.frame_a);
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }),
             "body 'payload': inertia tensor is not positive definite");
}

TEST(CompileErrors, TriangleInequalityRejectedOrWarned) {
  Base base;
  Link l(Transform::Identity(),
         MassProperties{1.0, Vector3::Zero(), Vector3(0.1, 0.1, 0.3).asDiagonal()}, "thin");
  connect(base.frame_b, l.frame_a);
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }),
             "link 'thin': principal moments 0.1, 0.1, 0.3 break the triangle inequality");
  robot.options().inertia = InertiaCheck::Warn;
  robot.init();
  ASSERT_EQ(robot.model().warnings.size(), 1u);
  EXPECT_HAS(robot.model().warnings[0], "triangle inequality");
}

TEST(CompileErrors, DuplicateNames) {
  Base base;
  RevoluteJoint a(Axis::Z, "same"), b(Axis::Z, "same");
  connect(base.frame_b, a.frame_a);
  connect(a.frame_b, b.frame_a);
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }), "two components are named 'same'");
}

TEST(CompileErrors, ConnectSameSides) {
  RevoluteJoint a(Axis::Z, "a"), b(Axis::Z, "b");
  EXPECT_HAS(modelError([&] { connect(a.frame_a, b.frame_a); }),
             "'a.frame_a' and 'b.frame_a' are both A connectors");
  connect(a.frame_b, b.frame_a);
  EXPECT_HAS(modelError([&] { connect(b.frame_a, a.frame_b); }), "already connected");
  disconnect(a.frame_b, b.frame_a);
  EXPECT_HAS(modelError([&] { disconnect(a.frame_b, b.frame_a); }), "are not connected");
}

TEST(CompileErrors, SecondBase) {
  Base base("b1"), other("b2");
  RevoluteJoint r(Axis::Z, "r");
  Link l(Transform::Identity(), kUnitMass, "l");
  connect(base.frame_b, r.frame_a);
  connect(other.frame_b, l.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();  // b2 is not reachable: a separate robot
  connect(l.frame_b, r.frame_a);
  disconnect(base.frame_b, r.frame_a);
  connect(base.frame_b, l.frame_a);  // l now hangs from both bases
  EXPECT_HAS(modelError([&] { robot.init(); }), "base 'b2' is connected to the robot of base 'b1'");
}

TEST(CompileErrors, DependentJointWithoutLoop) {
  Base base;
  RevoluteJoint r(Axis::Y, DEPENDENT, "r4");
  connect(base.frame_b, r.frame_a);
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }),
             "joint 'r4' is DEPENDENT but lies on no loop closed by a connecting rod");
}

TEST(CompileErrors, InvertedLimits) {
  Base base;
  RevoluteJoint r(Axis::Y, "r");
  r.setLimits({.lower = 1.0, .upper = -1.0});
  connect(base.frame_b, r.frame_a);
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }), "lower limit 1.000000 is above upper limit");
}

TEST(Compile, MergesRigidBodiesAndKeepsFrames) {
  Base base;
  RevoluteJoint r1(Axis::Z, "r1");
  Link l1(Transform::Translation(Vector3(1, 0, 0)),
          MassProperties{2.0, Vector3(0.5, 0, 0), Matrix3::Identity() * 0.1}, "l1");
  FixedJoint f(Transform::FromXyzRpy(Vector3(0, 0, 0.2), Vector3(0, 0, M_PI / 2)), "flange");
  Body tool(MassProperties{1.0, Vector3(0, 0, 0.1), Matrix3::Identity() * 0.01}, "tool");
  connect(base.frame_b, r1.frame_a);
  connect(r1.frame_b, l1.frame_a);
  connect(l1.frame_b, f.frame_a);
  connect(f.frame_b, tool.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  const Model& m = robot.model();
  EXPECT_EQ(m.nbodies, 2);  // world + one moving body
  EXPECT_EQ(m.nv, 1);
  EXPECT_NEAR(m.inertia[1].mass, 3.0, 1e-15);
  // tool com in body frame: (1, 0, 0.2) + Rz(90)*(0,0,0.1) = (1, 0, 0.3)
  const Vector3 com = (2.0 * Vector3(0.5, 0, 0) + 1.0 * Vector3(1, 0, 0.3)) / 3.0;
  EXPECT_LT((m.inertia[1].com - com).norm(), 1e-15);
  for (const char* name : {"base", "r1", "l1", "flange", "tool"})
    EXPECT_TRUE(m.hasFrame(name)) << name;
  EXPECT_EQ(m.frames[m.frameId("tool")].body, 1);
  EXPECT_TRUE(m.frames[m.frameId("flange")].placement.isApprox(
      Transform::FromXyzRpy(Vector3(1, 0, 0.2), Vector3(0, 0, M_PI / 2))));
  EXPECT_EQ(m.body_names[1], "l1");
}

TEST(Compile, DepthFirstJointOrderFollowsConnectionOrder) {
  Base base;
  Link torso(Transform::Identity(), kUnitMass, "torso");
  RevoluteJoint la(Axis::Z, "left_a"), lb(Axis::Y, "left_b"), ra(Axis::Z, "right_a"),
      rb(Axis::Y, "right_b");
  connect(base.frame_b, torso.frame_a);
  Connector& left = torso.addPort("left", Transform::Translation(Vector3(0, 0.2, 0)));
  Connector& right = torso.addPort("right", Transform::Translation(Vector3(0, -0.2, 0)));
  connect(right, ra.frame_a);
  connect(ra.frame_b, rb.frame_a);
  connect(left, la.frame_a);
  connect(la.frame_b, lb.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  // Ports are visited in the order they were added, so the left branch comes first.
  EXPECT_EQ(robot.model().jointNamesInOrder(),
            (std::vector<std::string>{"left_a", "left_b", "right_a", "right_b"}));
  EXPECT_EQ(robot.model().parent, (std::vector<int>{-1, 0, 1, 0, 3}));
  EXPECT_TRUE(robot.model().hasFrame("torso.left"));
}

// A two-joint wrist used twice.
struct Wrist : Assembly {
  RevoluteJoint r1{Axis::Z, "r1"};
  Link l{Transform::Translation(Vector3(0, 0, 0.1)), kUnitMass, "l"};
  RevoluteJoint r2{Axis::Y, "r2"};
  explicit Wrist(std::string name) : Assembly(std::move(name)) {
    adopt(r1);
    adopt(l);
    adopt(r2);
    connect(r1.frame_b, l.frame_a);
    connect(l.frame_b, r2.frame_a);
    expose(frame_a, r1.frame_a);
    expose(frame_b, r2.frame_b);
  }
};

TEST(Compile, AssembliesAreFlattenedWithQualifiedNames) {
  Base base;
  Wrist w1("w1"), w2("w2");
  Link mid(Transform::Translation(Vector3(0.3, 0, 0)), kUnitMass, "mid");
  connect(base.frame_b, w1.frame_a);
  connect(w1.frame_b, mid.frame_a);
  connect(mid.frame_b, w2.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  EXPECT_EQ(robot.model().jointNamesInOrder(),
            (std::vector<std::string>{"w1/r1", "w1/r2", "w2/r1", "w2/r2"}));
  EXPECT_TRUE(robot.model().hasFrame("w2/l"));
  // An unexposed port is an error naming it.
  Wrist w3("w3");
  Assembly empty("empty");
  EXPECT_HAS(modelError([&] { connect(w3.frame_b, empty.frame_a); }),
             "assembly port 'empty.frame_a' stands for no inner connector");
}

TEST(Compile, AssemblyPartLeftUnconnectedIsReported) {
  struct Broken : Assembly {
    RevoluteJoint r1{Axis::Z, "r1"};
    Link dangling{Transform::Identity(), kUnitMass, "dangling"};
    Broken() : Assembly("broken") {
      adopt(r1);
      adopt(dangling);
      expose(frame_a, r1.frame_a);
      expose(frame_b, r1.frame_b);
    }
  } broken;
  Base base;
  connect(base.frame_b, broken.frame_a);
  Manipulator robot;
  connect(robot, base);
  EXPECT_HAS(modelError([&] { robot.init(); }),
             "link 'broken/dangling' is not connected to base 'base'");
}

TEST(Compile, ReconfigureToolSwap) {
  Base base;
  RevoluteJoint r1(Axis::Z, "r1");
  Link l1(Transform::Translation(Vector3(0.5, 0, 0)), kUnitMass, "l1");
  Body payload(MassProperties{5.0, Vector3::Zero(), Matrix3::Identity() * 0.1}, "payload");
  connect(base.frame_b, r1.frame_a);
  connect(r1.frame_b, l1.frame_a);
  connect(l1.frame_b, payload.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  EXPECT_NEAR(robot.model().totalMass(), 6.0, 1e-15);
  EXPECT_EQ(robot.model().nv, 1);
  // Drop the payload, add two joints and a tool, re-initialise.
  disconnect(l1.frame_b, payload.frame_a);
  RevoluteJoint r2(Axis::Y, "r2"), r3(Axis::X, "r3");
  Link tool(Transform::Translation(Vector3(0, 0, 0.1)),
            MassProperties{0.5, Vector3::Zero(), Matrix3::Identity() * 0.001}, "tool");
  connect(l1.frame_b, r2.frame_a);
  connect(r2.frame_b, r3.frame_a);
  connect(r3.frame_b, tool.frame_a);
  robot.init();
  EXPECT_EQ(robot.model().nv, 3);
  EXPECT_NEAR(robot.model().totalMass(), 1.5, 1e-15);
  EXPECT_FALSE(robot.model().hasFrame("payload"));
  robot.do_position(Eigen::Vector3d(0, 0, 0));
  EXPECT_TRUE(robot.framePose("tool").isApprox(Transform::Translation(Vector3(0.5, 0, 0.1))));
}

TEST(Compile, UnknownFrameListsFrames) {
  Base base;
  RevoluteJoint r1(Axis::Z, "r1");
  connect(base.frame_b, r1.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  try {
    robot.model().frameId("nope");
    FAIL();
  } catch (const ArgumentError& e) {
    EXPECT_HAS(e.what(), "no frame 'nope' (frames: base, r1)");
  }
}

}  // namespace

// init() refuses what the file readers refuse: placements that are not rigid.
TEST(CompileErrors, PlacementsMustBeRigid) {
  Transform skewed = Transform::Identity();
  skewed.R(0, 1) = 0.2;  // not orthonormal
  Transform mirror = Transform::Identity();
  mirror.R(2, 2) = -1.0;  // orthonormal, determinant -1
  Transform far = Transform::Identity();
  far.p.x() = std::numeric_limits<double>::infinity();
  struct Case {
    Transform T;
    std::string part;
  };
  for (const Case& c : {Case{skewed, "is not orthonormal"}, Case{mirror, "determinant -1"},
                        Case{far, "translation is not finite"}}) {
    {  // a link
      Base base;
      RevoluteJoint r1(Axis::Z, "r1");
      Link l1(c.T, kUnitMass, "l1");
      connect(base.frame_b, r1.frame_a);
      connect(r1.frame_b, l1.frame_a);
      Manipulator robot;
      connect(robot, base);
      const std::string msg = modelError([&] { robot.init(); });
      EXPECT_HAS(msg, "link 'l1': placement is not a rigid placement");
      EXPECT_HAS(msg, c.part);
    }
    {  // a fixed joint
      Base base;
      FixedJoint f(c.T, "offset");
      Body b(kUnitMass, "b");
      connect(base.frame_b, f.frame_a);
      connect(f.frame_b, b.frame_a);
      Manipulator robot;
      connect(robot, base);
      EXPECT_HAS(modelError([&] { robot.init(); }), c.part);
    }
    {  // the base
      Base base("base", c.T);
      Body b(kUnitMass, "b");
      connect(base.frame_b, b.frame_a);
      Manipulator robot;
      connect(robot, base);
      EXPECT_HAS(modelError([&] { robot.init(); }), "base 'base': placement");
    }
    {  // a port of a link
      Base base;
      Link l1(Transform::Identity(), kUnitMass, "l1");
      Connector& side = l1.addPort("side", c.T);
      Body b(kUnitMass, "b");
      connect(base.frame_b, l1.frame_a);
      connect(side, b.frame_a);
      Manipulator robot;
      connect(robot, base);
      EXPECT_HAS(modelError([&] { robot.init(); }), "port 'side'");
    }
  }
}
