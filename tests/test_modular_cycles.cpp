// Modular assemblies with cycles (docs/modular.md#closed-loops): the spanning
// tree plus one rigid cut per chord, solved for the dependent joint modules.
// The spatial 7R loop of models/seven_r_loop_aim_assembly.yaml closes (its two
// cut frames coincide) and equals the same loop written by hand from the
// module conventions; the generated YAML reloads to the same model bitwise;
// URDF export refuses it; the assembly errors of loops, with their lines.
// The planar five-bar of models/five_bar_aim_assembly.yaml (a rigid cut with
// redundant rows): its distal point is the intersection of its distal circles,
// and the cut keeps 3 of its 6 constraints.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>
#include <tuple>

#include "modyn/io/yaml_model.hpp"
#include "modyn/modular/model_builder.hpp"
#include "modyn/modular/poe.hpp"
#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;
using namespace modyn::modular;

namespace {

std::string cyclesModelPath(const std::string& name) {
  return test::sourcePath("models/" + name);
}

std::string cyclesReadText(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// 1-based line of the first occurrence of `needle` in `text` (0: none).
int cyclesLineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

// prefix + k, appended (not "x" + ...: GCC 12 warns falsely about that).
std::string cyclesName(const char* prefix, int k) {
  std::string s = prefix;
  return s += std::to_string(k);
}

std::string cyclesReplaced(std::string s, const std::string& what, const std::string& with) {
  const size_t at = s.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  if (at != std::string::npos) s.replace(at, what.size(), with);
  return s;
}

// The 7R loop written by hand from the module conventions (docs/modular.md):
// a drive RJ on a port P puts its joint frame 0.04 m along P's z axis (the
// mated input flange, turned pi about x, undoes the input port's own half
// turn), turns about that z, and its output flange is 0.04 m further; a BENT
// link's port 1 is its module frame turned pi about x, so mated to the output
// flange the link module frame is the output flange itself. j7 closes the loop
// from the bracket's port 2: its output flange turned pi about x (the mated
// port) is welded to port 2 of l6. Massless: kinematics only.
const char* kHandSevenR = R"(name: seven_r_hand
components:
  - {name: world, type: base}
  - {name: u1, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: j1, type: revolute, axis: z}
  - {name: f1, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: p1, type: fixed, placement: {xyz: [0.12, -0.02, -0.03], rpy: [-0.6, -0.6, -0.8]}}
  - {name: u2, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: j2, type: revolute, axis: z, mode: dependent}
  - {name: f2, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: p2, type: fixed, placement: {xyz: [0.14, 0.01, -0.01], rpy: [0.3, -1.0, -0.5]}}
  - {name: u3, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: j3, type: revolute, axis: z, mode: dependent}
  - {name: f3, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: p3, type: fixed, placement: {xyz: [0.12, 0.06, 0.05], rpy: [-0.7, -0.8, -0.3]}}
  - {name: u4, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: j4, type: revolute, axis: z, mode: dependent}
  - {name: f4, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: p4, type: fixed, placement: {xyz: [0.21, 0.03, 0.03], rpy: [-0.3, -1.2, 0.5]}}
  - {name: u5, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: j5, type: revolute, axis: z, mode: dependent}
  - {name: f5, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: p5, type: fixed, placement: {xyz: [0.19, -0.05, -0.05], rpy: [0.7, -1.0, 0.6]}}
  - {name: u6, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: j6, type: revolute, axis: z, mode: dependent}
  - {name: f6, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: p6, type: link, placement: {xyz: [0.21, 0.03, 0.05], rpy: [0.3, -1.1, 0.0]}}
  - {name: bracket, type: fixed, placement: {xyz: [0.31295256227256796, 0.47422797993584315, 0.006287366648928918], rpy: [-2.3420498672320305, 1.3210876511768277, -2.7017986596264825]}}
  - {name: u7, type: fixed, placement: {xyz: [0, 0, 0.04]}}
  - {name: j7, type: revolute, axis: z, mode: dependent}
  - {name: o7, type: link, placement: {xyz: [0, 0, 0.04], rpy: [3.141592653589793, 0, 0]}}
  - {name: weld, type: cut_joint, kind: rigid}
connect:
  - [world, u1, j1, f1, p1, u2, j2, f2, p2, u3, j3, f3, p3, u4, j4, f4, p4, u5, j5, f5, p5, u6, j6, f6, p6, weld.frame_a2]
  - [world, bracket, u7, j7, o7, weld.frame_a1]
)";

struct SevenR {
  Catalogue cat = loadCatalogue(cyclesModelPath("seven_r_loop_catalog.yaml"));
  AssemblySpec spec = loadAssembly(cyclesModelPath("seven_r_loop_aim_assembly.yaml"));
};

void expectSamePose(const Transform& a, const Transform& b, double tol, const std::string& what) {
  EXPECT_LT((a.p - b.p).norm(), tol)
      << what << ": " << a.p.transpose() << " vs " << b.p.transpose();
  EXPECT_LT((a.R - b.R).norm(), tol) << what;
}

// The ParseError (message, line) of assembling `text` against `cat`.
std::pair<std::string, int> cyclesFailure(const Catalogue& cat, const std::string& text) {
  try {
    assemble(cat, loadAssemblyString(text, "loop.yaml"));
  } catch (const ParseError& e) {
    return {e.what(), e.line()};
  } catch (const std::exception& e) {
    return {std::string("not a ParseError: ") + e.what(), -2};
  }
  return {"no error", -3};
}

}  // namespace

