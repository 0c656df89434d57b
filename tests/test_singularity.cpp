// Singularity analysis (modyn/analysis/singularity.hpp), against references
// that share none of its code:
//  - a planar 2R arm: the closed form of its 2x2 position Jacobian (singular
//    values from its trace and determinant, manipulability l1 l2 |sin q2|) and
//    its singular set q2 = 0, pi with the lost direction along the arm;
//  - the UR5: J against central differences of forward kinematics; the elbow
//    (sin q3 = 0), wrist (sin q5 = 0) and shoulder families found on a grid,
//    each located against a geometric condition on the joint axes (from the
//    joint frames' poses), the null motion against the planar geometry of the
//    parallel axes, the shoulder's lost direction against the wrench it
//    cannot resist;
//  - the Delta and the Stewart platform: type II at the edge of the actuated
//    domain, checked by the rank of the Pluecker coordinates of the six lines
//    holding the platform (the Delta's forearm rods, the Stewart platform's
//    legs), from the frames' positions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/expect_error.hpp"
#include "support/test_models.hpp"

namespace modyn {
namespace {

constexpr double kSingPi = std::numbers::pi;

std::unique_ptr<Manipulator> singPlanar2r() {
  return loadYaml(test::sourcePath("tests/data/yaml/planar_2r.yaml"));
}
constexpr double kSingL1 = 0.7, kSingL2 = 0.4;

// Distance of x from the nearest multiple of pi.
double singOffPi(double x) {
  return std::abs(x - kSingPi * std::round(x / kSingPi));
}

TEST(Singularity, Planar2rAgainstClosedForm) {
  const auto robot = singPlanar2r();
  const Model& m = robot->model();
  SingularityAnalyzer an(m, "tip", {TaskSpace::Position});
  EXPECT_EQ(an.columns(), (std::vector<int>{0, 1}));
  EXPECT_EQ(an.genericRank(), 2);
  EXPECT_EQ(an.taskDimension(), 2);  // the x-y plane
  EXPECT_TRUE(an.signedSerialDistance());
  std::mt19937_64 rng(7);
  int sign_product = 0;
  for (int t = 0; t < 50; ++t) {
    const VectorX q = randomConfiguration(m, rng);
    const double s1 = std::sin(q(0)), c1 = std::cos(q(0));
    const double s12 = std::sin(q(0) + q(1)), c12 = std::cos(q(0) + q(1));
    const double a = -kSingL1 * s1 - kSingL2 * s12, b = -kSingL2 * s12,
                 c = kSingL1 * c1 + kSingL2 * c12, d = kSingL2 * c12;
    // sigma^2 are the roots of x^2 - T x + D^2 (T = |J|_F^2, D = det J).
    const double T = a * a + b * b + c * c + d * d, D = a * d - b * c;
    const double root = std::sqrt(std::max(0.0, T * T - 4 * D * D));
    const double sig1 = std::sqrt(0.5 * (T + root)),
                 sig2 = std::sqrt(std::max(0.0, 0.5 * (T - root)));
    EXPECT_NEAR(D, kSingL1 * kSingL2 * std::sin(q(1)), 1e-12);
    SingularityMeasures out;
    ASSERT_TRUE(an.measure(q, out));
    EXPECT_EQ(out.count, 2);
    EXPECT_NEAR(out.sigma(0), sig1, 1e-12);
    EXPECT_NEAR(out.sigma(1), sig2, 1e-9);
    EXPECT_NEAR(out.manipulability, kSingL1 * kSingL2 * std::abs(std::sin(q(1))), 1e-12);
    EXPECT_NEAR(std::abs(out.serial_distance), sig2 / sig1, 1e-9);
    EXPECT_NEAR(out.condition, sig1 / sig2, 1e-6 * sig1 / sig2);
    EXPECT_NEAR(out.parallel_distance, 1.0, 0.0);
    // The sign follows det J = l1 l2 sin q2, with one fixed sign of the basis.
    const int s = (out.serial_distance > 0) == (std::sin(q(1)) > 0) ? 1 : -1;
    if (sign_product == 0) sign_product = s;
    EXPECT_EQ(s, sign_product);
    EXPECT_NEAR(an.data().oMf[m.frameId("tip")].p.x(), kSingL1 * c1 + kSingL2 * c12, 1e-12);
  }
}

TEST(Singularity, Planar2rLostDirectionAndNullMotion) {
  const auto robot = singPlanar2r();
  const Model& m = robot->model();
  SingularityAnalyzer an(m, "tip", {TaskSpace::Position});
  for (const double q2 : {0.0, kSingPi}) {
    const double q1 = 0.6;
    VectorX q(2);
    q << q1, q2;
    const SingularityReport r = an.analyze(q);
    EXPECT_EQ(r.type, SingularityType::Serial);
    EXPECT_LT(std::abs(r.serial_distance), 1e-12);
    EXPECT_EQ(r.manipulability, r.sigma(0) * r.sigma(1));
    EXPECT_TRUE(std::isinf(r.condition));
    ASSERT_EQ(r.lost_directions.size(), 1u);
    ASSERT_EQ(r.null_motions.size(), 1u);
    // Radial: along the arm, (cos q1, sin q1) in the plane.
    Vector6 radial = Vector6::Zero();
    radial.head<3>() << std::cos(q1), std::sin(q1), 0.0;
    EXPECT_NEAR(std::abs(r.lost_directions[0].dot(radial)), 1.0, 1e-12);
    // The end point stays: l2 w1 + (l1 +- l2) ... from the two columns along the tangent.
    Eigen::Vector2d n(kSingL2, q2 == 0.0 ? -(kSingL1 + kSingL2) : kSingL1 - kSingL2);
    n.normalize();
    EXPECT_NEAR(std::abs(r.null_motions[0].dot(n)), 1.0, 1e-12);
  }
  VectorX q(2);
  q << 0.3, 1.0;
  const SingularityReport r = an.analyze(q);
  EXPECT_EQ(r.type, SingularityType::None);
  EXPECT_TRUE(r.lost_directions.empty());
  EXPECT_TRUE(r.null_motions.empty());
}

TEST(Singularity, Planar2rFoundOnGrid) {
  const auto robot = singPlanar2r();
  const Model& m = robot->model();
  SingularityAnalyzer an(m, "tip", {TaskSpace::Position});
  VectorX q0(2);
  q0 << 0.4, 0.0;
  // q2 over [-3.5, 3.3] in 14 points: 0 and pi lie between grid points.
  VectorX lo(1), hi(1);
  lo << -3.5;
  hi << 3.3;
  const auto pts = findSingularitiesOnGrid(an, q0, {1}, lo, hi, {14});
  ASSERT_EQ(pts.size(), 3u);
  const double expected[] = {-kSingPi, 0.0, kSingPi};
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(pts[k].type, SingularityType::Serial);
    EXPECT_NEAR(pts[k].q(1), expected[k], 1e-9);
    EXPECT_EQ(pts[k].q(0), 0.4);
    EXPECT_LT(std::abs(pts[k].distance), 1e-9);
    EXPECT_EQ(pts[k].report.lost_directions.size(), 1u);
  }
  // Two joints: every point found is on q2 = 0 or +-pi, and each grid line
  // along q2 (7 of them) crosses all three.
  VectorX lo2(2), hi2(2);
  lo2 << -3.0, -3.5;
  hi2 << 3.0, 3.3;
  const auto pts2 = findSingularitiesOnGrid(an, q0, {0, 1}, lo2, hi2, {7, 14});
  EXPECT_EQ(pts2.size(), 21u);
  for (const SingularPoint& p : pts2) EXPECT_LT(singOffPi(p.q(1)), 1e-9) << p.q.transpose();
}

// --- UR5 -----------------------------------------------------------------

struct SingAxis {
  Vector3 point, dir;  // a point on the joint axis and its unit direction (world)
};
// Joint k's axis (0-based, q order) at q, from the joint frames' poses.
SingAxis singJointAxis(const Model& m, Data& d, const VectorX& q, int k) {
  forwardKinematics(m, d, q);
  const int b = m.jointId(m.jointNamesInOrder()[static_cast<size_t>(k)]);
  return {d.oMi[b].p, (d.oMi[b].R * m.axis[b]).normalized()};
}

// Central differences of the frame's forward kinematics: [dp; dtheta] per q_k.
Matrix6X singFdJacobian(const Model& m, Data& d, const VectorX& q, int frame, double h = 1e-6) {
  Matrix6X J(6, m.nv);
  for (int k = 0; k < m.nv; ++k) {
    VectorX qp = q, qm = q;
    qp(k) += h;
    qm(k) -= h;
    const Transform tp = framePlacement(m, d, qp, frame);
    const Transform tm = framePlacement(m, d, qm, frame);
    J.col(k) << (tp.p - tm.p) / (2 * h), logSO3(tp.R * tm.R.transpose()) / (2 * h);
  }
  return J;
}

// The shoulder condition: the point where axes 5 and 6 meet lies in the
// plane spanned by axes 1 and 2 (signed distance, m).
Vector3 singWristPoint(const Model& m, Data& d, const VectorX& q) {
  const SingAxis a5 = singJointAxis(m, d, q, 4), a6 = singJointAxis(m, d, q, 5);
  // Closest points of the two lines.
  const Vector3 w = a5.point - a6.point;
  const double b = a5.dir.dot(a6.dir), dd = a5.dir.dot(w), e = a6.dir.dot(w);
  const double s = (b * e - dd) / (1 - b * b), t = (e - b * dd) / (1 - b * b);
  const Vector3 p5 = a5.point + s * a5.dir, p6 = a6.point + t * a6.dir;
  EXPECT_LT((p5 - p6).norm(), 1e-9);  // axes 5 and 6 intersect
  return p5;
}
double singShoulder(const Model& m, Data& d, const VectorX& q) {
  const SingAxis a1 = singJointAxis(m, d, q, 0), a2 = singJointAxis(m, d, q, 1);
  const Vector3 p = singWristPoint(m, d, q);
  return a1.dir.cross(a2.dir).normalized().dot(p - a1.point);
}

// The null motion of parallel revolute joints `joints` (all along one
// direction): zero net rotation and zero net velocity of the plane's origin,
// sum w_i = 0 and sum w_i (c_i x dir) = 0, from the axes' positions c_i.
VectorX singParallelNullMotion(const Model& m, Data& d, const VectorX& q,
                               const std::vector<int>& joints) {
  MatrixX A(4, static_cast<Eigen::Index>(joints.size()));
  const Vector3 dir = singJointAxis(m, d, q, joints[0]).dir;
  for (size_t i = 0; i < joints.size(); ++i) {
    const SingAxis a = singJointAxis(m, d, q, joints[i]);
    EXPECT_NEAR(std::abs(a.dir.dot(dir)), 1.0, 1e-9);
    A(0, static_cast<Eigen::Index>(i)) = a.dir.dot(dir);  // +-1: the axes' sense
    A.block<3, 1>(1, static_cast<Eigen::Index>(i)) = a.dir.dot(dir) * a.point.cross(dir);
  }
  const Eigen::JacobiSVD<MatrixX> svd(A, Eigen::ComputeFullV);
  EXPECT_LT(svd.singularValues()(svd.singularValues().size() - 1), 1e-9);
  VectorX n = VectorX::Zero(m.nv);
  for (size_t i = 0; i < joints.size(); ++i)
    n(joints[i]) = svd.matrixV()(static_cast<Eigen::Index>(i), A.cols() - 1);
  return n.normalized();
}

// At a serial singular point: the lost direction and the null motion are
// those of the finite-difference Jacobian (task rows, L = 1).
void singCheckAgainstFd(const Model& m, Data& d, const SingularPoint& p, int frame) {
  const Matrix6X J = singFdJacobian(m, d, p.q, frame);
  ASSERT_EQ(p.report.lost_directions.size(), 1u);
  ASSERT_EQ(p.report.null_motions.size(), 1u);
  EXPECT_LT((p.report.lost_directions[0].transpose() * J).norm(), 1e-6);
  EXPECT_LT((J * p.report.null_motions[0]).norm(), 1e-6);
}

class SingularityUr5 : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = loadUrdf(test::sharedPath("robots/ur5.urdf"));
    frame_ = robot_->model().frameId("tool0");
  }
  const Model& model() const { return robot_->model(); }
  std::unique_ptr<Manipulator> robot_;
  int frame_ = 0;
};

