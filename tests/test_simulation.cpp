// Simulation: energy conservation of a passive, undamped UR5 (RK4, 1 ms, 10 s);
// a closed-form small-amplitude pendulum period; power balance with a
// controller; a step allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "modyn/algorithms/simulation.hpp"
#include "modyn/io/trajectory_csv.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

SimulatorOptions noLimits() {
  SimulatorOptions o;
  o.limits.mode = JointLimitMode::Off;
  return o;
}

double totalEnergy(const Model& m, Data& d, const VectorX& q, const VectorX& v) {
  return kineticEnergy(m, d, q, v) + potentialEnergy(m, d, q);
}

TEST(Simulation, PassiveUr5ConservesEnergyWithRk4) {
  auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& m = robot->model();
  Data d(m);
  // Without its limits: the passive arm flails, and its joints pass +-2 pi
  // (the first after 0.99 s); this checks the integration of ABA alone.
  Simulator sim(m, Integrator::RK4, 1e-3, noLimits());
  VectorX q0(6);
  q0 << 0.3, -1.0, 1.2, -0.5, 0.8, 0.1;
  sim.setState(q0, VectorX::Zero(6));
  const double E0 = totalEnergy(m, d, q0, VectorX::Zero(6));
  // Scale: the largest swing of potential energy along the way.
  double Vmin = E0, Vmax = E0, drift = 0.0;
  for (int k = 0; k < 10000; ++k) {
    sim.step();
    const double V = potentialEnergy(m, d, sim.q());
    Vmin = std::min(Vmin, V);
    Vmax = std::max(Vmax, V);
    drift = std::max(drift, std::abs(totalEnergy(m, d, sim.q(), sim.v()) - E0));
  }
  const double relative = drift / (Vmax - Vmin);
  std::printf(
      "UR5 passive RK4 dt=1ms 10s: max |E - E0| = %.3e J; potential energy swing %.3e J; ratio "
      "%.3e\n",
      drift, Vmax - Vmin, relative);
  EXPECT_GT(Vmax - Vmin, 1.0);  // the arm really falls
  EXPECT_LT(relative, 1e-6);
}

// Ball joints through the same integrator: the q step goes along the body
// angular velocity (integrate), the quaternions stay unit, and the energy of a
// passive tree is conserved as the UR5's is.
// The energy error is the integration's: it falls when the step is halved,
// and is small against the swing of the potential energy. Quaternions stay
// unit. It falls about 4 times, not 16: the RK4 stages move a ball joint as
// q (+) c h v along one rate, which is second order on SO(3) (a
// Runge-Kutta-Munthe-Kaas correction would restore the fourth); more than 3
// times is asked.
TEST(Simulation, PassiveTreeWithSphericalJointsConservesEnergyWithRk4) {
  std::mt19937_64 rng(8);
  auto robot = test::randomTree(rng, {.joints = 5, .spherical = true});
  const Model& m = robot->model();
  Data d(m);
  const VectorX q0 = randomConfiguration(m, rng);
  const VectorX v0 = test::randomVector(rng, m.nv);
  const double E0 = totalEnergy(m, d, q0, v0);
  double drift[2] = {0.0, 0.0}, Vmin = potentialEnergy(m, d, q0), Vmax = Vmin, norm_error = 0.0;
  for (int run = 0; run < 2; ++run) {
    const double dt = run == 0 ? 1e-3 : 5e-4;
    Simulator sim(m, Integrator::RK4, dt);
    sim.setState(q0, v0);
    for (int k = 0; k < static_cast<int>(std::lround(1.0 / dt)); ++k) {
      sim.step();
      const double V = potentialEnergy(m, d, sim.q());
      Vmin = std::min(Vmin, V);
      Vmax = std::max(Vmax, V);
      drift[run] = std::max(drift[run], std::abs(totalEnergy(m, d, sim.q(), sim.v()) - E0));
      for (int b = 1; b < m.nbodies; ++b)
        if (m.joint_type[b] == JointType::Spherical)
          norm_error = std::max(norm_error, std::abs(sim.q().segment<4>(m.idx_q[b]).norm() - 1.0));
    }
  }
  std::printf(
      "spherical tree passive RK4 1 s: max |E - E0| = %.3e J (1 ms), %.3e J (0.5 ms), "
      "swing %.3e J\n",
      drift[0], drift[1], Vmax - Vmin);
  EXPECT_GT(Vmax - Vmin, 0.1);  // it moves
  EXPECT_LT(drift[1], drift[0] / 3.0);
  // A wrong force or inertia shows as an error of the order of the swing; the
  // integration's at 0.5 ms is 4e-8 (GCC) to 1.3e-6 (clang, other rounding on a
  // chaotic motion) of it.
  EXPECT_LT(drift[1] / (Vmax - Vmin), 1e-5);
  EXPECT_LT(norm_error, 1e-14);
}

