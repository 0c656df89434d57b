// Revolute and universal cut joints, and loops with redundant constraints.
// Planar four-bar (crank 0.15, coupler 0.45, rocker 0.35, ground 0.50 m,
// gravity in the plane) closed three ways: a connecting rod (one constraint,
// closed form), a revolute cut at the coupler-rocker pin (five constraints,
// two of them independent in the plane), a rigid cut in the middle of the
// coupler (six, three independent). The last two keep only their independent
// constraints; all three give the circle-intersection closed form, the same
// torques and mass matrix, and forces that match the massless coupler's
// tension. Spatial loops: a revolute cut equals a rigid cut behind a
// dependent revolute joint about its axis (on a massless link), a universal
// cut a rigid cut behind two (the cross), in pose, Jacobian, torques, mass
// matrix and transmitted wrench.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "modyn/io/yaml_model.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

const double kCrank = 0.15, kCoupler = 0.45, kRocker = 0.35, kGround = 0.5;

const char* kFourBarHead = R"(name: four_bar
gravity: [0, -9.81, 0]
components:
  - {name: base, type: base}
  - {name: crank, type: revolute, axis: z}
  - {name: crank_link, type: link, placement: {xyz: [0.15, 0, 0]}, mass: 0.4, com: [0.075, 0, 0], inertia: {ixx: 0.0001, iyy: 0.001, izz: 0.001}}
  - {name: pivot2, type: fixed, placement: {xyz: [0.5, 0, 0]}}
  - {name: rocker, type: revolute, axis: z, mode: dependent, assembly: 1.7}
  - {name: rocker_link, type: link, placement: {xyz: [0.35, 0, 0]}, mass: 0.6, com: [0.175, 0, 0], inertia: {ixx: 0.0002, iyy: 0.006, izz: 0.006}}
)";

// The coupler as a massless connecting rod.
std::string fourBarRod() {
  return std::string(kFourBarHead) + R"(  - {name: rod, type: connecting_rod, length: 0.45}
connect:
  - [base, crank, crank_link, rod.frame_a1]
  - [base, pivot2, rocker, rocker_link, rod.frame_a2]
)";
}

// The coupler as a massless link on a dependent pin at the crank, closed at
// the rocker pin by a revolute cut.
std::string fourBarRevoluteCut() {
  return std::string(kFourBarHead) +
         R"(  - {name: coupler, type: revolute, axis: z, mode: dependent, assembly: 0.9}
  - {name: coupler_link, type: link, placement: {xyz: [0.45, 0, 0]}}
  - {name: pin, type: cut_joint, kind: revolute}
connect:
  - [base, crank, crank_link, coupler, coupler_link, pin.frame_a1]
  - [base, pivot2, rocker, rocker_link, pin.frame_a2]
)";
}

// The coupler in two massless halves, one on a dependent pin at each end,
// welded in the middle by a rigid cut (the rocker half's end turned by pi so
// that the two frames coincide).
std::string fourBarRigidCut() {
  return std::string(kFourBarHead) +
         R"(  - {name: coupler, type: revolute, axis: z, mode: dependent, assembly: 0.9}
  - {name: half1, type: link, placement: {xyz: [0.225, 0, 0]}}
  - {name: coupler2, type: revolute, axis: z, mode: dependent, assembly: 2.3}
  - {name: half2, type: link, placement: {xyz: [0.225, 0, 0], rpy: [0, 0, 3.141592653589793]}}
  - {name: weld, type: cut_joint, kind: rigid}
connect:
  - [base, crank, crank_link, coupler, half1, weld.frame_a1]
  - [base, pivot2, rocker, rocker_link, coupler2, half2, weld.frame_a2]
)";
}

// The rocker pin B for crank angle t: circle(A, coupler) meets circle(O2,
// rocker), on the side of +n (the assembled branch, B above the ground line
// at t = 0).
Vector3 fourBarPin(double t) {
  const Vector3 a = kCrank * Vector3(std::cos(t), std::sin(t), 0.0);
  const Vector3 o2(kGround, 0.0, 0.0);
  const double dist = (o2 - a).norm();
  const Vector3 u = (o2 - a) / dist;
  const Vector3 n(-u.y(), u.x(), 0.0);
  const double along = (kCoupler * kCoupler - kRocker * kRocker + dist * dist) / (2.0 * dist);
  return a + along * u + std::sqrt(kCoupler * kCoupler - along * along) * n;
}

