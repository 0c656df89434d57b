// Modular robots from an AIM: the generated models equal hand-written models
// of the same robots (poses, Jacobians, tau, M at random states), and survive
// export to YAML and URDF.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "modyn/modular/model_builder.hpp"
#include "modyn/modyn.hpp"
#include "support/random_assembly.hpp"
#include "support/test_models.hpp"

using namespace modyn;
using namespace modyn::modular;

namespace {

std::string modelPath(const std::string& name) {
  return test::sourcePath("models/" + name);
}

// Same joint order (through `joint_map`, b's name of each of a's joints), and
// at random states the same poses and world-aligned Jacobians of the frame
// pairs, the same rnea torques and crba mass matrices.
void expectSameRobot(const Model& a, const Model& b,
                     const std::vector<std::pair<std::string, std::string>>& frames,
                     const std::vector<std::pair<std::string, std::string>>& joint_map,
                     std::mt19937_64& rng, double tol = 1e-12) {
  ASSERT_EQ(a.nq, b.nq);
  ASSERT_EQ(a.nv, b.nv);
  const std::vector<std::string> ja = a.jointNamesInOrder(), jb = b.jointNamesInOrder();
  ASSERT_EQ(ja.size(), joint_map.size());
  for (size_t k = 0; k < ja.size(); ++k) {
    EXPECT_EQ(ja[k], joint_map[k].first);
    EXPECT_EQ(jb[k], joint_map[k].second);
  }
  EXPECT_NEAR(a.totalMass(), b.totalMass(), 1e-12);
  Data da(a), db(b);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorX q = test::randomVector(rng, a.nq), v = 2.0 * test::randomVector(rng, a.nv),
                  acc = 3.0 * test::randomVector(rng, a.nv);
    forwardKinematics(a, da, q);
    forwardKinematics(b, db, q);
    for (const auto& [fa, fb] : frames) {
      const int ia = a.frameId(fa), ib = b.frameId(fb);
      const Transform Ta = updateFramePlacement(a, da, ia), Tb = updateFramePlacement(b, db, ib);
      EXPECT_TRUE(Ta.isApprox(Tb, tol)) << fa << " vs " << fb << "\n"
                                        << Ta.matrix() << "\n"
                                        << Tb.matrix();
      const Matrix6X Ja = frameJacobian(a, da, ia), Jb = frameJacobian(b, db, ib);
      EXPECT_LT(test::maxAbsDiff(Ja, Jb), tol) << fa << " vs " << fb;
    }
    const VectorX ta = rnea(a, da, q, v, acc), tb = rnea(b, db, q, v, acc);
    EXPECT_LT(test::maxAbsDiff(ta, tb), tol * std::max(1.0, ta.cwiseAbs().maxCoeff()))
        << ta.transpose() << "\n"
        << tb.transpose();
    const MatrixX Ma = crba(a, da, q), Mb = crba(b, db, q);
    EXPECT_LT(test::maxAbsDiff(Ma, Mb), tol * std::max(1.0, Ma.cwiseAbs().maxCoeff()));
  }
}

