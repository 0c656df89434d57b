// The joint layer (src/joint/) for every JointType, against independent
// oracles: finite differences of the placement give the motion subspace,
// integrate and difference invert each other, S^T f is the power-dual of S,
// and the coordinate counts agree with the family.
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

#include "joint/joint_configuration.hpp"
#include "joint/joint_motion.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

// Every value of the enum, in order. A kind added to JointType must be added
// here too: the static_assert below counts them.
constexpr JointType kAllKinds[] = {
    JointType::Root,      JointType::RevoluteX,  JointType::RevoluteY,  JointType::RevoluteZ,
    JointType::Revolute,  JointType::PrismaticX, JointType::PrismaticY, JointType::PrismaticZ,
    JointType::Prismatic, JointType::Screw,      JointType::FreeFlyer,  JointType::Spherical};
static_assert(static_cast<int>(JointType::Spherical) + 1 == std::size(kAllKinds),
              "a JointType is missing from kAllKinds");

// The axis a kind runs about: the aligned kinds take +-x, +-y, +-z, the others
// any unit vector.
Vector3 axisFor(JointType t, std::mt19937_64& rng) {
  const double sign = std::uniform_int_distribution<int>(0, 1)(rng) != 0 ? 1.0 : -1.0;
  switch (t) {
    case JointType::RevoluteX:
    case JointType::PrismaticX:
      return Vector3::UnitX() * sign;
    case JointType::RevoluteY:
    case JointType::PrismaticY:
      return Vector3::UnitY() * sign;
    case JointType::RevoluteZ:
    case JointType::PrismaticZ:
      return Vector3::UnitZ() * sign;
    case JointType::Revolute:
    case JointType::Prismatic:
    case JointType::Screw:
      return test::randomVector(rng, 3).normalized();
    case JointType::Root:
    case JointType::FreeFlyer:
    case JointType::Spherical:
      return Vector3::Zero();
  }
  return Vector3::Zero();
}

std::vector<double> randomQ(JointType t, std::mt19937_64& rng) {
  std::vector<double> q(static_cast<size_t>(nqOf(t)) + 1, 0.0);
  joint::random(t, -2.0, 2.0, rng, q.data());
  return q;
}

Transform placementAt(JointType t, const Vector3& ax, double pitch, const Transform& P,
                      const double* q) {
  Transform out;
  EXPECT_TRUE(joint::placement(t, ax, pitch, P, q, out)) << toString(t);
  return out;
}

}  // namespace

TEST(JointLayer, CountsFollowTheFamily) {
  for (JointType t : kAllKinds) {
    EXPECT_EQ(nqOf(t), nqOf(family(t))) << toString(t);
    EXPECT_EQ(nvOf(t), nvOf(family(t))) << toString(t);
    EXPECT_LE(nvOf(t), kMaxJointNv);
    EXPECT_LE(nvOf(t), nqOf(t)) << toString(t);
    EXPECT_EQ(isScalar(t), nqOf(t) == 1 && nvOf(t) == 1) << toString(t);
    EXPECT_STRNE(toString(t), "?");
    EXPECT_STRNE(toString(family(t)), "?");
  }
  EXPECT_EQ(nqOf(JointType::FreeFlyer), 7);
  EXPECT_EQ(nvOf(JointType::FreeFlyer), 6);
  EXPECT_EQ(nqOf(JointType::Spherical), 4);
  EXPECT_EQ(nvOf(JointType::Spherical), 3);
  EXPECT_FALSE(isScalar(JointType::Spherical));
  EXPECT_STREQ(toString(JointType::Spherical), "spherical");
  EXPECT_EQ(nvOf(JointType::Root), 0);
}