struct FourBars {
  std::unique_ptr<Manipulator> rod, revolute, rigid;
};

FourBars loadFourBars() {
  FourBars f;
  f.rod = loadYamlString(fourBarRod(), {}, "four_bar_rod.yaml");
  f.revolute = loadYamlString(fourBarRevoluteCut(), {}, "four_bar_revolute.yaml");
  f.rigid = loadYamlString(fourBarRigidCut(), {}, "four_bar_rigid.yaml");
  return f;
}

// Kept constraints of a model's one loop.
int keptOf(const Model& m) {
  return static_cast<int>(m.closure_groups.at(0).keep.size());
}

TEST(RedundantCuts, FourBarKeepsOnlyItsIndependentConstraints) {
  const FourBars f = loadFourBars();
  const Model& rev = f.revolute->model();
  const Model& rig = f.rigid->model();
  EXPECT_TRUE(rev.warnings.empty()) << rev.warnings.front();
  EXPECT_TRUE(rig.warnings.empty()) << rig.warnings.front();
  ASSERT_EQ(rev.nv, 1);
  ASSERT_EQ(rig.nv, 1);
  EXPECT_EQ(rev.closure_rows, 5);
  EXPECT_EQ(rev.closure_dofs, 2);
  EXPECT_EQ(keptOf(rev), 2);
  EXPECT_EQ(rig.closure_rows, 6);
  EXPECT_EQ(rig.closure_dofs, 3);
  EXPECT_EQ(keptOf(rig), 3);
  // In the plane the point rows x, y are kept, and the rigid cut's z turn.
  EXPECT_EQ(rev.closure_groups[0].keep, (std::vector<int>{0, 1}));
  EXPECT_EQ(rig.closure_groups[0].keep, (std::vector<int>{0, 1, 5}));
}

TEST(RedundantCuts, FourBarClosedThreeWaysMatchesTheCircleIntersection) {
  const FourBars f = loadFourBars();
  const Manipulator* robots[] = {f.rod.get(), f.revolute.get(), f.rigid.get()};
  for (const Manipulator* r : robots) {
    const Model& m = r->model();
    Data d(m);
    const int tip = m.frameId("rocker_link");
    for (int k = 0; k < 13; ++k) {
      const double t = -3.0 + 0.5 * k;  // the crank turns fully (a Grashof crank-rocker)
      forwardKinematics(m, d, test::vec1(t));
      updateFramePlacements(m, d);
      EXPECT_LT((d.oMf[tip].p - fourBarPin(t)).norm(), 1e-10) << m.name << " t=" << t;
    }
  }
}

TEST(RedundantCuts, FourBarClosedThreeWaysHasOneDynamics) {
  const FourBars f = loadFourBars();
  const Model& mr = f.rod->model();
  Data dr(mr);
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Manipulator* robot : {f.revolute.get(), f.rigid.get()}) {
    const Model& m = robot->model();
    Data d(m);
    for (int k = 0; k < 10; ++k) {
      const VectorX q = test::vec1(3.0 * u(rng)), v = test::vec1(4.0 * u(rng)),
                    a = test::vec1(10.0 * u(rng));
      const double tau_rod = rnea(mr, dr, q, v, a)(0);
      EXPECT_NEAR(rnea(m, d, q, v, a)(0), tau_rod, 1e-9 * (1.0 + std::abs(tau_rod))) << m.name;
      const double mass = crba(mr, dr, q)(0, 0);
      EXPECT_NEAR(crba(m, d, q)(0, 0), mass, 1e-12) << m.name;
      const double qdd = aba(mr, dr, q, v, test::vec1(0.3))(0);
      EXPECT_NEAR(aba(m, d, q, v, test::vec1(0.3))(0), qdd, 1e-8 * (1.0 + std::abs(qdd))) << m.name;
      EXPECT_LT(test::powerBalanceError(m, d, q, v, a, rnea(m, d, q, v, a)), 1e-6) << m.name;
    }
  }
}

