// Cut joints (CutJoint, YAML cut_joint).
// Spherical: a crank whose tip drags a passive leg (universal joint and
// prismatic joint, all dependent) through a spherical cut, against its closed
// forms: the leg length |C - O| and its rate, the cut's force on a point-mass
// tip m (C'' - g) and the crank torque from the free-body balance; energy; the
// errors of bad cuts with their file lines.
// Rigid: a serial arm whose last link is welded by a rigid cut to a dependent
// free-flyer instead of riding on its last joint gives the serial arm's pose,
// Jacobian, torques and mass matrix, and the weld transmits the serial arm's
// last joint wrench.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "modyn/io/yaml_model.hpp"
#include "modyn/modyn.hpp"

using namespace modyn;

namespace {

// Crank: radius 0.2 about z at the origin, its tip C. Leg: universal joint at
// O = (0.1, 0.05, 0.6) (axes perpendicular to the home direction, written as
// world vectors), prismatic along the home direction d, tip (0.3 kg point
// mass) at its coordinate; cut between C and the tip.
const char* kCrankLeg = R"(name: crank_leg
components:
  - {name: base, type: base}
  - {name: crank, type: revolute, axis: z}
  - {name: crank_link, type: link, placement: {xyz: [0.2, 0, 0]}, mass: 0.5, com: [0.1, 0, 0], inertia: {ixx: 0.0001, iyy: 0.002, izz: 0.002}}
  - {name: mount, type: fixed, placement: {xyz: [0.1, 0.05, 0.6]}}
  - {name: u1, type: revolute, mode: dependent, axis: [0.4472135954999579, 0.8944271909999159, 0]}
  - {name: u2, type: revolute, mode: dependent, axis: [0.879291966536774, -0.439645983268387, 0.18318582636182795]}
  - {name: slide, type: prismatic, mode: dependent, axis: [0.1638463841038081, -0.08192319205190406, -0.9830783046228485], assembly: 0.6103277807866851}
  - {name: tip, type: link, mass: 0.3}
  - {name: cut, type: cut_joint, kind: spherical}
connect:
  - [base, crank, crank_link, cut.frame_a1]
  - [base, mount, u1, u2, slide, tip, cut.frame_a2]
)";

std::string replaced(std::string s, const std::string& what, const std::string& with) {
  const size_t at = s.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  if (at != std::string::npos) s.replace(at, what.size(), with);
  return s;
}

const Vector3 kO(0.1, 0.05, 0.6);

Vector3 crankTip(double t) {
  return 0.2 * Vector3(std::cos(t), std::sin(t), 0.0);
}