TEST_F(SingularityUr5, JacobianAgainstFiniteDifferences) {
  const Model& m = model();
  Data d(m);
  SingularityAnalyzer an(m, frame_, {TaskSpace::Full, 0.5});
  EXPECT_EQ(an.columns().size(), 6u);
  EXPECT_EQ(an.genericRank(), 6);
  EXPECT_TRUE(an.signedSerialDistance());
  std::mt19937_64 rng(3);
  for (int t = 0; t < 20; ++t) {
    const VectorX q = randomConfiguration(m, rng);
    Matrix6X J = singFdJacobian(m, d, q, frame_);
    J.bottomRows(3) *= 0.5;
    const Eigen::JacobiSVD<MatrixX> svd(J);
    SingularityMeasures out;
    ASSERT_TRUE(an.measure(q, out));
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(out.sigma(k), svd.singularValues()(k), 1e-7);
    EXPECT_NEAR(out.manipulability, std::abs(J.determinant()), 1e-7);
    // The sign is that of det J up to the basis' fixed orientation.
    EXPECT_NEAR(std::abs(out.serial_distance), svd.singularValues()(5) / svd.singularValues()(0),
                1e-7);
  }
}

TEST_F(SingularityUr5, ThreeFamiliesOnGrid) {
  const Model& m = model();
  Data d(m);
  SingularityAnalyzer an(m, frame_);
  VectorX q0(6);
  q0 << 0.3, -1.1, 1.4, -0.8, 1.1, 0.4;
  // q3 (elbow) and q5 (wrist 2) over a grid that straddles 0 and +-pi; with
  // q2 = -1.1 and q4 = -0.8 the shoulder condition also holds at q3 = -1.041
  // and 2.955. A grid step holding two sign changes (2.955 and pi) sees none:
  // the step (0.1625 rad) is finer than the features.
  VectorX lo(2), hi(2);
  lo << -3.3, -3.3;
  hi << 3.2, 3.2;
  const auto pts = findSingularitiesOnGrid(an, q0, {2, 4}, lo, hi, {41, 41});
  int elbow = 0, wrist = 0, shoulder = 0;
  for (const SingularPoint& p : pts) {
    ASSERT_EQ(p.type, SingularityType::Serial) << p.q.transpose();
    singCheckAgainstFd(m, d, p, frame_);
    const VectorX& n = p.report.null_motions[0];
    if (singOffPi(p.q(2)) < 1e-6) {
      ++elbow;
      // Joints 2, 3, 4 fold about their parallel axes; 1, 5, 6 stay.
      const VectorX ref = singParallelNullMotion(m, d, p.q, {1, 2, 3});
      EXPECT_NEAR(std::abs(n.dot(ref)), 1.0, 1e-6) << n.transpose() << " / " << ref.transpose();
      EXPECT_LT(std::abs(n(0)) + std::abs(n(4)) + std::abs(n(5)), 1e-6);
    } else if (singOffPi(p.q(4)) < 1e-6) {
      ++wrist;
      // Axes 2, 3, 4 and 6 are parallel: joints 1 and 5 do not take part.
      const VectorX ref = singParallelNullMotion(m, d, p.q, {1, 2, 3, 5});
      EXPECT_NEAR(std::abs(n.dot(ref)), 1.0, 1e-6) << n.transpose() << " / " << ref.transpose();
      EXPECT_LT(std::abs(n(0)) + std::abs(n(4)), 1e-6);
    } else {
      ++shoulder;
      EXPECT_LT(std::abs(singShoulder(m, d, p.q)), 1e-9) << p.q.transpose();
    }
  }
  // Each of the 41 lines along q3 crosses 0 and +-pi (elbow) and the
  // shoulder condition twice; each along q5 crosses 0 and +-pi (wrist).
  EXPECT_EQ(elbow, 123);
  EXPECT_EQ(wrist, 123);
  EXPECT_EQ(shoulder, 82);
}

