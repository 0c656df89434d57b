// Joint limits in simulation: stiff spring-dampers past the limits. A rotor
// hitting its limit against the closed-form linear contact (exit speed with and
// without damping), the automatic stiffness against its formula, the energy
// including the limit potential, limits on a dependent (loop-solved, closed
// form and numeric) and on a mimic-coupled joint acting through G^T, the
// palletizer released from rest, and starts outside limits.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "modyn/algorithms/simulation.hpp"
#include "modyn/modyn.hpp"
#include "support/alloc_counter.hpp"
#include "support/sanitizers.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

// A body turning about the vertical axis (gravity does no work): inertia
// J = I + m r^2 about the joint, limits +-0.3 rad.
struct Rotor {
  double mass = 2.0, r = 0.4, I = 0.01;
  double J() const { return I + mass * r * r; }
  std::unique_ptr<Manipulator> build() const {
    auto robot = std::make_unique<Manipulator>();
    auto& base = robot->add<Base>();
    auto& joint = robot->add<RevoluteJoint>(Axis::Z, "spin");
    joint.setLimits({.lower = -0.3, .upper = 0.3});
    auto& body =
        robot->add<Body>(MassProperties{mass, Vector3(r, 0, 0), Vector3(I, I, I).asDiagonal()});
    connect(base.frame_b, joint.frame_a);
    connect(joint.frame_b, body.frame_a);
    connect(*robot, base);
    robot->init();
    return robot;
  }
};

// Speed at which a body of inertia J arriving at v0 leaves a spring-damper
// (k, c) that pushes but never pulls: the damped oscillation
// x = v0/wd e^(-zeta w t) sin(wd t) until k x + c x' falls to zero.
double exitSpeed(double J, double k, double c, double v0) {
  const double w = std::sqrt(k / J), zeta = c / (2.0 * std::sqrt(k * J));
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  const auto x = [&](double t) { return v0 / wd * std::exp(-zeta * w * t) * std::sin(wd * t); };
  const auto xd = [&](double t) {
    return v0 * std::exp(-zeta * w * t) * (std::cos(wd * t) - zeta * w / wd * std::sin(wd * t));
  };
  const auto force = [&](double t) { return k * x(t) + c * xd(t); };
  // The force is c v0 > 0 at t = 0 and negative at t = pi / wd (x = 0, x' < 0).
  double lo = 0.0, hi = M_PI / wd;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) > 0.0 ? lo : hi) = mid;
  }
  return -xd(hi);
}

// The integration error a limit spring adds where it engages or lets go: the
// force has a kink there (a ramp k x' (t - t0) starting inside a step), which
// RK4's quadrature misses by less than the ramp's own integral over the step,
// k |x'| h^2 / 2 of momentum: of energy, k x'^2 h^2 / 2 at each switch.
// Tracks the limited joints of a simulation and sums that bound.
struct SwitchBound {
  std::vector<char> in;
  double bound = 0.0;
  int switches = 0;
  std::string first;  // the first joint to meet a limit
  void update(const Model& m, Data& d, const Simulator& sim) {
    forwardKinematics(m, d, sim.q(), sim.v());
    const auto& springs = sim.limitSprings();
    in.resize(springs.size(), 0);
    for (size_t j = 0; j < springs.size(); ++j) {
      const LimitSpring& s = springs[j];
      const int b = s.body;
      const double x = m.hasCouplings() ? d.q_tree(m.idx_q[b]) : sim.q()(m.idx_q[b]);
      const double xd = m.hasCouplings() ? d.v_tree(m.idx_v[b]) : sim.v()(m.idx_v[b]);
      const char now = x < s.lower || x > s.upper;
      if (now != in[j]) {
        if (switches++ == 0) first = m.joint_names[b];
        bound += 0.5 * s.stiffness * xd * xd * sim.dt() * sim.dt();
      }
      in[j] = now;
    }
  }
};