TEST(Simulation, SemiImplicitEulerKeepsEnergyBounded) {
  auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& m = robot->model();
  Data d(m);
  Simulator sim(m, Integrator::SemiImplicitEuler, 1e-4, noLimits());  // as above
  VectorX q0(6);
  q0 << 0.3, -1.0, 1.2, -0.5, 0.8, 0.1;
  sim.setState(q0, VectorX::Zero(6));
  const double E0 = totalEnergy(m, d, q0, VectorX::Zero(6));
  double drift = 0.0;
  for (int k = 0; k < 10000; ++k) {
    sim.step();
    drift = std::max(drift, std::abs(totalEnergy(m, d, sim.q(), sim.v()) - E0));
  }
  EXPECT_LT(drift / std::abs(E0 == 0.0 ? 1.0 : E0), 1e-2);
}

TEST(Simulation, SmallPendulumPeriod) {
  // Point-like mass m at distance l: period 2 pi sqrt((I + m l^2) / (m g l)).
  const double mass = 1.0, l = 0.5, I = 1e-3, g = 9.81;
  Base base;
  RevoluteJoint r(Axis::Y, "r");
  Body bob(MassProperties{mass, Vector3(0, 0, -l), Vector3(I, I, I).asDiagonal()}, "bob");
  connect(base.frame_b, r.frame_a);
  connect(r.frame_b, bob.frame_a);
  Manipulator robot;
  connect(robot, base);
  robot.init();
  Simulator sim(robot.model(), Integrator::RK4, 1e-4);
  sim.setState(VectorX::Constant(1, 1e-3), VectorX::Zero(1));
  const double period = 2 * M_PI * std::sqrt((I + mass * l * l) / (mass * g * l));
  // Time of the second downward zero crossing of q after release = 3/4 period.
  double prev = sim.q()(0), crossing = -1.0;
  int crossings = 0;
  while (sim.time() < 2 * period && crossing < 0) {
    sim.step();
    const double cur = sim.q()(0);
    if ((prev > 0) != (cur > 0) && ++crossings == 2) {
      crossing = sim.time() - sim.dt() * cur / (cur - prev);
    }
    prev = cur;
  }
  EXPECT_NEAR(crossing, 0.75 * period, 1e-6);
}

TEST(Simulation, ControllerPowerBalance) {
  // With a PD controller, the energy change over a step is the work of tau.
  std::mt19937_64 rng(4);
  auto robot = test::randomTree(rng, {.joints = 5});
  const Model& m = robot->model();
  Data d(m);
  Simulator sim(m, Integrator::RK4, 1e-4);
  const VectorX target = randomConfiguration(m, rng);
  sim.setController([&](double, const VectorX& q, const VectorX& v, VectorX& tau) {
    tau = 20.0 * (target - q) - 2.0 * v;
  });
  sim.setState(neutralConfiguration(m), VectorX::Zero(m.nv));
  double work = 0.0;
  const double E0 = totalEnergy(m, d, sim.q(), sim.v());
  for (int k = 0; k < 2000; ++k) {
    const VectorX v0 = sim.v();
    sim.step();
    // Trapezoid of tau . v over the step (tau at both ends from the controller law).
    const VectorX tau0 = sim.tau();
    const VectorX tau1 = 20.0 * (target - sim.q()) - 2.0 * sim.v();
    work += 0.5 * sim.dt() * (tau0.dot(v0) + tau1.dot(sim.v()));
  }
  const double E1 = totalEnergy(m, d, sim.q(), sim.v());
  EXPECT_NEAR(E1 - E0, work, 1e-5 * (1.0 + std::abs(work)));
}