TEST_F(SingularityUr5, ShoulderFamilyOnGrid) {
  const Model& m = model();
  Data d(m);
  SingularityAnalyzer an(m, frame_);
  VectorX q0(6);
  q0 << 0.3, 0.0, 1.4, -0.8, 1.1, 0.4;
  VectorX lo(1), hi(1);
  lo << -3.1;
  hi << 3.1;
  const auto pts = findSingularitiesOnGrid(an, q0, {1}, lo, hi, {25});
  ASSERT_GE(pts.size(), 2u);  // the wrist point passes the plane of axes 1 and 2 twice a turn
  for (const SingularPoint& p : pts) {
    ASSERT_EQ(p.type, SingularityType::Serial);
    EXPECT_GT(singOffPi(p.q(2)), 0.1);
    EXPECT_GT(singOffPi(p.q(4)), 0.1);
    singCheckAgainstFd(m, d, p, frame_);
    // Located: the geometric condition's own root, by bisection on it.
    double a = p.q(1) - 1e-3, b = p.q(1) + 1e-3;
    VectorX q = p.q;
    q(1) = a;
    const double fa = singShoulder(m, d, q);
    q(1) = b;
    ASSERT_LT(fa * singShoulder(m, d, q), 0.0);
    for (int it = 0; it < 60; ++it) {
      q(1) = 0.5 * (a + b);
      ((singShoulder(m, d, q) < 0) == (fa < 0) ? a : b) = q(1);
    }
    EXPECT_NEAR(p.q(1), 0.5 * (a + b), 1e-6);
    // Lost: a force along axis 2's direction through the wrist point, which
    // no joint can move along (task [v; w] at the flange: [e; r x e], r
    // from the flange to that point).
    const Vector3 e = singJointAxis(m, d, p.q, 1).dir;
    const Vector3 r = singWristPoint(m, d, p.q) - framePlacement(m, d, p.q, frame_).p;
    Vector6 u;
    u << e, r.cross(e);
    EXPECT_NEAR(std::abs(p.report.lost_directions[0].dot(u.normalized())), 1.0, 1e-6);
  }
}