// The 6-DOF arm of models/modular_6dof_assembly.yaml written by hand: world
// poses of every module frame at q = 0 worked out from the catalogue's port
// geometry (docs/modular.md), each module a link from its frame to the next.
struct HandArm {
  Manipulator robot{"hand_6dof"};
  HandArm() {
    Matrix3 A, B, C;  // Rx(-pi/2), Rx(-pi/2) Ry(pi/2), Rx(-pi/2) Ry(pi)
    A << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    B << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    C << -1, 0, 0, 0, 0, -1, 0, -1, 0;
    const Matrix3 I = Matrix3::Identity();
    const auto W = [](const Matrix3& R, double x, double y, double z) {
      return Transform(R, Vector3(x, y, z));
    };
    // Module frames in the world at q = 0: plate, then per joint its frame and its child link's.
    const Transform plate = W(I, 0, 0, 0);
    const std::vector<Transform> joint{W(I, 0, 0, 0.07),       W(A, 0, 0.10, 0.17),
                                       W(A, 0.3, 0.19, 0.17),  W(A, 0.55, 0.27, 0.17),
                                       W(B, 0.66, 0.38, 0.17), W(C, 0.77, 0.27, 0.17)};
    const std::vector<Transform> link{W(I, 0, 0, 0.17),       W(A, 0, 0.15, 0.17),
                                      W(A, 0.3, 0.23, 0.17),  W(A, 0.55, 0.31, 0.17),
                                      W(B, 0.70, 0.38, 0.17), W(C, 0.77, 0.23, 0.17)};
    const Transform tool = W(C, 0.77, 0.11, 0.17);
    const auto box = [](double m, Vector3 c, double ixx, double iyy, double izz) {
      return MassProperties{m, c, Inertia::Tensor(ixx, 0, 0, iyy, 0, izz)};
    };
    const MassProperties link_mass[6] = {
        box(0.8, {0, 0, 0}, 0.0012, 0.0012, 0.0012),          // cube
        box(1.4, {0.15, 0, 0}, 0.0008, 0.011, 0.011),         // upper arm
        box(1.1, {0.125, 0, 0}, 0.0006, 0.0058, 0.0058),      // forearm
        box(0.5, {0.025, 0, 0.025}, 0.0004, 0.0006, 0.0004),  // elbows
        box(0.5, {0.025, 0, 0.025}, 0.0004, 0.0006, 0.0004),
        box(0.7, {0, 0, 0.05}, 0.0008, 0.0008, 0.0004)};  // gripper
    const MassProperties h80 = box(1.6, {0, 0, -0.01}, 0.0019, 0.0019, 0.0013),
                         r80 = box(0.3, {0, 0, 0.035}, 0.00012, 0.00012, 0.0002),
                         h60 = box(0.9, {0, 0, -0.008}, 0.00075, 0.00075, 0.0005),
                         r60 = box(0.18, {0, 0, 0.028}, 5e-5, 5e-5, 8e-5);
    const Gear g80{100, 3.3e-5, 0.8, 1.5}, g60{120, 1.2e-5, 0.4, 0.8};
    const JointLimits l80{-2.967, 2.967, 2.1, 120}, l60{-3.05, 3.05, 2.6, 40};

    Base& base = robot.add<Base>("world");
    connect(robot, base);
    Link& p = robot.add<Link>(plate.inverseTimes(joint[0]),
                              box(5.0, {0, 0, 0.01}, 0.0565, 0.0565, 0.1125), "plate");
    connect(base.frame_b, p.frame_a);
    Connector* prev = &p.frame_b;
    for (int k = 0; k < 6; ++k) {
      const bool big = k < 2;
      const std::string id =
          std::to_string(k + 1);  // names built by append: GCC 12 -Wrestrict false positive
      const std::string n = std::string("j").append(id);
      Link& h =
          robot.add<Link>(Transform::Identity(), big ? h80 : h60, std::string("h").append(id));
      auto& j = robot.add<RevoluteJoint>(Axis::Z, n);
      j.setGear(big ? g80 : g60).setLimits(big ? l80 : l60);
      Link& r = robot.add<Link>(joint[k].inverseTimes(link[k]), big ? r80 : r60,
                                std::string("r").append(id));
      const Transform next = k < 5 ? joint[k + 1] : tool;
      Link& l =
          robot.add<Link>(link[k].inverseTimes(next), link_mass[k], std::string("m").append(id));
      connect(*prev, h.frame_a);
      connect(h.frame_b, j.frame_a);
      connect(j.frame_b, r.frame_a);
      connect(r.frame_b, l.frame_a);
      prev = &l.frame_b;
    }
    robot.init();
  }
};

}  // namespace