TEST(RedundantCuts, FourBarCutsTransmitTheCouplersTension) {
  const FourBars f = loadFourBars();
  const Model& mr = f.rod->model();
  Data dr(mr);
  const Model& rev = f.revolute->model();
  Data dv(rev);
  const Model& rig = f.rigid->model();
  Data dg(rig);
  for (int k = 0; k < 6; ++k) {
    const double t = -2.5 + k;
    const VectorX q = test::vec1(t), v = test::vec1(1.5 - 0.4 * k), a = test::vec1(2.0 * k - 5.0);
    const double tension = rodForces(mr, dr, q, v, a)(0);
    // The massless coupler is a two-force member: on the rocker pin B the
    // tension pulls toward the crank pin A.
    const Vector3 pa = kCrank * Vector3(std::cos(t), std::sin(t), 0.0);
    const Vector3 pb = fourBarPin(t);
    const Vector3 expected = tension * (pa - pb) / kCoupler;
    const double scale = 1.0 + expected.norm();
    const VectorX& fv = constraintForces(rev, dv, q, v, a);
    ASSERT_EQ(fv.size(), 5);
    EXPECT_LT((fv.head<3>() - expected).norm(), 1e-9 * scale) << "t=" << t;
    EXPECT_EQ(fv(3), 0.0);  // redundant: they carry nothing
    EXPECT_EQ(fv(4), 0.0);
    const VectorX& fg = constraintForces(rig, dg, q, v, a);
    ASSERT_EQ(fg.size(), 6);
    EXPECT_LT((fg.head<3>() - expected).norm(), 1e-9 * scale) << "t=" << t;
    EXPECT_NEAR(fg(5), 0.0, 1e-9 * scale);  // no bending moment in a pinned massless bar
    EXPECT_EQ(fg(3), 0.0);
    EXPECT_EQ(fg(4), 0.0);
  }
}

TEST(RedundantCuts, FourBarRigidCutIsTheSameWhateverDataDidBeforeAndAllocatesNothing) {
  const FourBars f = loadFourBars();
  const Model& m = f.rigid->model();
  Data reused(m);
  const VectorX v = test::vec1(0.7), a = test::vec1(-1.1);
  for (int k = 0; k < 8; ++k) {
    const VectorX q = test::vec1(-2.0 + 0.55 * k);
    Data fresh(m);
    const VectorX tau_fresh = rnea(m, fresh, q, v, a);
    const VectorX tau_reused = rnea(m, reused, q, v, a);
    EXPECT_EQ(tau_reused(0), tau_fresh(0)) << "q=" << q(0);
  }
  if (test::countsMalloc()) {
    const VectorX q = test::vec1(0.4);
    for (int k = 0; k < 2; ++k) {  // the first calls size what they use
      rnea(m, reused, q, v, a);
      constraintForces(m, reused, q, v, a);
      aba(m, reused, q, v, a);
    }
    EXPECT_EQ(test::allocationsDuring([&] {
                rnea(m, reused, q, v, a);
                constraintForces(m, reused, q, v, a);
                aba(m, reused, q, v, a);
              }),
              0u);
  }
}

TEST(RedundantCuts, TooFewDependentCoordinatesForTheIndependentConstraints) {
  // The revolute-cut four-bar with its coupler pin driven: one dependent
  // coordinate for the two independent constraints of the plane.
  std::string text = fourBarRevoluteCut();
  const std::string what =
      "{name: coupler, type: revolute, axis: z, mode: dependent, assembly: 0.9}";
  text.replace(text.find(what), what.size(), "{name: coupler, type: revolute, axis: z}");
  try {
    loadYamlString(text, {}, "four_bar_revolute.yaml");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("revolute cut joint 'pin'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("1 dependent coordinate(s)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("5 loop constraint(s)"), std::string::npos) << msg;
  }
}

// --- spatial loops ---

std::string numbers(const Vector3& x) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", x(0), x(1), x(2));
  return buf;
}

std::string rotationText(const Matrix3& R) {
  std::string s = "[";
  for (int i = 0; i < 3; ++i) s += (i > 0 ? ", " : "") + numbers(R.row(i).transpose());
  return s + "]";
}

// A spatial chain from the base: an arm with a bent elbow, R1 (driven, z),
// R2 (y), R3 (y) and a spherical wrist, four massive links; R2 and the wrist
// dependent, R3 dependent unless `r3_driven`. Its flange (offset from the
// wrist centre, turned) is the cut's frame_a1.
std::string spatialChain(bool r3_driven) {
  return std::string(R"(name: spatial_loop
components:
  - {name: base, type: base}
  - {name: r1, type: revolute, axis: z}
  - {name: l1, type: link, placement: {xyz: [0, 0, 0.3]}, mass: 1.2, com: [0, 0, 0.15], inertia: {ixx: 0.01, iyy: 0.01, izz: 0.002}}
  - {name: r2, type: revolute, axis: y, mode: dependent}
  - {name: l2, type: link, placement: {xyz: [0.4, 0, 0]}, mass: 0.8, com: [0.2, 0.01, 0], inertia: {ixx: 0.001, iyy: 0.011, izz: 0.011}}
  - {name: r3, type: revolute, axis: y)") +
         (r3_driven ? "" : ", mode: dependent") + R"(}
  - {name: l3, type: link, placement: {xyz: [0.05, 0, -0.35]}, mass: 0.5, com: [0.02, 0, -0.17], inertia: {ixx: 0.005, iyy: 0.005, izz: 0.001}}
  - {name: s, type: spherical, mode: dependent}
  - {name: l4, type: link, placement: {xyz: [0.1, 0.05, -0.1], rpy: [0.3, 0.2, 0.1]}, mass: 0.7, com: [0.05, 0.02, -0.05], inertia: {ixx: 0.002, iyy: 0.002, izz: 0.0008}}
)";
}

