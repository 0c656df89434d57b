// Closed loops: the palletizer (models/palletizer.yaml: 4 independent joints,
// two parallelogram loops solved for R6 and R4, massive rods) next to an open
// chain with the same 4 independent joints (the palletizer's primary chain
// without the wrist joint, the elbow plate and the rods). Forward kinematics
// of the flange, its Jacobian and inverse dynamics, each from q (and v, a);
// the palletizer also with its loops closed numerically (ClosureMethod::
// Numeric) and the pose of a frame before any loop (the turret: partial
// kinematics solves no loop); the Delta (models/delta.yaml: six rods, the
// platform's six coordinates solved together by Newton's method); the planar
// 3-RRR (models/three_rrr.yaml: three rods, a 3x3 Newton block).
// Inverse kinematics of the palletizer's flange: the closed form ("palletizer",
// solveNearest) and NumericalIk, each seeded at q = 0, on the flange poses of
// the 64 configurations (time per target).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "../examples/palletizer.hpp"
#include "modyn/ik/analytic_ik.hpp"
#include "modyn/ik/numerical_ik.hpp"
#include "modyn/modyn.hpp"

namespace modyn::bench {

namespace {

std::unique_ptr<Manipulator> openChain() {
  auto robot = std::make_unique<Manipulator>("open_chain");
  auto inertia = [](double ixx, double iyy, double izz) -> Matrix3 {
    return Vector3(ixx, iyy, izz).asDiagonal();
  };
  auto& base = robot->add<Base>("base");
  auto& r1 = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "R1");
  auto& turret =
      robot->add<Link>(Transform::Translation({0.35, 0, 0.75}),
                       MassProperties{350.0, {0.10, 0, 0.40}, inertia(38.0, 42.0, 30.0)}, "turret");
  auto& r2 = robot->add<RevoluteJoint>(Axis::Y, DRIVEN, "R2");
  auto& lower =
      robot->add<Link>(Transform::Translation({0, 0, 1.25}),
                       MassProperties{90.0, {0, 0, 0.625}, inertia(12.0, 12.0, 0.6)}, "lower_arm");
  auto& r3 = robot->add<RevoluteJoint>(Axis::Y, DRIVEN, "R3");
  auto& upper =
      robot->add<Link>(Transform::Translation({1.40, 0, -0.25}),
                       MassProperties{95.0, {0.70, 0, 0}, inertia(0.8, 14.0, 14.0)}, "upper_arm");
  auto& r5 = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "R5");
  auto& flange =
      robot->add<Link>(Transform::Identity(),
                       MassProperties{8.0, {0, 0, -0.05}, inertia(0.05, 0.05, 0.08)}, "flange");
  connect(base.frame_b, r1.frame_a);
  connect(r1.frame_b, turret.frame_a);
  connect(turret.frame_b, r2.frame_a);
  connect(r2.frame_b, lower.frame_a);
  connect(lower.frame_b, r3.frame_a);
  connect(r3.frame_b, upper.frame_a);
  connect(upper.frame_b, r5.frame_a);
  connect(r5.frame_b, flange.frame_a);
  connect(*robot, base);
  robot->init();
  return robot;
}

struct LoopCase {
  std::unique_ptr<Manipulator> robot;
  std::unique_ptr<Data> data;
  int flange = 0;  // the frame of the pose and Jacobian rows
  std::vector<VectorX> q, v, a;
};

LoopCase makeCase(std::unique_ptr<Manipulator> robot, const char* frame = "flange",
                  double lo = -0.5, double hi = 0.5) {
  LoopCase c;
  c.robot = std::move(robot);
  const Model& m = c.robot->model();
  c.data = std::make_unique<Data>(m);
  c.flange = m.frameId(frame);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mid(lo, hi);
  for (int k = 0; k < 64; ++k) {
    VectorX q(m.nq), v(m.nv), a(m.nv);
    for (int j = 0; j < m.nq; ++j) q(j) = mid(rng), v(j) = mid(rng), a(j) = mid(rng);
    c.q.push_back(q);
    c.v.push_back(v);
    c.a.push_back(a);
  }
  return c;
}

LoopCase& palletizer() {
  static LoopCase c = makeCase(examples::buildPalletizer());
  return c;
}
LoopCase& chain() {
  static LoopCase c = makeCase(openChain());
  return c;
}
LoopCase& palletizerNumeric() {
  static LoopCase c = [] {
    auto robot = examples::buildPalletizer();
    robot->options().closure_method = ClosureMethod::Numeric;
    robot->init();
    return makeCase(std::move(robot));
  }();
  return c;
}
LoopCase& palletizerTurret() {
  static LoopCase c = makeCase(examples::buildPalletizer(), "turret");
  return c;
}
LoopCase& delta() {
  static LoopCase c = makeCase(loadYaml(std::string(MODYN_SOURCE_DIR) + "/models/delta.yaml"),
                               "platform", -0.4, 0.8);
  return c;
}

// Leg lengths within 0.06 m of home (0.8587 m): poses around home.
LoopCase& stewart() {
  static LoopCase c = makeCase(loadYaml(std::string(MODYN_SOURCE_DIR) + "/models/stewart.yaml"),
                               "platform", 0.80, 0.92);
  return c;
}

LoopCase& threeRrr() {
  static LoopCase c = makeCase(loadYaml(std::string(MODYN_SOURCE_DIR) + "/models/three_rrr.yaml"),
                               "platform", -0.25, 0.25);
  return c;
}