TEST(ModularModel, SixDofArmEqualsTheHandWrittenArm) {
  const Catalogue cat = loadCatalogue(modelPath("modules_catalog.yaml"));
  const AssemblySpec spec = loadAssembly(modelPath("modular_6dof_assembly.yaml"));
  auto robot = assemble(cat, spec);
  HandArm hand;
  std::mt19937_64 rng(5);
  expectSameRobot(
      robot->model(), hand.robot.model(),
      {{"gripper", "m6"},
       {"gripper_mount", "r6"},
       {"cube", "r1"},
       {"upper_arm", "r2"},
       {"forearm", "r3"},
       {"wrist_elbow1", "r4"},
       {"wrist_elbow2", "r5"},
       {"j1", "j1"},
       {"j4_housing", "h4"},
       {"j6", "j6"}},
      {{"j1", "j1"}, {"j2", "j2"}, {"j3", "j3"}, {"j4", "j4"}, {"j5", "j5"}, {"j6", "j6"}}, rng);
  // The catalogue's drives reach the model: reflected rotor inertia and friction.
  const Model& m = robot->model();
  const int b1 = m.jointId("j1"), b6 = m.jointId("j6");
  EXPECT_NEAR(m.armature[b1], 100.0 * 100.0 * 3.3e-5, 1e-15);
  EXPECT_NEAR(m.armature[b6], 120.0 * 120.0 * 1.2e-5, 1e-15);
  EXPECT_EQ(m.gear_ratio[b6], 120.0);
  EXPECT_EQ(m.coulomb[b1], 1.5);
  EXPECT_EQ(m.limits[b6].effort, 40.0);
  // Total mass: plate, cube, tubes, elbows, gripper, two RD80 and four RD60.
  EXPECT_NEAR(m.totalMass(), 5.0 + 0.8 + 1.4 + 1.1 + 0.5 + 0.5 + 0.7 + 2 * 1.9 + 4 * 1.08, 1e-12);
}

TEST(ModularModel, TwoBranchAssemblyEqualsTheTwoBranchTree) {
  const Catalogue cat = loadCatalogue(modelPath("two_branch_catalog.yaml"));
  const AssemblySpec spec = loadAssembly(modelPath("two_branch_aim_assembly.yaml"));
  auto robot = assemble(cat, spec);
  auto tree = loadYaml(modelPath("two_branch_tree.yaml"));
  std::mt19937_64 rng(7);
  expectSameRobot(robot->model(), tree->model(),
                  {{"lift", "lift"},
                   {"left_yaw", "left/yaw"},
                   {"left_pitch", "left/pitch"},
                   {"left_slide", "left/slide"},
                   {"right_yaw", "right/yaw"},
                   {"right_pitch", "right/pitch"},
                   {"right_slide", "right/slide"},
                   {"left_finger.p2", "left/finger.tip"},
                   {"right_finger.p2", "right/finger.tip"},
                   {"torso.p2", "torso.left_shoulder"},
                   {"right_fore", "right/pitch"}},
                  {{"lift", "lift"},
                   {"left_yaw", "left/yaw"},
                   {"left_pitch", "left/pitch"},
                   {"left_slide", "left/slide"},
                   {"right_yaw", "right/yaw"},
                   {"right_pitch", "right/pitch"},
                   {"right_slide", "right/slide"}},
                  rng);
}

namespace {

std::vector<std::pair<std::string, std::string>> sameNames(const std::vector<std::string>& names) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& n : names) out.emplace_back(n, n);
  return out;
}
std::vector<std::string> frameNames(const Model& m) {
  std::vector<std::string> out;
  for (const Frame& f : m.frames) out.push_back(f.name);
  return out;
}

struct Example {
  const char* catalogue;
  const char* assembly;
};
const Example kExamples[] = {{"modules_catalog.yaml", "modular_6dof_assembly.yaml"},
                             {"two_branch_catalog.yaml", "two_branch_aim_assembly.yaml"}};

}  // namespace

TEST(ModularExport, YamlModelReloadsToTheSameModel) {
  std::mt19937_64 rng(11);
  for (const Example& e : kExamples) {
    const Catalogue cat = loadCatalogue(modelPath(e.catalogue));
    const AssemblySpec spec = loadAssembly(modelPath(e.assembly));
    const ComponentPlan plan = planComponents(cat, spec, buildKinematicGraph(cat, spec));
    auto built = buildManipulator(plan);
    auto reloaded = loadYamlString(toYaml(plan), {}, std::string("generated from ") + e.assembly);
    const Model& a = built->model();
    const Model& b = reloaded->model();
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(frameNames(a), frameNames(b));
    EXPECT_EQ(a.armature, b.armature);
    EXPECT_EQ(a.damping, b.damping);
    EXPECT_EQ(a.coulomb, b.coulomb);
    expectSameRobot(a, b, sameNames(frameNames(a)), sameNames(a.jointNamesInOrder()), rng);
  }
}