// The chain's end at q = 0, where the loops are written closed.
Transform spatialChainEnd() {
  std::string text = spatialChain(false) + "connect:\n  - [base, r1, l1, r2, l2, r3, l3, s, l4]\n";
  for (size_t at = text.find(", mode: dependent"); at != std::string::npos;
       at = text.find(", mode: dependent"))
    text.erase(at, std::string(", mode: dependent").size());
  const auto open = loadYamlString(text, {}, "spatial_open.yaml");
  const Model& m = open->model();
  Data d(m);
  VectorX q = VectorX::Zero(m.nq);
  q(m.nq - 1) = 1.0;  // the spherical joint's quaternion w
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  return d.oMf[m.frameId("l4")];
}

std::string anchorText(const Transform& end) {
  return "  - {name: anchor, type: fixed, placement: {xyz: " + numbers(end.p) +
         ", rotation: " + rotationText(end.R) + "}}\n";
}

// The cut `kind` between l4's end and the anchor (the chain's end at q = 0).
std::string spatialCutModel(const char* kind, bool r3_driven) {
  return spatialChain(r3_driven) + anchorText(spatialChainEnd()) +
         "  - {name: cut, type: cut_joint, kind: " + kind +
         "}\nconnect:\n  - [base, r1, l1, r2, l2, r3, l3, s, l4, cut.frame_a1]\n  - [base, "
         "anchor, cut.frame_a2]\n";
}

// The same loop as a rigid cut behind dependent revolute joints on massless
// links at the anchor: about z (a revolute cut), or about y then x (the
// universal cut's cross: x_a stays perpendicular to the anchor's y).
std::string spatialRigidEquivalent(bool universal) {
  std::string s = spatialChain(universal) + anchorText(spatialChainEnd());
  std::string chain = "[base, anchor";
  if (universal) {
    s += "  - {name: cross_y, type: revolute, axis: y, mode: dependent}\n"
         "  - {name: cross, type: link}\n"
         "  - {name: cross_x, type: revolute, axis: x, mode: dependent}\n"
         "  - {name: cross_out, type: link}\n";
    chain += ", cross_y, cross, cross_x, cross_out";
  } else {
    s += "  - {name: hinge, type: revolute, axis: z, mode: dependent}\n"
         "  - {name: hinge_out, type: link}\n";
    chain += ", hinge, hinge_out";
  }
  return s +
         "  - {name: cut, type: cut_joint, kind: rigid}\nconnect:\n  - [base, r1, l1, r2, l2, "
         "r3, l3, s, l4, cut.frame_a1]\n  - " +
         chain + ", cut.frame_a2]\n";
}

