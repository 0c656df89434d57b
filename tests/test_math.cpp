// Spatial math: exp/log round trips (including near 0 and near pi), agreement
// with Eigen's AngleAxis, transform and spatial-vector identities.
#include <gtest/gtest.h>

#include <random>

#include "modyn/math/inertia.hpp"
#include "modyn/math/lie.hpp"
#include "support/test_models.hpp"

using namespace modyn;

TEST(Lie, ExpMatchesEigenAngleAxis) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const Vector3 axis = Vector3(n(rng), n(rng), n(rng)).normalized();
    const double angle = 3.0 * n(rng);
    const Matrix3 ref = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    EXPECT_LT((expSO3(axis * angle) - ref).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Lie, LogInvertsExpAtAllAngles) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  const double angles[] = {0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.5, 2.0, M_PI - 1e-3, M_PI - 1e-6,
                           M_PI - 1e-9, M_PI};
  for (double angle : angles) {
    for (int k = 0; k < 100; ++k) {
      const Vector3 axis = Vector3(n(rng), n(rng), n(rng)).normalized();
      const Matrix3 R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      const Vector3 w = logSO3(R);
      EXPECT_LT((expSO3(w) - R).cwiseAbs().maxCoeff(), 1e-14) << "angle " << angle;
      EXPECT_NEAR(w.norm(), angle, 1e-12) << "angle " << angle;
      if (angle < M_PI - 1e-6) {
        EXPECT_LT((w - axis * angle).norm(), 1e-12) << "angle " << angle;
      }
    }
  }
}

TEST(Lie, LogAtExactlyPiGivesTheAxisUpToSign) {
  for (int k = 0; k < 3; ++k) {
    const Vector3 axis = Vector3::Unit(k);
    const Vector3 w = logSO3(Eigen::AngleAxisd(M_PI, axis).toRotationMatrix());
    EXPECT_NEAR(std::abs(w.dot(axis)), M_PI, 1e-15);
  }
}

TEST(Lie, Se3ExpLogRoundTrip) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double scale : {0.0, 1e-10, 1e-5, 0.3, 1.5, 3.1}) {
    for (int k = 0; k < 200; ++k) {
      Vector3 w = Vector3(n(rng), n(rng), n(rng)).normalized() * scale;
      const Motion t(Vector3(n(rng), n(rng), n(rng)), w);
      const Transform T = expSE3(t);
      const Motion back = logSE3(T);
      EXPECT_LT((back.vector() - t.vector()).norm(), 1e-10) << "scale " << scale;
      EXPECT_TRUE(expSE3(back).isApprox(T, 1e-12));
    }
  }
}

TEST(Lie, Se3ExpIsTheMatrixExponential) {
  // exp of the 4x4 twist matrix by a long Taylor series as an independent oracle.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Motion t(Vector3(n(rng), n(rng), n(rng)), Vector3(n(rng), n(rng), n(rng)));
    Matrix4 X = Matrix4::Zero();
    X.topLeftCorner<3, 3>() = skew(t.w);
    X.topRightCorner<3, 1>() = t.v;
    Matrix4 term = Matrix4::Identity(), sum = Matrix4::Identity();
    for (int i = 1; i < 60; ++i) {
      term = term * X / i;
      sum += term;
    }
    EXPECT_LT((expSE3(t).matrix() - sum).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(Transform, InverseAndComposition) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 100; ++k) {
    const Transform A = test::randomTransform(rng), B = test::randomTransform(rng);
    EXPECT_TRUE((A * A.inverse()).isApprox(Transform::Identity(), 1e-14));
    EXPECT_LT(((A * B).matrix() - A.matrix() * B.matrix()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_TRUE(A.inverseTimes(B).isApprox(A.inverse() * B, 1e-14));
  }
}

TEST(Transform, RpyRoundTrip) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-3.0, 3.0), p(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const Vector3 rpy(u(rng), p(rng), u(rng));
    const Transform T = Transform::FromXyzRpy(Vector3::Zero(), rpy);
    EXPECT_LT((Transform::FromXyzRpy(Vector3::Zero(), rpyFromRotation(T.R)).R - T.R).cwiseAbs().maxCoeff(), 1e-12);
  }
  // Gimbal lock still reproduces the rotation.
  const Transform G = Transform::FromXyzRpy(Vector3::Zero(), Vector3(0.3, M_PI / 2, -0.4));
  EXPECT_LT((Transform::FromXyzRpy(Vector3::Zero(), rpyFromRotation(G.R)).R - G.R).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Spatial, AdjointMatchesAction) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const Transform T = test::randomTransform(rng);
    const Motion m(Vector3(n(rng), n(rng), n(rng)), Vector3(n(rng), n(rng), n(rng)));
    const Force f(Vector3(n(rng), n(rng), n(rng)), Vector3(n(rng), n(rng), n(rng)));
    EXPECT_LT((adjoint(T) * m.vector() - act(T, m).vector()).norm(), 1e-13);
    EXPECT_LT((actInv(T, act(T, m)).vector() - m.vector()).norm(), 1e-13);
    EXPECT_LT((actInv(T, act(T, f)).vector() - f.vector()).norm(), 1e-13);
    // Power is frame invariant.
    EXPECT_NEAR(dot(act(T, m), act(T, f)), dot(m, f), 1e-12);
    // The force adjoint is the inverse transpose of the motion adjoint.
    EXPECT_LT((adjoint(T).inverse().transpose() * f.vector() - act(T, f).vector()).norm(), 1e-12);
    // Dual cross product: (m x)* = -(m x)^T.
    EXPECT_LT((crossForce(m, f).vector() + crossMatrix(m).transpose() * f.vector()).norm(), 1e-12);
  }
}

TEST(Inertia, MatrixMatchesProductAndTransform) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const MassProperties mp = test::randomMassProperties(rng);
    const Inertia I(mp.mass, mp.com, mp.inertia);
    const Motion m(Vector3(n(rng), n(rng), n(rng)), Vector3(n(rng), n(rng), n(rng)));
    EXPECT_LT((I.matrix() * m.vector() - (I * m).vector()).norm(), 1e-12);
    const Transform T = test::randomTransform(rng);
    // Momentum transforms as a force: (aTb I) (aTb m) = aTb (I m).
    EXPECT_LT(((I.transformed(T) * act(T, m)).vector() - act(T, I * m).vector()).norm(), 1e-12);
    EXPECT_LT((Inertia::FromParameters(I.parameters()).matrix() - I.matrix()).cwiseAbs().maxCoeff(), 1e-12);
    // Combining matches the sum of the 6x6 matrices.
    const MassProperties mp2 = test::randomMassProperties(rng);
    const Inertia I2 = Inertia(mp2.mass, mp2.com, mp2.inertia).transformed(T);
    EXPECT_LT(((I + I2).matrix() - I.matrix() - I2.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Inertia, ChecksPhysicalValidity) {
  EXPECT_EQ(checkInertia(1.0, Matrix3::Identity()), "");
  EXPECT_NE(checkInertia(-1.0, Matrix3::Identity()).find("negative"), std::string::npos);
  EXPECT_NE(checkInertia(1.0, Vector3(1, 1, 3).asDiagonal().toDenseMatrix()).find("triangle"),
            std::string::npos);
  EXPECT_NE(checkInertia(1.0, Vector3(1, -1, 1).asDiagonal().toDenseMatrix()).find("positive definite"),
            std::string::npos);
  Matrix3 asym = Matrix3::Identity();
  asym(0, 1) = 0.1;
  EXPECT_NE(checkInertia(1.0, asym).find("symmetric"), std::string::npos);
}