TEST(ModularCycles, GraphHasOneCycleClosedByTheLastJoint) {
  const SevenR s;
  const KinematicGraph g = buildKinematicGraph(s.cat, s.spec);
  ASSERT_EQ(g.cycles.size(), 1u);
  const KinematicCycle& k = g.cycles[0];
  EXPECT_EQ(s.spec.joints[k.chord].name, "j7");
  EXPECT_EQ(k.links, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(k.joints, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(g.joint_order, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_TRUE(g.chord[6]);
  EXPECT_EQ(g.parent_link[6], 0);  // the plate, nearer the base
  EXPECT_EQ(g.child_link[6], 6);   // l6
  EXPECT_EQ(g.parent_port[6], 2);
  EXPECT_EQ(g.child_port[6], 2);
  EXPECT_THROW(poeFromAssembly(s.cat, s.spec, g), ArgumentError);
}

// Two cycles sharing the joint j2: b -j1- l1 -j2- l2 -j3- l3 and back to l1
// by j4, and back to the base by j5. The spanning tree is the depth-first
// chain; j4 and j5 are chords, put in the order where their parent links (l1,
// the base) reach them, each with its cut; a cycle without dependent joints
// is refused at its chord's line, the first in that order first.
TEST(ModularCycles, TwoCyclesGraphAndCuts) {
  const Catalogue cat = loadCatalogueString(R"(name: kit2
modules:
  B: {type: base, ports: [{}, {xyz: [0.3, 0, 0]}]}
  R: {type: revolute, axis: z, input: {rpy: [3.141592653589793, 0, 0]}, output: {xyz: [0, 0, 0.1]}}
  Y3: {type: link, mass: 1, inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01},
       ports: [{rpy: [3.141592653589793, 0, 0]}, {xyz: [0.1, 0, 0]}, {xyz: [-0.1, 0, 0]}]}
  L2: {type: link, mass: 1, inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01},
       ports: [{rpy: [3.141592653589793, 0, 0]}, {xyz: [0.3, 0, 0]}]}
)",
                                            "kit2.yaml");
  const std::string text = R"(name: two_cycles
base: b
links:
  - {name: b, module: B}
  - {name: l1, module: Y3}
  - {name: l2, module: Y3}
  - {name: l3, module: L2}
joints:
  - {name: j1, module: R}
  - {name: j2, module: R, mode: dependent}
  - {name: j3, module: R}
  - {name: j4, module: R}
  - {name: j5, module: R}
aim:
  - [1, 0, 0, 0, 2]
  - [1, 2, 0, 3, 0]
  - [0, 1, 2, 0, 3]
  - [0, 0, 1, 2, 0]
)";
  const AssemblySpec spec = loadAssemblyString(text, "two.yaml");
  const KinematicGraph g = buildKinematicGraph(cat, spec);
  EXPECT_EQ(g.joint_order, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(g.chord, (std::vector<bool>{false, false, false, true, true}));
  EXPECT_EQ(g.child_joints[0], (std::vector<int>{0, 4}));  // b: j1, then the chord j5
  EXPECT_EQ(g.child_joints[1], (std::vector<int>{1, 3}));  // l1: j2, then the chord j4
  ASSERT_EQ(g.cycles.size(), 2u);
  EXPECT_EQ(g.cycles[0].chord, 3);
  EXPECT_EQ(g.cycles[0].links, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(g.cycles[0].joints, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(g.cycles[1].chord, 4);
  EXPECT_EQ(g.cycles[1].links, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(g.cycles[1].joints, (std::vector<int>{0, 1, 4}));
  EXPECT_EQ(g.parent_link[4], 0);
  EXPECT_EQ(g.child_link[4], 2);
  EXPECT_EQ(g.child_port[4], 3);
  const ComponentPlan plan = planComponents(cat, spec, g);
  const auto has = [&](const std::string& from, const std::string& to) {
    for (const PlannedConnection& c : plan.connections)
      if (c.from + "." + c.from_connector == from && c.to + "." + c.to_connector == to) return true;
    return false;
  };
  EXPECT_TRUE(has("j4_output.cut", "j4_cut.frame_a1"));
  EXPECT_TRUE(has("l3.p2", "j4_cut.frame_a2"));
  EXPECT_TRUE(has("j5_output.cut", "j5_cut.frame_a1"));
  EXPECT_TRUE(has("l2.p3", "j5_cut.frame_a2"));
  EXPECT_TRUE(has("b.p2", "j5_mount.frame_a"));
  int cuts = 0;
  for (const PlannedComponent& pc : plan.components)
    cuts += pc.type == PlannedComponent::Type::Cut ? 1 : 0;
  EXPECT_EQ(cuts, 2);
  // Without j2 dependent neither cycle has a dependent joint: the first
  // chord's cycle is reported, at j4's line.
  const std::string none =
      cyclesReplaced(text, "{name: j2, module: R, mode: dependent}", "{name: j2, module: R}");
  std::string message;
  int line = 0;
  std::tie(message, line) = cyclesFailure(cat, none);
  EXPECT_EQ(line, 12);
  EXPECT_NE(message.find("loop.yaml:12: the assembly has a cycle: l1 -j2- l2 -j3- l3 -j4- l1, and "
                         "none of its joint modules is dependent"),
            std::string::npos)
      << message;
  // j3 dependent instead: the first cycle has one, the second (b -j1- l1 -j2- l2 -j5- b) not.
  const std::string second =
      cyclesReplaced(none, "{name: j3, module: R}", "{name: j3, module: R, mode: dependent}");
  std::tie(message, line) = cyclesFailure(cat, second);
  EXPECT_EQ(line, 13);
  EXPECT_NE(message.find("the assembly has a cycle: b -j1- l1 -j2- l2 -j5- b, and none"),
            std::string::npos)
      << message;
}

// The loop closes at every actuated angle (the two cut frames coincide), and
// every link frame and dependent coordinate equals the hand-written loop's.
TEST(ModularCycles, SevenRLoopClosesAndEqualsTheHandWrittenLoop) {
  const SevenR s;
  const auto robot = assemble(s.cat, s.spec);
  const Model& m = robot->model();
  ASSERT_EQ(m.nq, 1);
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_EQ(m.loops[0].rod, "j7_cut");
  EXPECT_EQ(m.loops[0].kind, ConstraintKind::Rigid);
  EXPECT_TRUE(m.warnings.empty());
  EXPECT_EQ(m.jointNamesInOrder(), std::vector<std::string>{"j1"});
  const auto hand = loadYamlString(kHandSevenR, {}, "seven_r_hand.yaml");
  const Model& h = hand->model();
  ASSERT_EQ(h.nq, 1);
  Data d(m), dh(h);
  const int cut_a = m.frameId("j7_output.cut"), cut_b = m.frameId("l6.p2");
  // At the assembly configuration (every joint 0) the loop is closed as designed.
  forwardKinematics(m, d, VectorX::Zero(1));
  for (int j = 2; j <= 7; ++j)
    EXPECT_LT(std::abs(d.q_tree(m.idx_q[m.jointId(cyclesName("j", j))])), 1e-12) << j;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-0.5, 0.5);
  for (int trial = 0; trial < 30; ++trial) {
    const VectorX q = VectorX::Constant(1, angle(rng));
    forwardKinematics(m, d, q);
    forwardKinematics(h, dh, q);
    expectSamePose(updateFramePlacement(m, d, cut_a), updateFramePlacement(m, d, cut_b), 1e-10,
                   "cut frames");
    for (int k = 1; k <= 6; ++k) {
      const std::string l = cyclesName("l", k), f = cyclesName("f", k);
      expectSamePose(updateFramePlacement(m, d, m.frameId(l)),
                     updateFramePlacement(h, dh, h.frameId(f)), 1e-10, l);
    }
    for (int j = 2; j <= 7; ++j) {
      const std::string n = cyclesName("j", j);
      EXPECT_NEAR(d.q_tree(m.idx_q[m.jointId(n)]), dh.q_tree(h.idx_q[h.jointId(n)]), 1e-10) << n;
    }
    // The loop moves: the dependent joints are not stuck at their assembly values.
    if (std::abs(q(0)) > 0.1) {
      EXPECT_GT(std::abs(d.q_tree(m.idx_q[m.jointId("j4")])), 1e-3);
    }
  }
}

// The same loop with its chord j7 mounted the other way round (its output on
// the plate: RJ's flanges are symmetric, so the mechanism is the same, the
// module's own axis reversed with it) and turned on both ports, the ports of
// the bracket and of l6 turned back in the catalogue by as much: every link
// frame as before, and the cut (now at j7_housing.cut) closes.
TEST(ModularCycles, ReversedTurnedChordGivesTheSameLoop) {
  const SevenR s;
  const auto plain = assemble(s.cat, s.spec);
  std::string text = cyclesReadText(cyclesModelPath("seven_r_loop_aim_assembly.yaml"));
  text = cyclesReplaced(text, "[1, 0, 0, 0, 0, 0, 2]", "[1, 0, 0, 0, 0, 0, [-2, 30]]");
  text = cyclesReplaced(text, "[0, 0, 0, 0, 0, 1, 2]", "[0, 0, 0, 0, 0, 1, [2, 90]]");
  const AssemblySpec spec = loadAssemblyString(text, "turned.yaml");
  Catalogue cat = s.cat;
  const auto turnPort = [&](const std::string& module, double deg) {
    for (LinkModule& l : cat.links)
      if (l.name == module)
        l.ports[1] =
            l.ports[1] *
            Transform::Rotation(
                Eigen::AngleAxisd(-deg * M_PI / 180.0, Vector3::UnitZ()).toRotationMatrix());
  };
  turnPort("BRACKET", 30.0);
  turnPort("BENT6", 90.0);
  const KinematicGraph g = buildKinematicGraph(cat, spec);
  EXPECT_TRUE(g.reversed[6]);
  const auto turned = assemble(cat, spec);
  const Model& a = plain->model();
  const Model& b = turned->model();
  EXPECT_EQ(b.loops[0].rod, "j7_cut");
  Data da(a), db(b);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-0.5, 0.5);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = VectorX::Constant(1, angle(rng));
    forwardKinematics(a, da, q);
    forwardKinematics(b, db, q);
    for (int k = 1; k <= 6; ++k) {
      const std::string l = cyclesName("l", k);
      expectSamePose(updateFramePlacement(a, da, a.frameId(l)),
                     updateFramePlacement(b, db, b.frameId(l)), 1e-10, l);
    }
    expectSamePose(updateFramePlacement(b, db, b.frameId("j7_housing.cut")),
                   updateFramePlacement(b, db, b.frameId("l6.p2")), 1e-10, "reversed cut frames");
    // The reversed module's coordinate is its own: the same turn about its own
    // (reversed) axis.
    EXPECT_NEAR(da.q_tree(a.idx_q[a.jointId("j7")]), db.q_tree(b.idx_q[b.jointId("j7")]), 1e-10);
  }
}