// d/dt (P X_J(q(t))) = (P X_J) [S qdot]: the body twist from a finite
// difference of the placement along integrate() equals velocity(qdot), and
// velocity is the subspace columns combined.
TEST(JointLayer, SubspaceIsTheDerivativeOfThePlacement) {
  std::mt19937_64 rng(21);
  const double h = 1e-6;
  for (JointType t : kAllKinds) {
    for (int trial = 0; trial < 20; ++trial) {
      const Vector3 ax = axisFor(t, rng);
      const double pitch = t == JointType::Screw ? test::randomVector(rng, 1)(0) : 0.0;
      const Transform P = test::randomTransform(rng);
      const std::vector<double> q = randomQ(t, rng);
      const VectorX qd = test::randomVector(rng, nvOf(t));
      std::vector<double> qp(q.size()), qm(q.size());
      joint::integrate(t, q.data(), qd.data(), h, qp.data());
      joint::integrate(t, q.data(), qd.data(), -h, qm.data());
      const Transform T0 = placementAt(t, ax, pitch, P, q.data());
      const Transform Tp = placementAt(t, ax, pitch, P, qp.data());
      const Transform Tm = placementAt(t, ax, pitch, P, qm.data());
      // Body twist of the child in its own axes, by central differences.
      const Vector6 fd =
          (logSE3(T0.inverseTimes(Tp)).vector() - logSE3(T0.inverseTimes(Tm)).vector()) / (2 * h);
      const Motion v = joint::velocity(t, ax, pitch, qd.data());
      EXPECT_LT((fd - v.vector()).norm(), 1e-6) << toString(t) << " trial " << trial;
      Vector6 combined = Vector6::Zero();
      for (int k = 0; k < nvOf(t); ++k)
        combined += joint::subspaceColumn(t, ax, pitch, k).vector() * qd(k);
      EXPECT_LT((combined - v.vector()).norm(), 1e-14) << toString(t);
      const joint::SubspaceMatrix S = joint::subspace(t, ax, pitch);
      ASSERT_EQ(S.cols(), nvOf(t));
      if (nvOf(t) > 0) {
        EXPECT_LT((S * qd - v.vector()).norm(), 1e-14) << toString(t);
      }
    }
  }
}

// Power: f . (S qdot) = (S^T f) . qdot for any wrench f.
TEST(JointLayer, ForceProjectionIsTheTransposeOfTheSubspace) {
  std::mt19937_64 rng(22);
  for (JointType t : kAllKinds) {
    const Vector3 ax = axisFor(t, rng);
    const double pitch = 0.37;
    const Force f = Force::FromVector(test::randomVector(rng, 6));
    const VectorX qd = test::randomVector(rng, nvOf(t));
    VectorX tau = VectorX::Zero(nvOf(t));
    joint::projectForce(t, ax, pitch, f, tau.data());
    const double power = f.vector().dot(joint::velocity(t, ax, pitch, qd.data()).vector());
    EXPECT_NEAR(power, tau.dot(qd), 1e-13) << toString(t);
  }
}

TEST(JointLayer, IntegrateAndDifferenceInvertEachOther) {
  std::mt19937_64 rng(23);
  for (JointType t : kAllKinds) {
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<double> q0 = randomQ(t, rng);
      const VectorX v = test::randomVector(rng, nvOf(t));
      std::vector<double> q1(q0.size());
      joint::integrate(t, q0.data(), v.data(), 1.0, q1.data());
      VectorX back = VectorX::Zero(nvOf(t));
      joint::difference(t, q0.data(), q1.data(), back.data());
      EXPECT_LT((back - v).norm(), 1e-10) << toString(t);
      // The same motion in placement terms.
      const Vector3 ax = axisFor(t, rng);
      std::vector<double> q2(q0.size());
      joint::integrate(t, q0.data(), back.data(), 1.0, q2.data());
      const Transform T1 = placementAt(t, ax, 0.2, Transform::Identity(), q1.data());
      const Transform T2 = placementAt(t, ax, 0.2, Transform::Identity(), q2.data());
      EXPECT_LT((T1.R - T2.R).norm() + (T1.p - T2.p).norm(), 1e-10) << toString(t);
    }
  }
}

TEST(JointLayer, NeutralIsTheJointFrameAndRandomStaysWithinLimits) {
  std::mt19937_64 rng(24);
  for (JointType t : kAllKinds) {
    std::vector<double> q(static_cast<size_t>(nqOf(t)) + 1, 5.0);
    joint::neutral(t, q.data());
    const Transform P = test::randomTransform(rng);
    const Transform T = placementAt(t, axisFor(t, rng), 0.3, P, q.data());
    EXPECT_LT((T.R - P.R).norm() + (T.p - P.p).norm(), 1e-15) << toString(t);
    if (!isScalar(t)) continue;
    for (int trial = 0; trial < 200; ++trial) {
      joint::random(t, -0.25, 0.5, rng, q.data());
      EXPECT_GE(q[0], -0.25);
      EXPECT_LE(q[0], 0.5);
      constexpr double inf = std::numeric_limits<double>::infinity();
      joint::random(t, -inf, inf, rng, q.data());
      EXPECT_LE(std::abs(q[0]), isPrismatic(t) ? 1.0 : M_PI) << toString(t);
    }
  }
}

