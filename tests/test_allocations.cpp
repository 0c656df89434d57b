// Hot paths allocate nothing: count operator new around the algorithms.
#include <gtest/gtest.h>

#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

TEST(Allocations, KinematicsAndJacobiansAllocateNothing) {
  std::mt19937_64 rng(5);
  for (int tree = 0; tree < 4; ++tree) {  // fixed, floating; then both with spherical joints
    auto robot =
        test::randomTree(rng, {.joints = 12, .free_flyer = tree % 2 == 1, .spherical = tree >= 2});
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng);
    const VectorX v = VectorX::Ones(m.nv), a = VectorX::Ones(m.nv);
    const int f = static_cast<int>(m.frames.size()) - 1;
    const std::size_t n = test::allocationsDuring([&] {
      forwardKinematics(m, d, q);
      forwardKinematics(m, d, q, v);
      forwardKinematics(m, d, q, v, a);
      updateFramePlacements(m, d);
      framePlacement(m, d, q, f);
      computeFrameJacobian(m, d, q, f);
      frameJacobian(m, d, f, ReferenceFrame::Local);
      frameJacobian(m, d, f, ReferenceFrame::World);
      frameVelocity(m, d, f);
      frameClassicalAcceleration(m, d, f);
      frameAccelerationBias(m, d, q, v, f);
      frameComponentParameterJacobian(m, d, q, f);
    });
    EXPECT_EQ(n, 0u);
  }
  // The counter works: a vector allocates, and so does an Eigen VectorX
  // (through malloc, which the counter sees without sanitizers).
  EXPECT_GT(test::allocationsDuring([] {
              std::vector<double> x(10);
              (void)x;
            }),
            0u);
  if (test::countsMalloc()) {
    static VectorX kept;  // escapes, so the compiler cannot elide the allocation
    EXPECT_GT(test::allocationsDuring([] { kept = VectorX::Zero(100); }), 0u);
    EXPECT_EQ(kept.size(), 100);
  }
}

TEST(Allocations, DynamicsAllocateNothing) {
  std::mt19937_64 rng(6);
  for (int tree = 0; tree < 4; ++tree) {  // fixed, floating; then both with spherical joints
    auto robot =
        test::randomTree(rng, {.joints = 12, .free_flyer = tree % 2 == 1, .spherical = tree >= 2});
    const Model& m = robot->model();
    Data d(m);
    const VectorX q = randomConfiguration(m, rng);
    const VectorX v = VectorX::Ones(m.nv), a = VectorX::Ones(m.nv), tau = VectorX::Ones(m.nv);
    ExternalForces fext(m);
    forwardKinematics(m, d, q);
    const auto calls = [&] {
      rnea(m, d, q, v, a);
      fext.clear();
      fext.addAtFrame(d, 1, Force(Vector3(1, 2, 3), Vector3(0, 0, 1)));
      rnea(m, d, q, v, a, fext.bodyForces());
      computeGeneralizedGravity(m, d, q);
      nonLinearEffects(m, d, q, v);
      crba(m, d, q);
      aba(m, d, q, v, tau);
      aba(m, d, q, v, tau, fext.bodyForces());
      forwardDynamicsCholesky(m, d, q, v, tau);
      kineticEnergy(m, d, q, v);
      potentialEnergy(m, d, q);
      for (int c = 0; c < static_cast<int>(m.mass_components.size()); ++c)
        jointTorqueComponentDerivative(m, d, q, v, a, c, MassParameter::Izz);
    };
    // The first call of crba sizes the mass matrix (Data::reserveMassMatrix);
    // that is set-up, and it allocates. Every later call allocates nothing.
    const std::size_t first = test::allocationsDuring(calls);
    if (test::countsMalloc()) {  // Eigen allocates through malloc
      EXPECT_GT(first, 0u);
    }
    const std::size_t n = test::allocationsDuring(calls);
    EXPECT_EQ(n, 0u);
  }
}