TEST(CutJoint, CrankLegMatchesItsClosedForms) {
  const auto robot = loadYamlString(kCrankLeg, {}, "crank_leg.yaml");
  const Model& m = robot->model();
  ASSERT_EQ(m.nq, 1);
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_EQ(m.loops[0].kind, ConstraintKind::Spherical);
  EXPECT_EQ(m.closure_rows, 3);
  EXPECT_FALSE(m.closure_groups[0].analytic);
  EXPECT_TRUE(m.warnings.empty());
  Data d(m);
  const int slide = m.jointId("slide"), tip = m.frameId("tip");
  const double I = 0.002 + 0.5 * 0.1 * 0.1;  // crank about its axis
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), rate(-3.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    const double t = angle(rng), w = rate(rng), al = rate(rng);
    const VectorX q = VectorX::Constant(1, t), v = VectorX::Constant(1, w),
                  a = VectorX::Constant(1, al);
    forwardKinematics(m, d, q);
    const Vector3 C = crankTip(t), dC = 0.2 * Vector3(-std::sin(t), std::cos(t), 0.0);
    // Leg length and its rate.
    const double len = (C - kO).norm();
    EXPECT_NEAR(d.q_tree(m.idx_q[slide]), len, 1e-12);
    EXPECT_NEAR(d.G_tree(m.idx_v[slide], 0), (C - kO).dot(dC) / len, 1e-12);
    EXPECT_LT((framePlacement(m, d, q, tip).p - C).norm(), 1e-12);
    // The cut's force on the tip (its frame_a2 end) accelerates the point mass.
    const Vector3 ddC = 0.2 * Vector3(-std::cos(t) * w * w - std::sin(t) * al,
                                      -std::sin(t) * w * w + std::cos(t) * al, 0);
    const Vector3 F = constraintForces(m, d, q, v, a);
    ASSERT_EQ(d.constraint_force.size(), 3);
    EXPECT_LT((F - 0.3 * (ddC - m.gravity)).norm(), 1e-9);
    // The crank: I alpha = tau - (C x F)_z (the tip pulls it with -F).
    const double tau = rnea(m, d, q, v, a)(0);
    EXPECT_NEAR(tau, I * al + C.cross(F).z(), 1e-9);
    EXPECT_NEAR(rodForces(m, d, q, v, a)(0), F.norm(), 1e-12);
  }
  // Passive: energy is kept.
  Simulator sim(m, Integrator::RK4, 1e-4);
  sim.setState(VectorX::Constant(1, 0.3), VectorX::Constant(1, 2.0));
  const double e0 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  for (int k = 0; k < 2000; ++k) sim.step();
  const double e1 = kineticEnergy(m, d, sim.q(), sim.v()) + potentialEnergy(m, d, sim.q());
  EXPECT_NEAR(e1, e0, 1e-9 * std::abs(e0));
}