// The exported URDF carries the drives too (<transmission> with the gear ratio
// and modyn's rotor inertia, <dynamics> with the friction), so the re-imported
// model is the same: kinematics, every frame, M and tau with the drive terms.
TEST(ModularExport, UrdfReimportsToTheSameModel) {
  std::mt19937_64 rng(13);
  int geared_examples = 0;
  for (const Example& e : kExamples) {
    auto built =
        assemble(loadCatalogue(modelPath(e.catalogue)), loadAssembly(modelPath(e.assembly)));
    const Model& a = built->model();
    const std::string urdf = toUrdf(a);
    auto again = loadUrdfString(urdf, {}, std::string("exported ") + e.assembly);
    const Model& b = again->model();
    ASSERT_EQ(a.jointNamesInOrder(), b.jointNamesInOrder());
    bool geared = false;
    for (int i = 1; i < a.nbodies; ++i) {
      geared = geared || (a.armature[i] > 0.0 && a.gear_ratio[i] != 1.0 && a.coulomb[i] > 0.0);
      EXPECT_EQ(a.gear_ratio[i], b.gear_ratio[i]) << a.joint_names[i];
      EXPECT_NEAR(a.armature[i], b.armature[i], 1e-15 * a.armature[i]) << a.joint_names[i];
      EXPECT_EQ(a.damping[i], b.damping[i]) << a.joint_names[i];
      EXPECT_EQ(a.coulomb[i], b.coulomb[i]) << a.joint_names[i];
    }
    geared_examples += geared;
    Data da(a), db(b);
    for (int trial = 0; trial < 20; ++trial) {
      const VectorX q = test::randomVector(rng, a.nq), v = test::randomVector(rng, a.nv),
                    acc = test::randomVector(rng, a.nv);
      forwardKinematics(a, da, q);
      forwardKinematics(b, db, q);
      for (const Frame& f : a.frames) {
        ASSERT_TRUE(b.hasFrame(f.name)) << f.name;
        const int ia = a.frameId(f.name), ib = b.frameId(f.name);
        EXPECT_TRUE(
            updateFramePlacement(a, da, ia).isApprox(updateFramePlacement(b, db, ib), 1e-12))
            << f.name;
        EXPECT_LT(test::maxAbsDiff(frameJacobian(a, da, ia), frameJacobian(b, db, ib)), 1e-12)
            << f.name;
      }
      const VectorX ta = rnea(a, da, q, v, acc);
      EXPECT_LT(test::maxAbsDiff(ta, rnea(b, db, q, v, acc)),
                1e-12 * std::max(1.0, ta.cwiseAbs().maxCoeff()));
      const MatrixX Ma = crba(a, da, q);
      EXPECT_LT(test::maxAbsDiff(Ma, crba(b, db, q)),
                1e-12 * std::max(1.0, Ma.cwiseAbs().maxCoeff()));
    }
  }
  // The drives are there to compare: the shipped catalogue gives its joint modules one.
  EXPECT_GE(geared_examples, 1);
}

