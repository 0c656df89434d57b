// Kinematic parameter Jacobian against central finite differences of forward
// kinematics of models with perturbed placements and axes.
#include <gtest/gtest.h>

#include "modyn/algorithms/parameter_jacobian.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

Vector6 poseRate(const Transform& Tm, const Transform& Tp, double h) {
  Vector6 r;
  r << (Tp.p - Tm.p) / h, logSO3(Tp.R * Tm.R.transpose()) / h;
  return r;
}

// Axis-aligned joint kernels ignore the axis vector's other entries, so the
// perturbed copies use the general-axis kinds.
void generalizeJointTypes(Model& m) {
  for (int i = 1; i < m.nbodies; ++i) {
    if (isRevolute(m.joint_type[i])) m.joint_type[i] = JointType::Revolute;
    if (isPrismatic(m.joint_type[i])) m.joint_type[i] = JointType::Prismatic;
  }
}

// The trees of a case: fixed or floating base, with or without spherical joints
// (which have no axis: their axis columns are zero, as the perturbation shows).
struct ParameterJacobianCase {
  bool free_flyer;
  bool spherical;
};

class ParameterJacobian : public ::testing::TestWithParam<ParameterJacobianCase> {};

TEST_P(ParameterJacobian, MatchesFiniteDifferencesOfPerturbedModels) {
  const ParameterJacobianCase c = GetParam();
  std::mt19937_64 rng(900 + (c.free_flyer ? 1 : 0) + (c.spherical ? 2 : 0));
  for (int trial = 0; trial < 10; ++trial) {
    auto robot = test::randomTree(
        rng, {.joints = 2 + trial % 6, .free_flyer = c.free_flyer, .spherical = c.spherical});
    const Model& m0 = robot->model();
    Data d(m0);
    const VectorX q = randomConfiguration(m0, rng);
    const int frame = static_cast<int>(m0.frames.size()) - 1;
    const Matrix6X J = frameKinematicParameterJacobian(m0, d, q, frame);
    Model m = m0;
    generalizeJointTypes(m);
    Data dp(m);
    const double h = 1e-6;
    for (int i = 1; i < m.nbodies; ++i) {
      for (int k = 0; k < 9; ++k) {
        auto perturbed = [&](double s) {
          Model mp = m;
          const Vector3 e = Vector3::Unit(k % 3) * s;
          if (k < 3)
            mp.placement[i].p += e;
          else if (k < 6)
            mp.placement[i].R = mp.placement[i].R * expSO3(e);
          else
            mp.axis[i] += e;
          return framePlacement(mp, dp, q, frame);
        };
        const Vector6 fd = poseRate(perturbed(-h), perturbed(h), 2 * h);
        EXPECT_LT((J.col(9 * (i - 1) + k) - fd).norm(), 1e-7 * (1.0 + fd.norm()))
            << "body " << i << " parameter " << k;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Trees, ParameterJacobian,
                         ::testing::Values(ParameterJacobianCase{false, false},
                                           ParameterJacobianCase{true, false},
                                           ParameterJacobianCase{false, true},
                                           ParameterJacobianCase{true, true}),
                         [](const auto& info) {
                           return std::string(info.param.free_flyer ? "Floating" : "Fixed") +
                                  (info.param.spherical ? "Spherical" : "");
                         });

TEST(ParameterJacobian, AllocatesNothing) {
  std::mt19937_64 rng(3);
  auto robot = test::randomTree(rng, {.joints = 8});
  const Model& m = robot->model();
  Data d(m);
  const VectorX q = randomConfiguration(m, rng);
  EXPECT_EQ(test::allocationsDuring([&] { frameKinematicParameterJacobian(m, d, q, 1); }), 0u);
}

}  // namespace