void expectSameSpatialLoop(const Model& cut, const Model& rigid, int turn_rows) {
  ASSERT_EQ(cut.nv, rigid.nv);
  Data dc(cut), dr(rigid);
  const int fc = cut.frameId("l4"), fr = rigid.frameId("l4");
  const int a1 = cut.frameId("cut.frame_a1"), a2 = cut.frameId("cut.frame_a2");
  std::mt19937_64 rng(7);
  for (int k = 0; k < 8; ++k) {
    // Within the loop's range. Revolute cut: the wrist centre stays on a
    // small circle about the cut's axis, which the arm's plane (turned by r1)
    // meets only for r1 in about (-0.15, 0.25) rad. Universal cut: on a
    // sphere about the cut's point, which the arm reaches for r3 <= 0 (its
    // assembly is on the edge) and r1 from 0 to 0.05 there.
    VectorX q = 0.1 * test::randomVector(rng, cut.nq);
    if (cut.nq == 2) {
      const VectorX u = test::randomVector(rng, 2);
      q << 0.025 + 0.025 * u(0), -0.03 + 0.02 * u(1);
    }
    const VectorX v = test::randomVector(rng, cut.nv), a = 3.0 * test::randomVector(rng, cut.nv);
    forwardKinematics(cut, dc, q);
    updateFramePlacements(cut, dc);
    forwardKinematics(rigid, dr, q);
    updateFramePlacements(rigid, dr);
    // The cut holds: origins together, and its own orientation condition.
    const Transform& ta = dc.oMf[a1];
    const Transform& tb = dc.oMf[a2];
    EXPECT_LT((ta.p - tb.p).norm(), 1e-10);
    if (turn_rows == 2)
      EXPECT_LT((ta.R.col(2) - tb.R.col(2)).norm(), 1e-10);
    else
      EXPECT_LT(std::abs(ta.R.col(0).dot(tb.R.col(1))), 1e-10);
    EXPECT_LT((dc.oMf[fc].p - dr.oMf[fr].p).norm(), 1e-10);
    EXPECT_LT((dc.oMf[fc].R - dr.oMf[fr].R).norm(), 1e-10);
    EXPECT_LT(
        test::maxAbsDiff(computeFrameJacobian(cut, dc, q, fc, ReferenceFrame::WorldAligned),
                         computeFrameJacobian(rigid, dr, q, fr, ReferenceFrame::WorldAligned)),
        1e-9);
    const VectorX tau = rnea(rigid, dr, q, v, a);
    EXPECT_LT(test::maxAbsDiff(rnea(cut, dc, q, v, a), tau), 1e-9 * (1.0 + tau.norm()));
    EXPECT_LT(test::maxAbsDiff(crba(cut, dc, q), crba(rigid, dr, q)), 1e-10);
    // The wrench: the same force; the rigid cut's moment has no component
    // about the free axes, and the cut's turn rows are its components along
    // the axes they are rows of (x_a, y_a; or x_a x y_b).
    const VectorX fc_all = constraintForces(cut, dc, q, v, a);
    const VectorX fr_all = constraintForces(rigid, dr, q, v, a);
    const double scale = 1.0 + fr_all.norm();
    EXPECT_LT((fc_all.head<3>() - fr_all.head<3>()).norm(), 1e-9 * scale);
    const Vector3 moment = fr_all.segment<3>(3);
    forwardKinematics(cut, dc, q);
    updateFramePlacements(cut, dc);
    const Matrix3 Ra = dc.oMf[a1].R, Rb = dc.oMf[a2].R;
    if (turn_rows == 2) {
      EXPECT_NEAR(moment.dot(Ra.col(2)), 0.0, 1e-9 * scale);
      EXPECT_NEAR(fc_all(3), moment.dot(Ra.col(0)), 1e-9 * scale);
      EXPECT_NEAR(fc_all(4), moment.dot(Ra.col(1)), 1e-9 * scale);
    } else {
      const Vector3 n = Ra.col(0).cross(Rb.col(1));
      EXPECT_NEAR(moment.dot(Ra.col(0)), 0.0, 1e-9 * scale);
      EXPECT_NEAR(moment.dot(Rb.col(1)), 0.0, 1e-9 * scale);
      EXPECT_NEAR(fc_all(3) * n.squaredNorm(), moment.dot(n), 1e-9 * scale);
    }
  }
}

TEST(RevoluteCut, EqualsARigidCutBehindAHinge) {
  const auto cut = loadYamlString(spatialCutModel("revolute", false), {}, "spatial_revolute.yaml");
  const auto rigid = loadYamlString(spatialRigidEquivalent(false), {}, "spatial_hinge.yaml");
  EXPECT_EQ(cut->model().closure_rows, 5);
  EXPECT_EQ(cut->model().closure_dofs, 5);
  expectSameSpatialLoop(cut->model(), rigid->model(), 2);
}

TEST(UniversalCut, EqualsARigidCutBehindACross) {
  const auto cut = loadYamlString(spatialCutModel("universal", true), {}, "spatial_universal.yaml");
  const auto rigid = loadYamlString(spatialRigidEquivalent(true), {}, "spatial_cross.yaml");
  EXPECT_EQ(cut->model().closure_rows, 4);
  EXPECT_EQ(cut->model().closure_dofs, 4);
  EXPECT_EQ(cut->model().nv, 2);
  expectSameSpatialLoop(cut->model(), rigid->model(), 1);
}

}  // namespace
