// Re-initialisation: a 6-axis robot built from components in code, whose
// payload Body is swapped for two more joints and a tool (and back), followed
// by init() each time.
#include <benchmark/benchmark.h>

#include "bench_common.hpp"
#include "modyn/modyn.hpp"

namespace modyn::bench {

namespace {

MassProperties mass(double m, const Vector3& com) {
  return {m, com, Vector3(0.02, 0.02, 0.01).asDiagonal() * m};
}

// A UR-like arm: z, y, y, y, z, y axes, links offset along z / y.
struct SixAxis {
  Base base;
  RevoluteJoint r1{Axis::Z, "r1"}, r2{Axis::Y, "r2"}, r3{Axis::Y, "r3"}, r4{Axis::Y, "r4"}, r5{Axis::Z, "r5"},
      r6{Axis::Y, "r6"};
  Link l1{Transform::Translation({0, 0.14, 0.09}), mass(3.7, {0, 0, 0.05}), "l1"};
  Link l2{Transform::Translation({0, -0.12, 0.425}), mass(8.4, {0, 0, 0.2}), "l2"};
  Link l3{Transform::Translation({0, 0, 0.39}), mass(2.3, {0, 0, 0.2}), "l3"};
  Link l4{Transform::Translation({0, 0.093, 0}), mass(1.2, {0, 0.05, 0}), "l4"};
  Link l5{Transform::Translation({0, 0, 0.095}), mass(1.2, {0, 0, 0.05}), "l5"};
  Link l6{Transform::Translation({0, 0.082, 0}), mass(0.19, {0, 0.04, 0}), "l6"};
  Body payload{mass(1.5, {0, 0.05, 0}), "payload"};
  // The extension that replaces the payload.
  RevoluteJoint r7{Axis::Y, "r7"}, r8{Axis::Z, "r8"};
  Link l7{Transform::Translation({0, 0.1, 0}), mass(0.8, {0, 0.05, 0}), "l7"};
  Link l8{Transform::Translation({0, 0, 0.08}), mass(0.5, {0, 0, 0.04}), "l8"};
  Body tool{mass(0.6, {0, 0, 0.05}), "tool"};
  Manipulator robot{"six_axis"};
  bool extended = false;

  SixAxis() {
    Connector* prev = &base.frame_b;
    RevoluteJoint* joints[] = {&r1, &r2, &r3, &r4, &r5, &r6};
    Link* links[] = {&l1, &l2, &l3, &l4, &l5, &l6};
    for (int k = 0; k < 6; ++k) {
      connect(*prev, joints[k]->frame_a);
      connect(joints[k]->frame_b, links[k]->frame_a);
      prev = &links[k]->frame_b;
    }
    connect(l6.frame_b, payload.frame_a);
    connect(r7.frame_b, l7.frame_a);
    connect(l7.frame_b, r8.frame_a);
    connect(r8.frame_b, l8.frame_a);
    connect(l8.frame_b, tool.frame_a);
    connect(robot, base);
    robot.init();
  }

  // Swap payload <-> (r7, l7, r8, l8, tool) and re-initialise.
  void toggle() {
    if (extended) {
      disconnect(l6.frame_b, r7.frame_a);
      connect(l6.frame_b, payload.frame_a);
    } else {
      disconnect(l6.frame_b, payload.frame_a);
      connect(l6.frame_b, r7.frame_a);
    }
    extended = !extended;
    robot.init();
  }
};

void reconfigureInit(benchmark::State& state) {
  SixAxis arm;
  for (auto _ : state) {
    arm.toggle();
    benchmark::DoNotOptimize(&arm.robot.model());
  }
  // Both configurations compile to the expected size.
  arm.toggle();
  const int a = arm.robot.model().nv;
  arm.toggle();
  const int b = arm.robot.model().nv;
  if (a + b != 14) state.SkipWithError("reconfiguration did not give 6 and 8 joints");
}

void initOnly(benchmark::State& state) {
  SixAxis arm;
  for (auto _ : state) {
    arm.robot.init();
    benchmark::DoNotOptimize(&arm.robot.model());
  }
}

}  // namespace

void registerModynReinit() {
  benchmark::RegisterBenchmark("Reinit/six_axis/modyn_swap_payload_for_2_joints+tool+init", reconfigureInit);
  benchmark::RegisterBenchmark("Reinit/six_axis/modyn_init_only", initOnly);
}

}  // namespace modyn::bench