// toYaml writes the cut and the dependent modes; loading it gives the same
// model: the same poses and torques, bitwise.
TEST(ModularCycles, YamlRoundTripIsBitwise) {
  const SevenR s;
  const ComponentPlan plan = planComponents(s.cat, s.spec, buildKinematicGraph(s.cat, s.spec));
  const std::string yaml = toYaml(plan);
  EXPECT_NE(yaml.find("{name: j7_cut, type: cut_joint, kind: rigid}"), std::string::npos);
  EXPECT_NE(yaml.find("[j7_output.cut, j7_cut.frame_a1]"), std::string::npos);
  EXPECT_NE(yaml.find("[l6.p2, j7_cut.frame_a2]"), std::string::npos);
  EXPECT_NE(yaml.find("mode: dependent, assembly: 0"), std::string::npos);
  const auto built = buildManipulator(plan);
  const auto reloaded = loadYamlString(yaml, {}, "generated.yaml");
  const Model& a = built->model();
  const Model& b = reloaded->model();
  ASSERT_EQ(a.nq, b.nq);
  ASSERT_EQ(a.nbodies, b.nbodies);
  ASSERT_EQ(b.loops.size(), 1u);
  EXPECT_EQ(b.loops[0].rod, "j7_cut");
  EXPECT_EQ(a.jointNamesInOrder(), b.jointNamesInOrder());
  Data da(a), db(b);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> angle(-0.5, 0.5), rate(-2.0, 2.0);
  for (int trial = 0; trial < 10; ++trial) {
    const VectorX q = VectorX::Constant(1, angle(rng)), v = VectorX::Constant(1, rate(rng)),
                  acc = VectorX::Constant(1, rate(rng));
    forwardKinematics(a, da, q);
    forwardKinematics(b, db, q);
    for (const char* f : {"l3", "l6.p2", "j7_output.cut", "j4"}) {
      const Transform Ta = updateFramePlacement(a, da, a.frameId(f));
      const Transform Tb = updateFramePlacement(b, db, b.frameId(f));
      EXPECT_EQ(Ta.p, Tb.p) << f;
      EXPECT_EQ(Ta.R, Tb.R) << f;
    }
    const VectorX ta = rnea(a, da, q, v, acc), tb = rnea(b, db, q, v, acc);
    EXPECT_EQ(ta, tb);
    EXPECT_NE(ta(0), 0.0);
  }
}