TEST(Simulation, StepAllocatesNothingAndCsvHasHeader) {
  std::mt19937_64 rng(5);
  auto robot = test::randomTree(rng, {.joints = 6, .free_flyer = true});
  const Model& m = robot->model();
  for (Integrator integ : {Integrator::RK4, Integrator::SemiImplicitEuler}) {
    Simulator sim(m, integ, 1e-3);
    sim.setController(
        [](double, const VectorX&, const VectorX& v, VectorX& tau) { tau = -0.1 * v; });
    sim.step();
    EXPECT_EQ(test::allocationsDuring([&] {
                for (int k = 0; k < 10; ++k) sim.step();
              }),
              0u);
    EXPECT_NEAR(sim.q().segment<4>(3).norm(), 1.0, 1e-12);  // quaternion stays unit
  }
  std::ostringstream os;
  Simulator sim(m, Integrator::RK4, 1e-3);
  TrajectoryCsv csv(m, os);
  csv.write(sim);
  EXPECT_EQ(os.str().rfind("t,q_floating_0,", 0), 0u) << os.str().substr(0, 80);
  EXPECT_THROW(Simulator(m, Integrator::RK4, 0.0), ArgumentError);
  EXPECT_THROW(Simulator(m, Integrator::RK4, std::numeric_limits<double>::infinity()),
               ArgumentError);
  EXPECT_THROW(Simulator(m, Integrator::RK4, std::nan("")), ArgumentError);
}

TEST(Simulation, StepToLandsExactlyAndMatchesStep) {
  auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& m = robot->model();
  VectorX q0(6);
  q0 << 0.3, -1.0, 1.2, -0.5, 0.8, 0.1;
  Simulator a(m, Integrator::RK4, 0.01), b(m, Integrator::RK4, 0.01);
  a.setState(q0, VectorX::Zero(6));
  b.setState(q0, VectorX::Zero(6));
  // A step to t = 0.01 is the same step as step(): the same state.
  a.step();
  b.stepTo(0.01);
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ((a.q() - b.q()).cwiseAbs().maxCoeff(), 0.0);
  // A shorter step ends exactly at the requested time, and two half steps
  // agree with one full step to RK4's local error (h^5), not exactly.
  b.stepTo(0.015);
  EXPECT_EQ(b.time(), 0.015);
  b.stepTo(0.02);
  a.step();
  EXPECT_EQ(b.time(), 0.02);
  EXPECT_GT((a.q() - b.q()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((a.q() - b.q()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_THROW(b.stepTo(0.02), ArgumentError);  // not after the current time
  EXPECT_THROW(b.stepTo(std::nan("")), ArgumentError);
}

TEST(Simulation, DivergingStateIsAnErrorNamingTheTime) {
  // A huge step overflows the velocity although each acceleration is finite.
  auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& m = robot->model();
  Simulator sim(m, Integrator::SemiImplicitEuler, 1e300);
  VectorX q0(6);
  q0 << 0.3, -1.0, 1.2, -0.5, 0.8, 0.1;
  sim.setState(q0, VectorX::Zero(6));
  try {
    sim.step();  // the first step already leaves q infinite
    FAIL() << "no error; q = " << sim.q().transpose();
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("at t = "), std::string::npos) << e.what();
  }
}

}  // namespace