TEST(SimulationLimits, AutomaticStiffnessIsTheFormula) {
  const Rotor rotor;
  const auto robot = rotor.build();
  const Model& m = robot->model();
  for (double dt : {1e-4, 1e-3, 1e-2}) {
    Simulator sim(m, Integrator::RK4, dt);
    ASSERT_EQ(sim.limitSprings().size(), 1u);
    const LimitSpring& s = sim.limitSprings()[0];
    // 50 Hz, at most 1 / (20 dt); one joint: the inertia it meets is J itself.
    const double w = 2.0 * M_PI * std::min(50.0, 1.0 / (20.0 * dt));
    EXPECT_NEAR(s.stiffness, rotor.J() * w * w, 1e-12 * s.stiffness) << dt;
    EXPECT_NEAR(s.damping, 2.0 * 0.2 * w * rotor.J(), 1e-12 * s.damping) << dt;
    EXPECT_EQ(s.lower, -0.3);
    EXPECT_EQ(s.upper, 0.3);
  }
  SimulatorOptions off;
  off.limits.mode = JointLimitMode::Off;
  EXPECT_TRUE(Simulator(m, Integrator::RK4, 1e-3, off).limitSprings().empty());
  for (double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    SimulatorOptions o;
    o.limits.damping_ratio = bad;
    EXPECT_THROW(Simulator(m, Integrator::RK4, 1e-3, o), ArgumentError) << bad;
    o = {};
    o.limits.frequency = bad;
    EXPECT_THROW(Simulator(m, Integrator::RK4, 1e-3, o), ArgumentError) << bad;
  }
}

// Without damping the rotor leaves the limit at the speed it arrived with and
// the energy, kinetic plus 0.5 k d^2, is constant; with damping it leaves at
// the closed-form exit speed.
TEST(SimulationLimits, RotorBouncesOffItsLimitAsTheLinearContactDoes) {
  const Rotor rotor;
  const auto robot = rotor.build();
  const Model& m = robot->model();
  const double v0 = 2.0, k = 400.0;
  for (double c : {0.0, 3.0}) {
    SimulatorOptions o;
    o.limits.stiffness = k;
    o.limits.damping = c;
    const double dt = 1e-4;
    Simulator sim(m, Integrator::RK4, dt, o);
    sim.setState(VectorX::Zero(1), VectorX::Constant(1, v0));
    const double E0 = sim.energy();
    EXPECT_NEAR(E0, 0.5 * rotor.J() * v0 * v0, 1e-12 * E0);
    double drift = 0.0, deepest = 0.0;
    bool contact = false;
    while (sim.time() < 0.5) {
      sim.step();
      const double x = sim.q()(0), d = std::max(0.0, x - 0.3);
      contact = contact || d > 0.0;
      deepest = std::max(deepest, d);
      // The potential the simulator reports is the spring's, 0.5 k d^2.
      EXPECT_NEAR(sim.limitEnergy(), 0.5 * k * d * d, 1e-14 * E0);
      drift = std::max(drift, std::abs(sim.energy() - E0));
      if (contact && d == 0.0) break;  // left the limit
    }
    ASSERT_TRUE(contact);
    const double exit = exitSpeed(rotor.J(), k, c, v0);
    // Free again: it turns back at the exit speed.
    for (int i = 0; i < 10; ++i) sim.step();
    std::printf(
        "rotor on a limit (k %g, c %g): exit speed %.9f (closed form %.9f), deepest %.4f "
        "rad, max |E - E0| %.2e J of %.3f J\n",
        k, c, -sim.v()(0), exit, deepest, drift, E0);
    // Bounds from the steps where the force switches (SwitchBound): the
    // damper's force jumps by c v0 at entry, which the step misses by at most
    // c v0 h of momentum; the spring's kinks (entry, exit) by k v0 h^2 / 2 each.
    const double J = rotor.J();
    EXPECT_NEAR(-sim.v()(0), exit, (c * v0 * dt + k * v0 * dt * dt) / J);
    if (c == 0.0) {
      EXPECT_NEAR(exit, v0, 1e-12);
      // Deepest point: all the kinetic energy is in the spring.
      EXPECT_NEAR(deepest, v0 * std::sqrt(J / k), v0 * dt);
      EXPECT_LT(drift, k * v0 * v0 * dt * dt);
    }
  }
}