TEST(ModularCycles, UrdfRefusesTheLoop) {
  const SevenR s;
  const auto robot = assemble(s.cat, s.spec);
  try {
    toUrdf(robot->model());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "has 1 closed loop (closed by rigid cut joint 'j7_cut'), which URDF cannot "
                  "express"),
              std::string::npos)
        << e.what();
  }
}

TEST(ModularCycles, Errors) {
  const SevenR s;
  const std::string text = cyclesReadText(cyclesModelPath("seven_r_loop_aim_assembly.yaml"));
  // No dependent joint on the cycle: at the chord's line, naming the cycle.
  std::string none = text;
  for (int j = 2; j <= 7; ++j)
    none = cyclesReplaced(
        none, "{name: j" + std::to_string(j) + ", module: RJ, mode: dependent, assembly: 0}",
        "{name: j" + std::to_string(j) + ", module: RJ}");
  std::string message;
  int line = 0;
  std::tie(message, line) = cyclesFailure(s.cat, none);
  EXPECT_EQ(line, cyclesLineOf(none, "{name: j7,"));
  EXPECT_EQ(message,
            "loop.yaml:" + std::to_string(line) +
                ": the assembly has a cycle: plate -j1- l1 -j2- l2 -j3- l3 -j4- l4 -j5- l5 -j6- "
                "l6 -j7- plate, and none of its joint modules is dependent; a closed loop is "
                "solved for its dependent joints: give the joint modules of the loop that are "
                "not actuated 'mode: dependent' in 'joints' (the loop is cut rigidly at joint "
                "module 'j7' (column 7); it needs as many dependent coordinates as the cut has "
                "independent constraints: 6 for a spatial loop, 3 for a planar one)");
  // Too few dependent joints for the rigid cut's six constraints: the loop
  // analysis's error, at the line of the module the cut belongs to.
  const std::string five = cyclesReplaced(
      text, "{name: j7, module: RJ, mode: dependent, assembly: 0}", "{name: j7, module: RJ}");
  std::tie(message, line) = cyclesFailure(s.cat, five);
  EXPECT_EQ(line, cyclesLineOf(five, "{name: j7,"));
  EXPECT_NE(message.find("rigid cut joint 'j7_cut'"), std::string::npos) << message;
  EXPECT_NE(message.find("6 of its constraints are independent, for 5 dependent coordinate(s)"),
            std::string::npos)
      << message;
  // A bad mode, at its value.
  const std::string bad = cyclesReplaced(text, "{name: j3, module: RJ, mode: dependent",
                                         "{name: j3, module: RJ, mode: passive");
  std::tie(message, line) = cyclesFailure(s.cat, bad);
  EXPECT_EQ(line, cyclesLineOf(bad, "{name: j3,"));
  EXPECT_EQ(message, "loop.yaml:" + std::to_string(line) +
                         ": joint module 'j3' 'mode' must be 'driven' or 'dependent', got "
                         "'passive'");
  // A dependent joint module on no cycle: the assembly without j7 is a chain.
  const Catalogue six_cat = loadCatalogue(cyclesModelPath("modules_catalog.yaml"));
  const std::string tree =
      cyclesReplaced(cyclesReadText(cyclesModelPath("modular_6dof_assembly.yaml")),
                     "{name: j3, module: RD60}", "{name: j3, module: RD60, mode: dependent}");
  std::tie(message, line) = cyclesFailure(six_cat, tree);
  EXPECT_EQ(line, cyclesLineOf(tree, "{name: j3,"));
  EXPECT_EQ(message, "loop.yaml:" + std::to_string(line) +
                         ": joint module 'j3' (column 3) is dependent, but it lies on no cycle of "
                         "the assembly (the assembly is a tree); only the joint modules of "
                         "closed loops are solved from their loops, make it driven (remove "
                         "'mode: dependent')");
}