// --- parallel robots ---------------------------------------------------------

// The last configuration that closes on the straight path from qa to qb
// (bisected to 1e-12 of the way), and the path's direction.
VectorX singClosureEdge(SingularityAnalyzer& an, const VectorX& qa, const VectorX& qb) {
  SingularityMeasures out;
  EXPECT_TRUE(an.measure(qa, out));
  EXPECT_FALSE(an.measure(qb, out));
  double lo = 0, hi = 1;
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (an.measure(qa + mid * (qb - qa), out) ? lo : hi) = mid;
  }
  return qa + lo * (qb - qa);
}

Vector3 singFramePos(const Model& m, const Data& d, const std::string& name) {
  return d.oMf[m.frameId(name)].p;
}

// Smallest over largest singular value.
double singRatio(const MatrixX& A) {
  const Eigen::JacobiSVD<MatrixX> svd(A);
  return svd.singularValues()(svd.singularValues().size() - 1) / svd.singularValues()(0);
}

// Pluecker coordinates [u; a x u] of lines through a_k along b_k - a_k, one per row.
MatrixX singPluecker(const std::vector<Vector3>& a, const std::vector<Vector3>& b) {
  MatrixX P(static_cast<Eigen::Index>(a.size()), 6);
  for (size_t k = 0; k < a.size(); ++k) {
    const Vector3 u = (b[k] - a[k]).normalized();
    P.row(static_cast<Eigen::Index>(k)) << u.transpose(), a[k].cross(u).transpose();
  }
  return P;
}