// A pendulum swinging under gravity into a limit: with zero limit damping the
// energy including the limit potential is held over many bounces, to the
// integration error of the steps where the spring engages and lets go
// (SwitchBound); with the default damping every bounce takes energy out.
TEST(SimulationLimits, PendulumOnItsLimitKeepsOrLosesItsEnergy) {
  const double mass = 1.0, l = 0.5, I = 1e-3;
  auto robot = std::make_unique<Manipulator>();
  auto& base = robot->add<Base>();
  auto& joint = robot->add<RevoluteJoint>(Axis::Y, "swing");
  joint.setLimits({.lower = -0.5, .upper = 0.5});
  auto& bob =
      robot->add<Body>(MassProperties{mass, Vector3(0, 0, -l), Vector3(I, I, I).asDiagonal()});
  connect(base.frame_b, joint.frame_a);
  connect(joint.frame_b, bob.frame_a);
  connect(*robot, base);
  robot->init();
  const Model& m = robot->model();
  Data d(m);
  for (double zeta : {0.0, 0.2}) {
    SimulatorOptions o;
    o.limits.damping_ratio = zeta;
    const double dt = 1e-4;
    Simulator sim(m, Integrator::RK4, dt, o);
    sim.setState(VectorX::Constant(1, 0.45), VectorX::Constant(1, 3.0));
    const double E0 = sim.energy();
    double drift = 0.0, last = E0, deepest = 0.0;
    SwitchBound switches;
    while (sim.time() < 2.0 - 0.5 * dt) {
      sim.step();
      const double q = sim.q()(0), d_in = std::max(std::abs(q) - 0.5, 0.0);
      deepest = std::max(deepest, d_in);
      const bool was_in = !switches.in.empty() && switches.in[0];
      switches.update(m, d, sim);
      const double E = sim.energy();
      drift = std::max(drift, std::abs(E - E0));
      if (was_in && d_in == 0.0) {  // a bounce ended: damped, it took energy out
        if (zeta > 0.0) {
          EXPECT_LT(E, last - 1e-3 * std::abs(E0)) << "switch " << switches.switches;
        }
        last = E;
      }
    }
    std::printf(
        "pendulum on +-0.5 rad limits, zeta %.1f, dt %.0e: %d bounces in 2 s, deepest "
        "%.4f rad, max |E - E0| %.2e J (switch bound %.2e J), E %.4f -> %.4f J\n",
        zeta, dt, switches.switches / 2, deepest, drift, switches.bound, E0, sim.energy());
    EXPECT_GE(switches.switches, 4);
    if (zeta == 0.0) {
      EXPECT_LT(drift, switches.bound);
    }
  }
}