// Every module of the shipped catalogue in one assembly (a branching robot on
// a linear axis): the joint order follows the port numbers, the mass is the
// catalogue's, a drive sits where its port puts it, and the YAML twin is the
// same model.
TEST(ModularModel, EveryCatalogueModuleAssembles) {
  const std::string text = R"(name: every_module
base: plate
links:
  - {name: plate, module: BASE_PLATE}
  - {name: ext, module: EXT150}
  - {name: cube, module: CUBE100}
  - {name: elbow, module: ELBOW90}
  - {name: tube_a, module: OFFSET300}
  - {name: tube_b, module: OFFSET250}
  - {name: hand, module: GRIPPER}
joints:
  - {name: slide, module: LA300}
  - {name: yaw, module: RD80}
  - {name: side, module: RD60}
  - {name: pitch, module: RD60}
  - {name: wrist, module: RD60}
  - {name: reach, module: RD60}
aim:
  #  slide yaw side pitch wrist reach
  - [1,    0,  0,   0,    0,    0]   # plate
  - [1,    2,  0,   0,    0,    0]   # ext
  - [0,    1,  3,   6,    0,    0]   # cube
  - [0,    0,  1,   0,    2,    0]   # elbow
  - [0,    0,  0,   1,    0,    2]   # tube_a
  - [0,    0,  0,   0,    0,    1]   # tube_b
  - [0,    0,  0,   0,    1,    0]   # hand
)";
  const Catalogue cat = loadCatalogue(modelPath("modules_catalog.yaml"));
  const AssemblySpec spec = loadAssemblyString(text, "every_module_assembly.yaml");
  // Ports in increasing number: the cube's 3 (+x, 'side') before its 6 (-y, 'pitch').
  const KinematicGraph g = buildKinematicGraph(cat, spec);
  const std::vector<std::string> order{"slide", "yaw", "side", "wrist", "pitch", "reach"};
  ASSERT_EQ(g.joint_order.size(), order.size());
  for (size_t k = 0; k < order.size(); ++k)
    EXPECT_EQ(spec.joints[static_cast<size_t>(g.joint_order[k])].name, order[k]);
  const ComponentPlan plan = planComponents(cat, spec, g);
  auto robot = buildManipulator(plan);
  const Model& m = robot->model();
  EXPECT_EQ(m.jointNamesInOrder(), order);
  EXPECT_EQ(m.joint_type[m.jointId("slide")], JointType::PrismaticZ);
  double mass = 0.0;
  for (const LinkModule& l : cat.links)
    if (l.kind != LinkModuleKind::Base && l.name != "ELBOW90" && l.name != "OFFSET300" &&
        l.name != "OFFSET250")
      mass += l.mass.mass;        // ext, cube, hand
  mass += 0.5 + 1.4 + 1.1 + 5.0;  // elbow, the tubes, the plate
  mass += (3.2 + 0.8) + (1.6 + 0.3) + 4 * (0.9 + 0.18);
  EXPECT_NEAR(m.totalMass(), mass, 1e-12);
  // At q = 0 the 'side' drive sits on the cube's +x face: 0.05 + 0.04 out along +x.
  Data d(m);
  const Transform& cube = framePlacement(m, d, VectorX::Zero(m.nq), m.frameId("cube"));
  const Transform& side = framePlacement(m, d, VectorX::Zero(m.nq), m.frameId("side"));
  EXPECT_TRUE(cube.inverseTimes(side).p.isApprox(Vector3(0.09, 0, 0), 1e-15));
  EXPECT_TRUE((cube.R.transpose() * side.R * Vector3::UnitZ()).isApprox(Vector3::UnitX(), 1e-15));
  auto reloaded = loadYamlString(toYaml(plan), {}, "generated");
  std::mt19937_64 rng(67);
  expectSameRobot(m, reloaded->model(), sameNames(frameNames(m)), sameNames(order), rng);
}

// A drive mounted the other way round (its output on the base plate, its
// housing carried by the joint): the same motion, the masses swapped. The
// hand-written twin: the RD80's frame 0.07 above the floor, upside down, so its
// housing's centre of mass is 0.01 above the joint frame and the extension's
// 0.125; the rotor stays with the plate.
// Turning a module by t about the port it sits on is the same as that port
// of the link module being turned by Rz(t) about its own z axis (mate(t) =
// Rz(t) mate(0), its own inverse): built the second way, with a copy of the
// link module per instance and no turns, the two models are the same.
void expectTurnsAreRotatedPorts(const Catalogue& cat, const AssemblySpec& spec,
                                std::mt19937_64& rng) {
  Catalogue cat2 = cat;
  AssemblySpec spec2 = spec;
  spec2.aim_turn.setZero(spec.rows(), spec.cols());
  int turned = 0;
  for (int r = 0; r < spec.rows(); ++r) {
    LinkModule copy = *cat.findLink(spec.links[static_cast<size_t>(r)].module);
    copy.name = "turned_" + spec.links[static_cast<size_t>(r)].name;
    for (int c = 0; c < spec.cols(); ++c) {
      const double t = spec.turn(r, c);
      if (t == 0.0) continue;
      ++turned;
      Transform& port = copy.ports[static_cast<size_t>(std::abs(spec.aim(r, c)) - 1)];
      port = port * Transform::Rotation(Eigen::AngleAxisd(t, Vector3::UnitZ()).toRotationMatrix());
    }
    cat2.links.push_back(copy);
    spec2.links[static_cast<size_t>(r)].module = copy.name;
  }
  ASSERT_GT(turned, 0);
  auto a = assemble(cat, spec), b = assemble(cat2, spec2);
  std::vector<std::pair<std::string, std::string>> frames;
  // Every frame but the turned ports themselves (turned by construction on one side).
  for (const Frame& f : a->model().frames)
    if (f.kind != FrameKind::Base && f.kind != FrameKind::Port) frames.emplace_back(f.name, f.name);
  std::vector<std::pair<std::string, std::string>> joints;
  for (const std::string& n : a->model().jointNamesInOrder()) joints.emplace_back(n, n);
  expectSameRobot(a->model(), b->model(), frames, joints, rng);
}