TEST(CutJoint, BadCutsAreErrorsAtTheirLines) {
  const auto error = [](const std::string& text) -> std::string {
    try {
      loadYamlString(text, {}, "t.yaml");
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  // Both ends on one body.
  std::string msg =
      error(replaced(kCrankLeg, "[base, mount, u1, u2, slide, tip, cut.frame_a2]",
                     "[base, mount, u1, u2, slide, tip]\n  - [crank_link, cut.frame_a2]"));
  EXPECT_EQ(msg.rfind("t.yaml:11: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("both ends are on the same rigid body"), std::string::npos) << msg;
  // An unknown kind.
  msg = error(replaced(kCrankLeg, "kind: spherical", "kind: ball"));
  EXPECT_EQ(msg.rfind("t.yaml:11: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("'kind' must be 'spherical'"), std::string::npos) << msg;
  // Two dependent coordinates for three constraints.
  msg = error(replaced(kCrankLeg, "type: prismatic, mode: dependent", "type: prismatic"));
  EXPECT_NE(msg.find("2 dependent coordinate(s)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3 loop constraint(s)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("three coordinates of a point"), std::string::npos) << msg;
}

const char* kSerialArm = R"(name: arm3
components:
  - {name: base, type: base}
  - {name: j1, type: revolute, axis: z}
  - {name: l1, type: link, placement: {xyz: [0, 0, 0.4]}, mass: 2.0, com: [0, 0, 0.2], inertia: {ixx: 0.03, iyy: 0.03, izz: 0.004}}
  - {name: j2, type: revolute, axis: y}
  - {name: l2, type: link, placement: {xyz: [0.5, 0, 0]}, mass: 1.5, com: [0.25, 0, 0], inertia: {ixx: 0.002, iyy: 0.03, izz: 0.03}}
  - {name: j3, type: revolute, axis: y}
  - {name: l3, type: link, placement: {xyz: [0.3, 0, 0.05]}, mass: 0.8, com: [0.15, 0.02, 0.01], inertia: {ixx: 0.001, iyy: 0.006, izz: 0.006, ixy: 0.0002}}
connect:
  - [base, j1, l1, j2, l2, j3, l3]
)";

// The same arm, l3 on a dependent free-flyer (mounted where j3 is at q = 0)
// and welded to j3 by a rigid cut.
const char* kWeldedArm = R"(name: arm3_welded
components:
  - {name: base, type: base}
  - {name: j1, type: revolute, axis: z}
  - {name: l1, type: link, placement: {xyz: [0, 0, 0.4]}, mass: 2.0, com: [0, 0, 0.2], inertia: {ixx: 0.03, iyy: 0.03, izz: 0.004}}
  - {name: j2, type: revolute, axis: y}
  - {name: l2, type: link, placement: {xyz: [0.5, 0, 0]}, mass: 1.5, com: [0.25, 0, 0], inertia: {ixx: 0.002, iyy: 0.03, izz: 0.03}}
  - {name: j3, type: revolute, axis: y}
  - {name: mount, type: fixed, placement: {xyz: [0.5, 0, 0.4]}}
  - {name: float, type: free_flyer, mode: dependent}
  - {name: l3, type: link, placement: {xyz: [0.3, 0, 0.05]}, mass: 0.8, com: [0.15, 0.02, 0.01], inertia: {ixx: 0.001, iyy: 0.006, izz: 0.006, ixy: 0.0002}}
  - {name: weld, type: cut_joint, kind: rigid}
connect:
  - [base, j1, l1, j2, l2, j3, weld.frame_a1]
  - [base, mount, float, l3]
  - [float, weld.frame_a2]
)";

TEST(CutJoint, RigidCutIsTheSerialJoint) {
  const auto serial = loadYamlString(kSerialArm, {}, "arm3.yaml");
  const auto welded = loadYamlString(kWeldedArm, {}, "arm3_welded.yaml");
  const Model& ms = serial->model();
  const Model& mw = welded->model();
  ASSERT_EQ(mw.nq, 3);
  EXPECT_EQ(mw.closure_rows, 6);
  EXPECT_TRUE(mw.warnings.empty());
  Data ds(ms), dw(mw);
  const int fs = ms.frameId("l3"), fw = mw.frameId("l3");
  const int l3 = ms.jointId("j3");
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> angle(-1.5, 1.5), rate(-2.0, 2.0);
  for (int k = 0; k < 30; ++k) {
    VectorX q(3), v(3), a(3);
    for (int i = 0; i < 3; ++i) q(i) = angle(rng), v(i) = rate(rng), a(i) = rate(rng);
    const Transform Ts = framePlacement(ms, ds, q, fs), Tw = framePlacement(mw, dw, q, fw);
    EXPECT_LT((Ts.p - Tw.p).norm(), 1e-12);
    EXPECT_LT((Ts.R - Tw.R).norm(), 1e-12);
    EXPECT_LT((computeFrameJacobian(ms, ds, q, fs) - computeFrameJacobian(mw, dw, q, fw)).norm(),
              1e-11);
    const VectorX tau_s = rnea(ms, ds, q, v, a);
    EXPECT_LT((tau_s - rnea(mw, dw, q, v, a)).norm(), 1e-10 * (1 + tau_s.norm()));
    EXPECT_LT((crba(ms, ds, q) - crba(mw, dw, q)).norm(), 1e-11);
    EXPECT_LT((aba(mw, dw, q, v, tau_s) - a).norm(), 1e-9);
    // The weld carries what j3 carries into l3: its wrench on l3 (world
    // axes, about the joint) is the serial arm's joint wrench there.
    rnea(ms, ds, q, v, a);
    const Matrix3& R = ds.oMi[l3].R;
    const Vector3 force = R * ds.f[l3].f, moment = R * ds.f[l3].n;
    const VectorX F = constraintForces(mw, dw, q, v, a);
    ASSERT_EQ(F.size(), 6);
    EXPECT_LT((F.head<3>() - force).norm(), 1e-9 * (1 + force.norm()));
    EXPECT_LT((F.tail<3>() - moment).norm(), 1e-9 * (1 + moment.norm()));
  }
}

}  // namespace