// The Delta's six forearm rods as lines. With the motors locked the elbows
// stay and the platform (a rigid body) keeps its six rods' lengths: it moves
// exactly when their lines are linearly dependent.
MatrixX singDeltaRods(const Model& m, Data& d) {
  updateFramePlacements(m, d);
  std::vector<Vector3> a, b;
  for (int i = 1; i <= 3; ++i)
    for (const char* s : {"a", "b"}) {
      const std::string k = std::to_string(i);
      a.push_back(singFramePos(m, d, "upper_arm" + k + ".elbow_" + s));
      b.push_back(singFramePos(m, d, "platform.joint" + k + s));
    }
  return singPluecker(a, b);
}

TEST(Singularity, DeltaTypeTwoAtTheEdgeOfItsDomain) {
  const auto robot = loadYaml(test::sourcePath("models/delta.yaml"));
  const Model& m = robot->model();
  SingularityAnalyzer an(m, "platform");
  EXPECT_EQ(an.columns().size(), 3u);
  EXPECT_EQ(an.genericRank(), 3);  // the platform translates
  // Home and the assembly pose: nothing singular.
  for (const double q : {0.0, 0.3}) {
    const SingularityReport r = an.analyze(VectorX::Constant(3, q));
    // The parallelograms hold the platform's turns through 0.08 m levers
    // over 0.8 m rods: K_dep's rotation columns are small, its distance too.
    EXPECT_EQ(r.type, SingularityType::None);
    EXPECT_GT(std::abs(r.parallel_distance), 0.01);
    EXPECT_GT(std::abs(r.serial_distance), 0.05);
    Data d(m);
    forwardKinematics(m, d, VectorX::Constant(3, q));
    EXPECT_GT(singRatio(singDeltaRods(m, d)), 0.01);
  }
  // Motor 1 up and the others down until the loops stop closing.
  const VectorX qa = VectorX::Constant(3, 0.3);
  VectorX qb(3);
  qb << -2.5, 1.5, 1.5;
  const VectorX edge = singClosureEdge(an, qa, qb);
  SingularityMeasures near, nearer;
  ASSERT_TRUE(an.measure(edge - 1e-4 * (qb - qa), near));
  ASSERT_TRUE(an.measure(edge, nearer));
  EXPECT_LT(std::abs(nearer.parallel_distance), 1e-4);
  EXPECT_LT(std::abs(nearer.parallel_distance), 0.1 * std::abs(near.parallel_distance));
  Data d(m);
  forwardKinematics(m, d, edge);
  EXPECT_LT(singRatio(singDeltaRods(m, d)), 1e-4);
  // The path search finds it, as a type II.
  std::vector<VectorX> path;
  for (int k = 0; k <= 20; ++k) path.push_back(qa + (k / 20.0) * (qb - qa));
  const auto pts = findSingularitiesAlongPath(an, path);
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0].type, SingularityType::Parallel);
  EXPECT_LT((pts[0].q - edge).norm(), 1e-8);
  EXPECT_LT(std::abs(pts[0].distance), 1e-4);
  // Analyzed there: the gained motion is a rate of the dependent coordinates
  // that K_dep (normalised) maps to ~0.
  EXPECT_THROW(an.analyze(qb), ClosureError);
}