TEST(ModularModel, TurnedModulesAreRotatedPorts) {
  std::mt19937_64 rng(73);
  const Catalogue cat = loadCatalogue(modelPath("modules_catalog.yaml"));
  AssemblySpec spec = loadAssembly(modelPath("modular_6dof_assembly.yaml"));
  spec.aim_turn.setZero(spec.rows(), spec.cols());
  // Every attachment turned: parent and child sides, quarter turns and others.
  const double turns[] = {M_PI / 2, -0.3, M_PI, 1.1, -M_PI / 2, 2.5};
  for (int r = 0, k = 0; r < spec.rows(); ++r)
    for (int c = 0; c < spec.cols(); ++c)
      if (spec.aim(r, c) != 0) spec.aim_turn(r, c) = turns[k++ % 6];
  expectTurnsAreRotatedPorts(cat, spec, rng);
  for (int k = 0; k < 20; ++k) {
    const test::RandomAssembly ra = test::randomAssembly(rng, 1 + k % 8);
    if (ra.spec.aim_turn.cwiseAbs().maxCoeff() > 0.0)
      expectTurnsAreRotatedPorts(ra.catalogue, ra.spec, rng);
  }
}

// A yaw drive between the base plate and an extension; the AIM rows follow.
const std::string kPlateYawExtension = R"(base: plate
links:
  - {name: plate, module: BASE_PLATE}
  - {name: ext, module: EXT150}
joints:
  - {name: yaw, module: RD80}
aim:
)";

// In the file: [port, degrees]; a quarter turn is exact, and a turn about the
// axis of the joint it carries only turns the frames after it.
TEST(ModularModel, TurnedModuleInTheAssemblyFile) {
  const std::string& head = kPlateYawExtension;
  const Catalogue cat = loadCatalogue(modelPath("modules_catalog.yaml"));
  const AssemblySpec spec =
      loadAssemblyString(head + "  - [[1, 90]]\n  - [[-1, -45]]\n", "turned_assembly.yaml");
  EXPECT_EQ(spec.aim(0, 0), 1);
  EXPECT_EQ(spec.aim(1, 0), -1);
  EXPECT_NEAR(spec.aim_turn(0, 0), M_PI / 2, 1e-15);
  EXPECT_NEAR(spec.aim_turn(1, 0), -M_PI / 4, 1e-15);
  Matrix3 quarter;
  quarter << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // Rz(pi/2) Rx(pi), exactly
  EXPECT_EQ(mate(M_PI / 2).R, quarter);
  EXPECT_EQ(mate(-3 * M_PI / 2).R, quarter);
  EXPECT_TRUE((mate(0.7) * mate(0.7)).isApprox(Transform::Identity(), 1e-15));
  // The yaw drive's axis is the port axis: turning it about that axis moves
  // the link after it as a joint angle would: ext(q) turned = ext(q + t) plain,
  // where t is the sum of both turns (the child's is seen from the other side).
  auto turned = assemble(cat, spec);
  auto plain =
      assemble(cat, loadAssemblyString(head + "  - [1]\n  - [1]\n", "plain_assembly.yaml"));
  Data a(turned->model()), b(plain->model());
  for (const double q : {-1.0, 0.0, 0.6}) {
    const Transform Ta =
        framePlacement(turned->model(), a, VectorX::Constant(1, q), turned->model().frameId("ext"));
    const Transform Tb =
        framePlacement(plain->model(), b, VectorX::Constant(1, q + M_PI / 2 - M_PI / 4),
                       plain->model().frameId("ext"));
    EXPECT_TRUE(Ta.isApprox(Tb, 1e-14)) << q;
  }
}