void flangePose(benchmark::State& st, LoopCase& (*get)()) {
  LoopCase& c = get();
  size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        framePlacement(c.robot->model(), *c.data, c.q[k & 63], c.flange).p.data());
    ++k;
  }
}
void flangeJacobian(benchmark::State& st, LoopCase& (*get)()) {
  LoopCase& c = get();
  size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        computeFrameJacobian(c.robot->model(), *c.data, c.q[k & 63], c.flange).data());
    ++k;
  }
}
void inverseDynamics(benchmark::State& st, LoopCase& (*get)()) {
  LoopCase& c = get();
  size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        rnea(c.robot->model(), *c.data, c.q[k & 63], c.v[k & 63], c.a[k & 63]).data());
    ++k;
  }
}

// A control loop's pattern: rnea along a smooth trajectory (1 kHz samples of
// a 0.5 Hz motion), each closure starting from the last one
// (data.closure.follow), so Newton needs one or two iterations.
void followingDynamics(benchmark::State& st, LoopCase& (*get)(), double centre, double amplitude) {
  LoopCase& c = get();
  const Model& m = c.robot->model();
  Data d(m);
  d.closure.follow = true;
  std::vector<VectorX> q;
  for (int k = 0; k < 2000; ++k) {
    VectorX x(m.nq);
    for (int j = 0; j < m.nq; ++j)
      x(j) = centre + amplitude * std::sin(2.0 * M_PI * 0.5 * k * 1e-3 + 1.3 * j);
    q.push_back(x);
  }
  rnea(m, d, q[0], c.v[0], c.a[0]);
  size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(rnea(m, d, q[k % q.size()], c.v[0], c.a[0]).data());
    ++k;
  }
  st.counters["iterations/solve"] = static_cast<double>(d.closure.iterations);
}

std::vector<Transform> flangeTargets(LoopCase& c) {
  std::vector<Transform> t;
  for (const VectorX& q : c.q) t.push_back(framePlacement(c.robot->model(), *c.data, q, c.flange));
  return t;
}

void palletizerClosedFormIk(benchmark::State& st) {
  LoopCase& c = palletizer();
  const std::vector<Transform> targets = flangeTargets(c);
  const auto ik = findAnalyticIk(c.robot->model(), c.flange);
  if (!ik) {
    st.SkipWithError("no closed form found for the palletizer");
    return;
  }
  const VectorX q0 = VectorX::Zero(4);
  VectorX q(4);
  size_t k = 0, failed = 0;
  for (auto _ : st) {
    failed += !ik->solveNearest(targets[k & 63], q0, q);
    benchmark::DoNotOptimize(q.data());
    ++k;
  }
  if (failed) st.SkipWithError("a target was not solved");
}

void palletizerNumericalIk(benchmark::State& st) {
  LoopCase& c = palletizer();
  const std::vector<Transform> targets = flangeTargets(c);
  NumericalIk ik(c.robot->model(), c.flange);
  const VectorX q0 = VectorX::Zero(4);
  IkResult r;
  size_t k = 0, failed = 0;
  for (auto _ : st) {
    failed += !ik.solve(targets[k & 63], q0, r);
    benchmark::DoNotOptimize(r.q.data());
    ++k;
  }
  if (failed) st.SkipWithError("a target was not solved");
}

}  // namespace

BENCHMARK(palletizerClosedFormIk)->Name("Loops_IkClosedForm_Palletizer");
BENCHMARK(palletizerNumericalIk)->Name("Loops_IkNumerical_Palletizer");
BENCHMARK_CAPTURE(flangePose, Loops_FlangePose_Palletizer, &palletizer);
BENCHMARK_CAPTURE(flangePose, Loops_FlangePose_PalletizerNumeric, &palletizerNumeric);
BENCHMARK_CAPTURE(flangePose, Loops_TurretPose_Palletizer, &palletizerTurret);
BENCHMARK_CAPTURE(flangePose, Loops_FlangePose_OpenChain4, &chain);
BENCHMARK_CAPTURE(flangePose, Loops_PlatformPose_Delta, &delta);
BENCHMARK_CAPTURE(flangePose, Loops_PlatformPose_ThreeRrr, &threeRrr);
BENCHMARK_CAPTURE(flangePose, Loops_PlatformPose_Stewart, &stewart);
BENCHMARK_CAPTURE(flangeJacobian, Loops_FlangeJacobian_Palletizer, &palletizer);
BENCHMARK_CAPTURE(flangeJacobian, Loops_FlangeJacobian_OpenChain4, &chain);
BENCHMARK_CAPTURE(flangeJacobian, Loops_PlatformJacobian_Delta, &delta);
BENCHMARK_CAPTURE(flangeJacobian, Loops_PlatformJacobian_ThreeRrr, &threeRrr);
BENCHMARK_CAPTURE(flangeJacobian, Loops_PlatformJacobian_Stewart, &stewart);
BENCHMARK_CAPTURE(inverseDynamics, Loops_Rnea_Palletizer, &palletizer);
BENCHMARK_CAPTURE(inverseDynamics, Loops_Rnea_PalletizerNumeric, &palletizerNumeric);
BENCHMARK_CAPTURE(inverseDynamics, Loops_Rnea_OpenChain4, &chain);
BENCHMARK_CAPTURE(inverseDynamics, Loops_Rnea_Delta, &delta);
BENCHMARK_CAPTURE(inverseDynamics, Loops_Rnea_ThreeRrr, &threeRrr);
BENCHMARK_CAPTURE(inverseDynamics, Loops_Rnea_Stewart, &stewart);
BENCHMARK_CAPTURE(followingDynamics, Loops_RneaFollowing_Delta, &delta, 0.2, 0.4);
BENCHMARK_CAPTURE(followingDynamics, Loops_RneaFollowing_Stewart, &stewart, 0.86, 0.05);

}  // namespace modyn::bench