// The modular planar five-bar of models/five_bar_aim_assembly.yaml: the
// distal joint's position from the two actuated angles by intersecting the
// circles (radius 0.2 m) about the two elbows, on the branch of the assembly
// (the point on the left of the line from elbow a to elbow b). Its rigid cut
// has 6 rows of rank 3 (a planar loop) for 3 dependent joints: the loop
// closure keeps 3. The YAML written for it reloads to the same model, bitwise.
TEST(ModularCycles, PlanarFiveBarDistalPointIsTheCircleIntersection) {
  const Catalogue cat = loadCatalogue(test::sourcePath("models/five_bar_catalog.yaml"));
  const AssemblySpec spec = loadAssembly(test::sourcePath("models/five_bar_aim_assembly.yaml"));
  const KinematicGraph g = buildKinematicGraph(cat, spec);
  ASSERT_EQ(g.cycles.size(), 1u);
  EXPECT_EQ(spec.joints[g.cycles[0].chord].name, "a2");
  const ComponentPlan plan = planComponents(cat, spec, g);
  const std::unique_ptr<Manipulator> robot = buildManipulator(plan);
  const auto reloaded = loadYamlString(toYaml(plan), {}, "five_bar_generated.yaml");
  const Model& m = robot->model();
  const Model& r = reloaded->model();
  ASSERT_EQ(m.nq, 2);
  EXPECT_EQ(m.jointNamesInOrder(), (std::vector<std::string>{"a1", "a2"}));
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_EQ(m.loops[0].rod, "a2_cut");
  EXPECT_EQ(m.loops[0].kind, ConstraintKind::Rigid);
  EXPECT_EQ(m.closure_rows, 6);
  EXPECT_EQ(m.closure_dofs, 3);  // the in-plane point and the turn about the normal
  Data d(m), dr(r);
  const int distal = m.frameId("distal"), cut_a = m.frameId("a2_output.cut"),
            cut_b = m.frameId("lb.p1");
  const double pivot1 = 100.0 * M_PI / 180.0, pivot2 = 80.0 * M_PI / 180.0;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> angle(-0.3, 0.3);
  for (int trial = 0; trial < 40; ++trial) {
    VectorX q(2);
    q << angle(rng), angle(rng);
    forwardKinematics(m, d, q);
    const Vector3 b1 = 0.15 * Vector3(std::cos(pivot1 + q(0)), std::sin(pivot1 + q(0)), 0.0);
    const Vector3 b2 =
        Vector3(0.2, 0, 0) + 0.15 * Vector3(std::cos(pivot2 + q(1)), std::sin(pivot2 + q(1)), 0.0);
    const Vector3 e = b2 - b1;
    const double half = 0.5 * e.norm(), h = std::sqrt(0.2 * 0.2 - half * half);
    const Vector3 left = Vector3(-e.y(), e.x(), 0.0).normalized();
    const Vector3 p = b1 + 0.5 * e + h * left;
    const Transform T = updateFramePlacement(m, d, distal);
    EXPECT_NEAR(T.p.x(), p.x(), 1e-9);
    EXPECT_NEAR(T.p.y(), p.y(), 1e-9);
    EXPECT_NEAR(T.p.z(), 0.2, 1e-9);  // the distal joint's height above the base
    expectSamePose(updateFramePlacement(m, d, cut_a), updateFramePlacement(m, d, cut_b), 1e-10,
                   "five-bar cut frames");
    forwardKinematics(r, dr, q);
    const Transform Tr = updateFramePlacement(r, dr, r.frameId("distal"));
    EXPECT_EQ(T.p, Tr.p);
    EXPECT_EQ(T.R, Tr.R);
    const VectorX v = VectorX::Constant(2, angle(rng)), acc = VectorX::Constant(2, angle(rng));
    EXPECT_EQ(rnea(m, d, q, v, acc), rnea(r, dr, q, v, acc));
  }
}