std::string palletizerYaml() {
  std::ifstream in(test::sourcePath("models/palletizer.yaml"));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Tree coordinate of joint `name` (dependent ones included) at q.
double treeValue(const Model& m, Data& d, const VectorX& q, const std::string& name) {
  forwardKinematics(m, d, q);
  const int b = m.jointId(name);
  return m.isDependent(b) ? d.q_tree(m.idx_q[b]) : q(m.idx_q[b]);
}

// Released from rest the palletizer keeps its energy until the first joint
// meets a limit; then the limits hold it (R4's, the R2 + R3 stop, keeps the
// upper parallelogram from folding): it never reaches a singular
// configuration (no ClosureError), stays on the parallelogram branch
// (R6 = -R2, R4 = -R2 - R3), and, damped, never gains energy beyond the
// integration error at the contacts.
TEST(SimulationLimits, PalletizerFromRestBouncesOnItsLimits) {
  const auto robot = loadYaml(test::sourcePath("models/palletizer.yaml"));
  const Model& m = robot->model();
  Data d(m);
  Simulator sim(m, Integrator::RK4, 1e-3);
  sim.setState(VectorX::Zero(4), VectorX::Zero(4));
  ASSERT_EQ(sim.limitSprings().size(), 5u);  // R1, R2, R3, R4, R5
  const double E0 = sim.energy();
  double before = 0.0, gain = 0.0, first = -1.0, least_margin = 1.0, branch = 0.0;
  SwitchBound switches;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    switches.update(m, d, sim);
    if (switches.switches > 0 && first < 0.0) first = sim.time();
    const double E = sim.energy();
    if (first < 0.0)
      before = std::max(before, std::abs(E - E0));
    else
      gain = std::max(gain, E - E0);
    least_margin = std::min(least_margin, sim.data().closure_margin);
    const double r2 = treeValue(m, d, sim.q(), "R2"), r3 = treeValue(m, d, sim.q(), "R3");
    branch = std::max({branch, std::abs(treeValue(m, d, sim.q(), "R6") + r2),
                       std::abs(treeValue(m, d, sim.q(), "R4") + r2 + r3)});
  }
  std::printf(
      "palletizer from rest, limits on, RK4 1 ms, 3 s: first contact at t = %.3f s (%s); max "
      "|E - E0| before it %.2e J (|E0| = %.1f J); E %.1f -> %.1f J, largest gain %.2e J; "
      "%d switches; least closure margin %.3f; |R6 + R2|, |R4 + R2 + R3| <= %.1e\n",
      first, switches.first.c_str(), before, std::abs(E0), E0, sim.energy(), gain,
      switches.switches, least_margin, branch);
  ASSERT_GT(first, 0.0);
  EXPECT_LT(before, 1e-6 * std::abs(E0));
  EXPECT_LT(gain, switches.bound);
  EXPECT_LT(branch, 1e-9);
  EXPECT_GT(least_margin, 0.1);
  EXPECT_LT(sim.energy(), E0 - 100.0);  // the damped contacts took energy out
}

// A limit on a joint the loops solve (R6 = -R2 on the palletizer) acts
// through the closure: with no damping the energy including the limit
// potential is held, and R6 stays near its limit.
TEST(SimulationLimits, DependentJointLimitActsThroughTheClosure) {
  std::string text = palletizerYaml();
  const std::string r6 = "{name: R6, type: revolute, axis: y, mode: dependent}";
  const size_t at = text.find(r6);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, r6.size(),
               "{name: R6, type: revolute, axis: y, mode: dependent, limits: {lower: -0.5, upper: "
               "0.5}}");
  const auto robot = loadYamlString(text);
  auto numeric = loadYamlString(text);  // the same through the numeric closure
  numeric->options().closure_method = ClosureMethod::Numeric;
  numeric->init();
  const Model& m = robot->model();
  Data d(m);
  ASSERT_TRUE(m.isDependent(m.jointId("R6")));
  SimulatorOptions o;
  o.limits.damping_ratio = 0.0;
  VectorX q0(4);
  q0 << 0.0, 0.3, 0.2, 0.0;  // R6 = -0.3
  // (The run at half the step in Release only: under the sanitizers it takes
  // over a minute.)
  std::vector<std::pair<const Model*, double>> runs{{&m, 5e-4}, {&numeric->model(), 5e-4}};
  if (!test::kUnderSanitizers) runs.emplace_back(&m, 2.5e-4);
  for (const auto& [model, dt] : runs) {
    Simulator sim(*model, Integrator::RK4, dt, o);
    ASSERT_EQ(sim.limitSprings().size(), 6u);
    sim.setState(q0, VectorX::Zero(4));
    const double E0 = sim.energy();
    double r6_least = 0.0, stored = 0.0, drift = 0.0;
    SwitchBound switches;
    while (sim.time() < 2.0 - 0.5 * dt) {
      sim.step();
      switches.update(m, d, sim);
      drift = std::max(drift, std::abs(sim.energy() - E0));
      stored = std::max(stored, sim.limitEnergy());
      r6_least = std::min(r6_least, treeValue(m, d, sim.q(), "R6"));
    }
    std::printf(
        "palletizer with R6 in [-0.5, 0.5], %s closure, undamped limits, RK4 %.2g ms, 2 s: least "
        "R6 "
        "%.4f rad, largest limit energy %.1f J, max |E - E0| %.2e J (|E0| %.1f J; %d "
        "switches, bound %.2e J)\n",
        model == &m ? "closed-form" : "numeric", dt * 1e3, r6_least, stored, drift, std::abs(E0),
        switches.switches, switches.bound);
    EXPECT_GT(stored, 1.0);     // the limit acted
    EXPECT_LT(r6_least, -0.5);  // R6 went past it
    EXPECT_GT(r6_least, -0.6);  // and was pushed back
    // A force folded wrongly would change the energy by the order of the
    // spring's; the error is the integration's at the switches.
    EXPECT_LT(drift, switches.bound);
    EXPECT_LT(drift, 1e-2 * stored);
  }
  Simulator sim(m, Integrator::RK4, 1e-3);
  // Starting with R6 outside its limits is an error naming it.
  q0 << 0.0, 0.6, 0.0, 0.0;  // R6 = -0.6
  try {
    sim.setState(q0, VectorX::Zero(4));
    ADD_FAILURE() << "a start with R6 = -0.6 outside [-0.5, 0.5] was accepted";
  } catch (const ArgumentError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("joint 'R6' at -0.6 rad, outside its limits [-0.5, 0.5]"),
              std::string::npos)
        << what;
  }
}