TEST(JointLayer, FreeFlyerRefusesANonUnitQuaternion) {
  const double q[7] = {0, 0, 0, 0.1, 0.0, 0.0, 0.5};
  Transform out;
  EXPECT_FALSE(
      joint::placement(JointType::FreeFlyer, Vector3::Zero(), 0.0, Transform::Identity(), q, out));
}

TEST(JointLayer, SphericalRefusesANonUnitQuaternion) {
  const double q[4] = {0.1, 0.0, 0.0, 0.5};
  Transform out;
  EXPECT_FALSE(
      joint::placement(JointType::Spherical, Vector3::Zero(), 0.0, Transform::Identity(), q, out));
}

// The spherical joint against closed forms: the quaternion is the rotation of
// the child in the joint frame (x y z w), the origin does not move, S = [0; I3]
// (rates are the angular velocity in child axes), S^T f is the torque.
TEST(JointLayer, SphericalPlacementSubspaceAndForceInClosedForm) {
  std::mt19937_64 rng(25);
  for (int trial = 0; trial < 20; ++trial) {
    const Transform P = test::randomTransform(rng);
    const Eigen::Quaterniond quat(test::randomTransform(rng).R);
    const double q[4] = {quat.x(), quat.y(), quat.z(), quat.w()};
    const Transform T = placementAt(JointType::Spherical, Vector3::Zero(), 0.0, P, q);
    EXPECT_LT((T.R - P.R * quat.toRotationMatrix()).norm(), 1e-14);
    EXPECT_EQ(T.p, P.p);
    const joint::SubspaceMatrix S = joint::subspace(JointType::Spherical, Vector3::Zero(), 0.0);
    Eigen::Matrix<double, 6, 3> expected = Eigen::Matrix<double, 6, 3>::Zero();
    expected.bottomRows<3>().setIdentity();
    EXPECT_EQ(S, expected);
    const Force f = Force::FromVector(test::randomVector(rng, 6));
    double tau[3];
    joint::projectForce(JointType::Spherical, Vector3::Zero(), 0.0, f, tau);
    EXPECT_EQ(Vector3(tau[0], tau[1], tau[2]), f.n);
  }
}

// integrate turns the child about its own axes: R(q (+) w dt) = R(q) exp(w dt),
// whatever the size of the step, and the result has unit norm even from a
// slightly denormalised q; difference is log(R0^T R1) whichever sign either
// quaternion has.
TEST(JointLayer, SphericalIntegrateIsARotationInChildAxes) {
  std::mt19937_64 rng(26);
  for (int trial = 0; trial < 50; ++trial) {
    double q[4];
    joint::random(JointType::Spherical, 0.0, 0.0, rng, q);
    const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    EXPECT_NEAR(quat.norm(), 1.0, 1e-15);
    const Vector3 w = test::randomVector(rng, 3) * (trial % 5 == 0 ? 1e-9 : 2.0);
    double q1[4];
    joint::integrate(JointType::Spherical, q, w.data(), 0.7, q1);
    const Eigen::Quaterniond quat1(q1[3], q1[0], q1[1], q1[2]);
    EXPECT_NEAR(quat1.norm(), 1.0, 1e-15);
    EXPECT_LT((quat1.toRotationMatrix() - quat.toRotationMatrix() * expSO3(w * 0.7)).norm(), 1e-14);
    const double flipped[4] = {-q1[0], -q1[1], -q1[2], -q1[3]};
    Vector3 back;
    joint::difference(JointType::Spherical, q, flipped, back.data());
    if (w.norm() * 0.7 < M_PI) {
      EXPECT_LT((back - w * 0.7).norm(), 1e-12);
    }
    const double drifted[4] = {q[0] * 1.001, q[1] * 1.001, q[2] * 1.001, q[3] * 1.001};
    joint::integrate(JointType::Spherical, drifted, w.data(), 0.1, q1);
    EXPECT_NEAR(Eigen::Quaterniond(q1[3], q1[0], q1[1], q1[2]).norm(), 1.0, 1e-15);
  }
}