TEST(ModularModel, ReversedJointModule) {
  const std::string text = kPlateYawExtension + "  - [-1]\n  - [1]\n";
  const Catalogue cat = loadCatalogue(modelPath("modules_catalog.yaml"));
  auto robot = assemble(cat, loadAssemblyString(text, "reversed_assembly.yaml"));
  Manipulator hand("hand");
  Base& base = hand.add<Base>("world");
  connect(hand, base);
  auto& offset = hand.add<FixedJoint>(Transform::Translation({0, 0, 0.07}));
  auto& yaw = hand.add<RevoluteJoint>(Axis::Z, "yaw");
  yaw.setGear({100, 3.3e-5, 0.8, 1.5}).setLimits({-2.967, 2.967, 2.1, 120});
  auto& housing = hand.add<Link>(
      Transform::Translation({0, 0, 0.05}),
      MassProperties{1.6, {0, 0, 0.01}, Inertia::Tensor(0.0019, 0, 0, 0.0019, 0, 0.0013)}, "h");
  auto& ext = hand.add<Link>(
      Transform::Identity(),
      MassProperties{0.45, {0, 0, 0.075}, Inertia::Tensor(0.0009, 0, 0, 0.0009, 0, 0.0001)}, "e");
  auto& fixed_mass = hand.add<Link>(  // the plate and the rotor: fixed, only in the total mass
      Transform::Identity(), MassProperties{5.3, {0, 0, 0.01}, Matrix3::Identity() * 0.1}, "f");
  connect(base.frame_b, fixed_mass.frame_a);
  connect(base.frame_b, offset.frame_a);
  connect(offset.frame_b, yaw.frame_a);
  connect(yaw.frame_b, housing.frame_a);
  connect(housing.frame_b, ext.frame_a);
  hand.init();
  std::mt19937_64 rng(71);
  expectSameRobot(robot->model(), hand.model(), {{"ext", "e"}, {"yaw_housing", "h"}},
                  {{"yaw", "yaw"}}, rng);
  // Mounted normally the same link moves the same way but carries the rotor.
  auto normal = assemble(
      cat, loadAssemblyString(kPlateYawExtension + "  - [1]\n  - [1]\n", "normal_assembly.yaml"));
  Data a(robot->model()), b(normal->model());
  const VectorX q = VectorX::Constant(1, 0.4);
  const MatrixX Ma = crba(robot->model(), a, q), Mb = crba(normal->model(), b, q);
  EXPECT_GT(std::abs(Ma(0, 0) - Mb(0, 0)), 1e-4);
  EXPECT_TRUE(
      framePlacement(robot->model(), a, q, robot->model().frameId("ext"))
          .isApprox(framePlacement(normal->model(), b, q, normal->model().frameId("ext")), 1e-15));
}

// The command-line tool tells assembly files from model files by their 'aim'
// key; a model file without the word is not parsed a second time for it.
TEST(ModularAssemblyFile, IsRecognisedByItsAimKey) {
  const std::string models = std::string(MODYN_SOURCE_DIR) + "/models/";
  EXPECT_TRUE(modular::isAssemblyFile(models + "modular_6dof_assembly.yaml"));
  EXPECT_TRUE(modular::isAssemblyFile(models + "two_branch_aim_assembly.yaml"));
  EXPECT_FALSE(modular::isAssemblyFile(models + "palletizer.yaml"));
  EXPECT_FALSE(modular::isAssemblyFile(models + "modules_catalog.yaml"));
  const auto dir = std::filesystem::temp_directory_path() / "modyn_is_assembly";
  std::filesystem::create_directories(dir);
  const auto check = [&](const std::string& text, bool expected) {
    const std::string path = (dir / "f.yaml").string();
    std::ofstream(path) << text;
    EXPECT_EQ(modular::isAssemblyFile(path), expected) << text;
  };
  check("{name: x, catalog: c.yaml, aim: [[1]]}\n", true);  // flow style
  check("\"aim\": [[1]]\n", true);                          // quoted key
  check("name: aim\ncomponents: []\n", false);              // the word, not the key
  check("name: x\nnotes: {claim: 1}\n", false);             // a longer word
  check("name: x\nnotes: \"aim: not a key\"\n", false);     // a key inside a string: parsed, no aim
  std::filesystem::remove_all(dir);
}