// A limit on a mimic-coupled joint (elbow = -1.5 shoulder + 0.3) acts through
// the coupling: the shoulder stops where the elbow meets its limit, and with
// no damping the energy including the limit potential is held.
TEST(SimulationLimits, CoupledJointLimitActsThroughTheCoupling) {
  auto robot = std::make_unique<Manipulator>();
  auto& base = robot->add<Base>("base");
  auto& j1 = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "shoulder");
  auto& a1 = robot->add<Link>(Transform::Translation({0.7, 0, 0}),
                              MassProperties{2.0, Vector3(0.7, 0, 0), Matrix3::Identity() * 0.04},
                              "upper");
  auto& j2 = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "elbow");
  auto& a2 =
      robot->add<Link>(Transform::Translation({0.5, 0, 0}),
                       MassProperties{1.3, Vector3(0.5, 0, 0), Matrix3::Identity() * 0.02}, "fore");
  j2.couple(j1, -1.5, 0.3);
  j2.setLimits({.lower = -0.6, .upper = 0.9});  // shoulder in [-0.4, 0.6]
  connect(base.frame_b, j1.frame_a);
  connect(j1.frame_b, a1.frame_a);
  connect(a1.frame_b, j2.frame_a);
  connect(j2.frame_b, a2.frame_a);
  connect(*robot, base);
  robot->options().gravity = Vector3(0, -9.81, 0);
  robot->init();
  const Model& m = robot->model();
  Data d(m);
  ASSERT_TRUE(m.isCoupled(m.jointId("elbow")));
  SimulatorOptions o;
  o.limits.damping_ratio = 0.0;
  Simulator sim(m, Integrator::RK4, 1e-4, o);
  ASSERT_EQ(sim.limitSprings().size(), 1u);
  sim.setState(VectorX::Constant(1, 0.1), VectorX::Constant(1, 2.0));
  const double E0 = sim.energy();
  double drift = 0.0, lo = 0.1, hi = 0.1;
  SwitchBound switches;
  while (sim.time() < 1.0) {
    sim.step();
    switches.update(m, d, sim);
    drift = std::max(drift, std::abs(sim.energy() - E0));
    lo = std::min(lo, sim.q()(0));
    hi = std::max(hi, sim.q()(0));
  }
  std::printf(
      "mimic elbow limit: shoulder in [%.4f, %.4f], %d switches, max |E - E0| %.2e J "
      "(bound %.2e J)\n",
      lo, hi, switches.switches, drift, switches.bound);
  EXPECT_GE(switches.switches, 2);
  EXPECT_LT(lo, -0.4 + 1e-3);  // it reaches the elbow's limits and is held near them
  EXPECT_GT(lo, -0.45);
  EXPECT_LT(hi, 0.65);
  EXPECT_LT(drift, switches.bound);
  // A start with the elbow outside its limits names it.
  EXPECT_THROW(sim.setState(VectorX::Constant(1, 0.7), VectorX::Zero(1)), ArgumentError);
}

