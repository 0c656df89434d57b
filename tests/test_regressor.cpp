// Regressor: Y pi = tau; each column = finite difference of tau in that
// parameter; single-parameter derivative = column of Y; base parameters
// reproduce tau and match closed-form identifiability of simple mechanisms.
#include <gtest/gtest.h>

#include "modyn/algorithms/regressor.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

using test::randomVector;
// The trees of a case: fixed or floating base, with or without spherical joints.
struct RegressorCase {
  bool free_flyer;
  bool spherical;
  int seed() const { return (free_flyer ? 1 : 0) + (spherical ? 2 : 0); }  // 0, 1 as before
};
test::RandomTreeOptions regressorTree(const RegressorCase& c, int joints) {
  return {.joints = joints, .free_flyer = c.free_flyer, .spherical = c.spherical};
}

class RegressorTrees : public ::testing::TestWithParam<RegressorCase> {};

TEST_P(RegressorTrees, RegressorTimesParametersIsTau) {
  std::mt19937_64 rng(600 + GetParam().seed());
  for (int trial = 0; trial < 20; ++trial) {
    auto robot = test::randomTree(rng, regressorTree(GetParam(), 1 + trial % 10));
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv),
                  a = randomVector(rng, m.nv);
    const VectorX tau = rnea(m, d, q, v, a);
    const MatrixX Y = jointTorqueRegressor(m, d, q, v, a);
    EXPECT_LT((Y * inertialParameters(m) - tau).norm(), 1e-11 * (1.0 + tau.norm()));
  }
}

TEST_P(RegressorTrees, ColumnsAreFiniteDifferencesOfTau) {
  std::mt19937_64 rng(700 + GetParam().seed());
  for (int trial = 0; trial < 5; ++trial) {
    auto robot = test::randomTree(rng, regressorTree(GetParam(), 2 + trial));
    Model m = robot->model();  // a copy whose parameters we perturb
    Data d(m);
    const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv),
                  a = randomVector(rng, m.nv);
    const MatrixX Y = jointTorqueRegressor(m, d, q, v, a);
    const VectorX pi = inertialParameters(m);
    const double h = 1e-6;
    for (int k = 0; k < pi.size(); ++k) {
      setInertialParameters(m, pi + VectorX::Unit(pi.size(), k) * h);
      const VectorX tp = rnea(m, d, q, v, a);
      setInertialParameters(m, pi - VectorX::Unit(pi.size(), k) * h);
      const VectorX tm = rnea(m, d, q, v, a);
      const VectorX fd = (tp - tm) / (2 * h);
      EXPECT_LT((Y.col(k) - fd).norm(), 1e-7 * (1.0 + fd.norm())) << "parameter " << k;
      setInertialParameters(m, pi);
      const int body = 1 + k / 10;
      EXPECT_LT((jointTorqueParameterDerivative(m, d, q, v, a, body, k % 10) - Y.col(k)).norm(),
                1e-13);
    }
  }
}

TEST_P(RegressorTrees, BaseParametersReproduceTau) {
  std::mt19937_64 rng(800 + GetParam().seed());
  for (int trial = 0; trial < 5; ++trial) {
    auto robot = test::randomTree(rng, regressorTree(GetParam(), 2 + 2 * trial));
    const Model& m = robot->model();
    Data d(m);
    const BaseParameters bp = computeBaseParameters(m, rng);
    EXPECT_GT(bp.rank(), 0);
    EXPECT_LE(bp.rank(), 10 * (m.nbodies - 1));
    const VectorX beta = bp.baseValues(m);
    for (int s = 0; s < 10; ++s) {
      const VectorX q = randomConfiguration(m, rng), v = randomVector(rng, m.nv),
                    a = randomVector(rng, m.nv);
      const MatrixX Y = jointTorqueRegressor(m, d, q, v, a);
      MatrixX Yb(m.nv, bp.rank());
      for (int c = 0; c < bp.rank(); ++c) Yb.col(c) = Y.col(bp.independent[c]);
      const VectorX tau = rnea(m, d, q, v, a);
      EXPECT_LT((Yb * beta - tau).norm(), 1e-8 * (1.0 + tau.norm()));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Trees, RegressorTrees,
                         ::testing::Values(RegressorCase{false, false}, RegressorCase{true, false},
                                           RegressorCase{false, true}, RegressorCase{true, true}),
                         [](const auto& info) {
                           return std::string(info.param.free_flyer ? "Floating" : "Fixed") +
                                  (info.param.spherical ? "Spherical" : "");
                         });

std::unique_ptr<Manipulator> singleJoint(Axis axis) {
  auto robot = std::make_unique<Manipulator>("single");
  auto& base = robot->add<Base>("base");
  auto& r = robot->add<RevoluteJoint>(axis, "r");
  auto& l = robot->add<Link>(
      Transform::Identity(),
      MassProperties{2.0, Vector3(0.3, 0.1, 0.2), Vector3(0.1, 0.2, 0.25).asDiagonal()}, "l");
  connect(base.frame_b, r.frame_a);
  connect(r.frame_b, l.frame_a);
  connect(*robot, base);
  robot->init();
  return robot;
}

TEST(BaseParameters, SingleJointClosedForm) {
  std::mt19937_64 rng(9);
  // About the gravity axis only the inertia about the axis is seen.
  auto z = singleJoint(Axis::Z);
  const BaseParameters bz = computeBaseParameters(z->model(), rng);
  ASSERT_EQ(bz.rank(), 1);
  EXPECT_EQ(bz.independent[0], 9);  // Izz about the origin
  EXPECT_NEAR(bz.baseValues(z->model())(0), z->model().inertia[1].I_origin()(2, 2), 1e-12);
  // About a horizontal axis gravity reveals m*cx and m*cz as well (V = m g z_com).
  auto y = singleJoint(Axis::Y);
  const BaseParameters by = computeBaseParameters(y->model(), rng);
  EXPECT_EQ(by.independent, (std::vector<int>{1, 3, 7}));
}

TEST(Allocations, RegressorAllocatesNothing) {
  std::mt19937_64 rng(10);
  auto robot = test::randomTree(rng, {.joints = 10, .free_flyer = true});
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = randomConfiguration(m, rng), v = VectorX::Ones(m.nv), a = VectorX::Ones(m.nv);
  const auto calls = [&] {
    jointTorqueRegressor(m, d, q, v, a);
    jointTorqueParameterDerivative(m, d, q, v, a, m.nbodies - 1, 0);
  };
  EXPECT_EQ(d.Y.size(), 0);  // sized by the first call (Data::reserveRegressor)
  calls();
  EXPECT_EQ(test::allocationsDuring(calls), 0u);
}

}  // namespace