// The Stewart platform's six leg lines: with the legs locked the platform
// moves exactly when they are linearly dependent.
MatrixX singStewartPluecker(const Model& m, Data& d) {
  updateFramePlacements(m, d);
  std::vector<Vector3> a, b;
  for (int k = 1; k <= 6; ++k) {
    const std::string leg = "leg" + std::to_string(k);
    a.push_back(singFramePos(m, d, leg + ".frame_a1"));
    b.push_back(singFramePos(m, d, leg + ".frame_a2"));
  }
  return singPluecker(a, b);
}

TEST(Singularity, StewartTypeTwoWhereTheLegLinesAreDependent) {
  const auto robot = loadYaml(test::sourcePath("models/stewart.yaml"));
  const Model& m = robot->model();
  SingularityAnalyzer an(m, "platform");
  EXPECT_EQ(an.columns().size(), 6u);
  EXPECT_EQ(an.genericRank(), 6);
  const VectorX home = m.assembly_q_tree.head(m.nq);  // the assembly: every leg 0.8587 m
  const SingularityReport r = an.analyze(home);
  EXPECT_EQ(r.type, SingularityType::None);
  EXPECT_GT(std::abs(r.parallel_distance), 1e-3);
  Data d(m);
  forwardKinematics(m, d, home);
  const double home_ratio = singRatio(singStewartPluecker(m, d));
  EXPECT_GT(home_ratio, 0.05);
  // Toward the leg lengths of the platform turned about the vertical (and
  // half as far again): the straight path leaves the actuated domain at a type II.
  updateFramePlacements(m, d);
  const Transform oMp = d.oMf[m.frameId("platform")];
  VectorX target(6);
  const double turn = 1.7;
  const Matrix3 Rz = Eigen::AngleAxisd(turn, Vector3::UnitZ()).toRotationMatrix();
  for (int k = 1; k <= 6; ++k) {
    const std::string leg = "leg" + std::to_string(k);
    const Vector3 a = singFramePos(m, d, leg + ".frame_a1");
    const Vector3 b_local = oMp.actInv(singFramePos(m, d, leg + ".frame_a2"));
    target(k - 1) = (oMp.p + Rz * oMp.R * b_local - a).norm();
  }
  const VectorX far = home + 1.5 * (target - home);
  const VectorX edge = singClosureEdge(an, home, far);
  SingularityMeasures near, nearer;
  ASSERT_TRUE(an.measure(edge - 1e-4 * (far - home), near));
  ASSERT_TRUE(an.measure(edge, nearer));
  EXPECT_LT(std::abs(nearer.parallel_distance), 1e-4);
  EXPECT_LT(std::abs(nearer.parallel_distance), 0.1 * std::abs(near.parallel_distance));
  forwardKinematics(m, d, edge);
  EXPECT_LT(singRatio(singStewartPluecker(m, d)), 1e-4);
  std::vector<VectorX> path;
  for (int k = 0; k <= 15; ++k) path.push_back(home + (k / 15.0) * (far - home));
  const auto pts = findSingularitiesAlongPath(an, path);
  ASSERT_GE(pts.size(), 1u);
  EXPECT_EQ(pts[0].type, SingularityType::Parallel);
  EXPECT_LT((pts[0].q - edge).norm(), 1e-8);
}