TEST(SimulationLimits, StartOutsideLimitsIsAnErrorNamingTheJoint) {
  const auto robot = loadYaml(test::sourcePath("models/palletizer.yaml"));
  const Model& m = robot->model();
  Simulator sim(m, Integrator::RK4, 1e-3);
  VectorX q0(4);
  q0 << 0.0, 1.2, 0.0, 0.0;
  try {
    sim.setState(q0, VectorX::Zero(4));
    ADD_FAILURE() << "R2 = 1.2 outside [-0.9, 0.9] was accepted";
  } catch (const ArgumentError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("joint 'R2' at 1.2 rad, outside its limits [-0.9, 0.9]"), std::string::npos)
        << what;
  }
  EXPECT_EQ(sim.q(), VectorX::Zero(4));  // the state is unchanged
  // On a limit is within it; with limits off anything goes.
  q0(1) = 0.9;
  EXPECT_NO_THROW(sim.setState(q0, VectorX::Zero(4)));
  SimulatorOptions off;
  off.limits.mode = JointLimitMode::Off;
  Simulator free(m, Integrator::RK4, 1e-3, off);
  q0(1) = 1.2;
  EXPECT_NO_THROW(free.setState(q0, VectorX::Zero(4)));
  // Without setState the start is the neutral configuration, checked at the
  // first step: a prismatic joint limited to [0.1, 0.5] is outside at 0.
  Manipulator slider;
  Base base;
  PrismaticJoint p(Axis::Z, "lift");
  p.setLimits({.lower = 0.1, .upper = 0.5});
  Body body(MassProperties{1.0, Vector3::Zero(), Matrix3::Identity() * 0.01}, "carriage");
  connect(base.frame_b, p.frame_a);
  connect(p.frame_b, body.frame_a);
  connect(slider, base);
  slider.init();
  Simulator fresh(slider.model(), Integrator::RK4, 1e-3);
  try {
    fresh.step();
    ADD_FAILURE() << "a neutral start outside the limits was stepped";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'lift' at 0 m, outside its limits [0.1, 0.5] m"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(fresh.time(), 0.0);
}

// Steps in contact allocate nothing: the tree path (forces added to tau) and
// the coupled one (folded with G^T, solved with the factor of M).
TEST(SimulationLimits, StepsInContactAllocateNothing) {
  const Rotor rotor;
  const auto tree = rotor.build();
  const auto palletizer = loadYaml(test::sourcePath("models/palletizer.yaml"));
  VectorX q0(4);
  q0 << 0.0, 0.9, 0.0, 0.0;
  for (Integrator integrator : {Integrator::RK4, Integrator::SemiImplicitEuler}) {
    Simulator a(tree->model(), integrator, 1e-4);
    a.setState(VectorX::Constant(1, 0.3), VectorX::Constant(1, 2.0));
    a.step();
    Simulator b(palletizer->model(), integrator, 1e-3);
    b.setState(q0, VectorX::Constant(4, 1.0));
    b.step();
    ASSERT_GT(a.limitEnergy(), 0.0);
    ASSERT_GT(b.limitEnergy(), 0.0);
    EXPECT_EQ(test::allocationsDuring([&] {
                for (int k = 0; k < 5; ++k) {
                  a.step();
                  b.step();
                }
                a.energy();
                b.energy();
              }),
              0u);
    EXPECT_GT(a.limitEnergy(), 0.0);  // still in contact
    EXPECT_GT(b.limitEnergy(), 0.0);
  }
}

}  // namespace
