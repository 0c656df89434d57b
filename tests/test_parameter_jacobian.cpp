// Kinematic parameter Jacobian against central finite differences of forward
// kinematics of models with perturbed placements and axes.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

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

// The frame's pose in a copy of m whose body-i parameter k (0-2 translation,
// 3-5 rotation, 6-8 axis; see parameter_jacobian.hpp) is moved by s.
Transform perturbedPose(const Model& m, Data& d, const VectorX& q, int frame, int i, int k,
                        double s) {
  Model mp = m;
  const Vector3 e = Vector3::Unit(k % 3) * s;
  if (k < 3)
    mp.placement[i].p += e;
  else if (k < 6)
    mp.placement[i].R = mp.placement[i].R * expSO3(e);
  else
    mp.axis[i] += e;
  return framePlacement(mp, d, q, frame);
}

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
        const Vector6 fd = poseRate(perturbedPose(m, dp, q, frame, i, k, -h),
                                    perturbedPose(m, dp, q, frame, i, k, h), 2 * h);
        EXPECT_LT((J.col(9 * (i - 1) + k) - fd).norm(), 1e-7 * (1.0 + fd.norm()))
            << "body " << i << " parameter " << k;
      }
    }
  }
}

// Through closed loops: a parameter moves the rods' ends too and the
// dependent joints re-solve. Every column against finite differences of
// perturbed models (the closed-form palletizer and slider-crank, the numeric
// Delta), at random configurations.
TEST(ParameterJacobian, ThroughLoopsMatchesFiniteDifferencesOfPerturbedModels) {
  struct LoopModel {
    const char* path;
    const char* frame;
    double lo, hi;
  };
  for (const LoopModel& c : {LoopModel{"models/palletizer.yaml", "flange", -0.4, 0.4},
                             LoopModel{"tests/data/yaml/slider_crank.yaml", "slider", -2.0, 2.0},
                             LoopModel{"models/delta.yaml", "platform", -0.3, 0.7}}) {
    const auto robot = loadYaml(test::sourcePath(c.path));
    const Model& m0 = robot->model();
    Data d(m0);
    // The perturbed copies close every loop numerically: the closed forms
    // assume unit axes, which a perturbation along an axis does not keep.
    Model m = m0;
    generalizeJointTypes(m);
    for (ClosureGroup& g : m.closure_groups) g.analytic = false;
    Data dp(m);
    const int frame = m.frameId(c.frame);
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(c.lo, c.hi);
    double worst = 0.0;
    for (int trial = 0; trial < 3; ++trial) {
      VectorX q(m.nq);
      for (int j = 0; j < m.nq; ++j) q(j) = u(rng);
      const Matrix6X J = frameKinematicParameterJacobian(m0, d, q, frame);
      const double h = 1e-6;
      for (int i = 1; i < m.nbodies; ++i) {
        for (int k = 0; k < 9; ++k) {
          const Vector6 fd = poseRate(perturbedPose(m, dp, q, frame, i, k, -h),
                                      perturbedPose(m, dp, q, frame, i, k, h), 2 * h);
          const double err = (J.col(9 * (i - 1) + k) - fd).norm() / (1.0 + fd.norm());
          worst = std::max(worst, err);
          EXPECT_LT(err, 1e-6) << c.path << " body " << m.body_names[i] << " parameter " << k;
        }
      }
    }
    std::printf("%s: worst relative error %.2e\n", c.path, worst);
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