// --- allocation and errors -----------------------------------------------------

TEST(Singularity, MeasureDoesNotAllocate) {
  if (!test::countsMalloc()) GTEST_SKIP() << "malloc is not counted in this build";
  const auto ur5 = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const auto panda = loadUrdf(test::sharedPath("robots/panda.urdf"));  // 7 columns: the QR path
  const auto delta = loadYaml(test::sourcePath("models/delta.yaml"));
  const auto stewart = loadYaml(test::sourcePath("models/stewart.yaml"));
  struct Case {
    const Model& m;
    std::string frame;
  };
  for (const Case& c : {Case{ur5->model(), "tool0"}, Case{panda->model(), "panda_link8"},
                        Case{delta->model(), "platform"}, Case{stewart->model(), "platform"}}) {
    SingularityAnalyzer an(c.m, c.frame);
    const VectorX q0 =
        c.m.loops.empty() ? neutralConfiguration(c.m) : VectorX(c.m.assembly_q_tree.head(c.m.nq));
    VectorX q1 = q0;
    q1(0) += 0.01;
    SingularityMeasures out;
    ASSERT_TRUE(an.measure(q0, out));
    bool ok = true;
    const std::size_t n = test::allocationsDuring([&] {
      for (int k = 0; k < 10; ++k) ok = an.measure(k % 2 ? q1 : q0, out) && ok;
    });
    EXPECT_TRUE(ok);
    EXPECT_EQ(n, 0u) << c.frame << " of " << c.m.name;
  }
}

TEST(Singularity, PandaSevenColumnsAgainstFiniteDifferences) {
  const auto robot = loadUrdf(test::sharedPath("robots/panda.urdf"));
  const Model& m = robot->model();
  const int f = m.frameId("panda_link8");
  SingularityAnalyzer an(m, f);
  ASSERT_EQ(an.columns().size(), 7u);
  EXPECT_EQ(an.genericRank(), 6);
  EXPECT_FALSE(an.signedSerialDistance());
  Data d(m);
  std::mt19937_64 rng(11);
  for (int t = 0; t < 10; ++t) {
    const VectorX q = randomConfiguration(m, rng);
    const Matrix6X J = singFdJacobian(m, d, q, f);
    const Eigen::JacobiSVD<MatrixX> svd(J.leftCols(7));
    SingularityMeasures out;
    ASSERT_TRUE(an.measure(q, out));
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(out.sigma(k), svd.singularValues()(k), 1e-7);
    EXPECT_GT(out.serial_distance, 0.0);
  }
}

TEST(Singularity, BadInput) {
  const auto robot = singPlanar2r();
  const Model& m = robot->model();
  EXPECT_ERROR(SingularityAnalyzer(m, "nowhere"), ArgumentError, "nowhere");
  EXPECT_ERROR(SingularityAnalyzer(m, "base"), ArgumentError, "no independent joint moves it");
  EXPECT_ERROR(SingularityAnalyzer(m, 99), ArgumentError, "out of range");
  EXPECT_ERROR(SingularityAnalyzer(m, "tip", {TaskSpace::Full, -1.0}), ArgumentError,
               "length_scale");
  EXPECT_ERROR(SingularityAnalyzer(m, "tip", {TaskSpace::Full, 1.0, 0.0}), ArgumentError,
               "tolerance");
  SingularityAnalyzer an(m, "tip");
  SingularityMeasures out;
  EXPECT_ERROR(an.measure(VectorX::Zero(3), out), ArgumentError, "takes 2");
  EXPECT_ERROR(an.analyze(VectorX::Constant(2, std::nan(""))), ArgumentError, "finite");
  VectorX lo(1), hi(1);
  lo << 0.0;
  hi << 1.0;
  EXPECT_ERROR(findSingularitiesOnGrid(an, VectorX::Zero(2), {5}, lo, hi, {3}), ArgumentError,
               "one-coordinate");
  EXPECT_ERROR(findSingularitiesOnGrid(an, VectorX::Zero(2), {0}, lo, hi, {1}), ArgumentError,
               "at least 2");
  EXPECT_ERROR(findSingularitiesOnGrid(an, VectorX::Zero(2), {0}, hi, lo, {3}), ArgumentError,
               "lower < upper");
  EXPECT_ERROR(findSingularitiesAlongPath(an, {VectorX::Zero(2), VectorX::Zero(4)}), ArgumentError,
               "configuration 1");
  // The tip of a 2R arm turns about z only: it has no orientation rows but wz.
  SingularityAnalyzer orient(m, "tip", {TaskSpace::Orientation});
  EXPECT_EQ(orient.genericRank(), 1);
  EXPECT_EQ(orient.taskDimension(), 1);
  EXPECT_FALSE(orient.signedSerialDistance());  // 1 direction, 2 columns
  const SingularityReport r = orient.analyze(VectorX::Zero(2));
  EXPECT_EQ(r.type, SingularityType::None);
  EXPECT_NEAR(r.sigma(0), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(r.condition, 1.0);
}

}  // namespace
}  // namespace modyn
