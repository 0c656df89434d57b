#pragma once
// The 4-axis palletizer of models/palletizer.yaml written in C++ (the file has
// the description of the mechanism, its dimensions and masses): the primary
// chain R1 (z), R2 (y), R3 (y), R4 (y, dependent), R5 (z), and the elbow plate
// on R6 (y, dependent), tied by two connecting rods into two parallelograms
// that keep the flange parallel to the ground.
#include <limits>
#include <memory>

#include "modyn/modyn.hpp"

namespace modyn::examples {

inline std::unique_ptr<Manipulator> buildPalletizer() {
  auto robot = std::make_unique<Manipulator>("palletizer");
  auto inertia = [](double ixx, double iyy, double izz) -> Matrix3 {
    return Vector3(ixx, iyy, izz).asDiagonal();
  };
  auto limits = [](double lo, double hi, double vel, double eff) {
    return JointLimits{lo, hi, vel, eff};
  };

  auto& base = robot->add<Base>("base");
  auto& r1 = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "R1");
  r1.setLimits(limits(-3.14, 3.14, 2.1, 9000));
  auto& turret =
      robot->add<Link>(Transform::Translation({0.35, 0, 0.75}),
                       MassProperties{350.0, {0.10, 0, 0.40}, inertia(38.0, 42.0, 30.0)}, "turret");
  turret.addPort("rod_pivot", Transform::Translation({0.05, 0, 0.75}));
  auto& r2 = robot->add<RevoluteJoint>(Axis::Y, DRIVEN, "R2");
  r2.setLimits(limits(-0.9, 0.9, 2.0, 12000));
  auto& lower_arm =
      robot->add<Link>(Transform::Translation({0, 0, 1.25}),
                       MassProperties{90.0, {0, 0, 0.625}, inertia(12.0, 12.0, 0.6)}, "lower_arm");
  auto& r3 = robot->add<RevoluteJoint>(Axis::Y, DRIVEN, "R3");
  r3.setLimits(limits(-0.9, 0.9, 2.0, 8000));
  auto& upper_arm =
      robot->add<Link>(Transform::Translation({1.40, 0, 0}),
                       MassProperties{70.0, {0.60, 0, 0}, inertia(0.5, 11.5, 11.5)}, "upper_arm");
  auto& r6 = robot->add<RevoluteJoint>(Axis::Y, DEPENDENT, "R6");
  auto& plate =
      robot->add<Link>(Transform::Translation({-0.30, 0, 0}),
                       MassProperties{12.0, {-0.10, 0, 0.08}, inertia(0.15, 0.20, 0.10)}, "plate");
  plate.addPort("upper_pivot", Transform::Translation({0, 0, 0.25}));
  auto& r4 = robot->add<RevoluteJoint>(Axis::Y, DEPENDENT, "R4");
  r4.setLimits(limits(-1.3, 1.3, std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::infinity()));  // the R2 + R3 stop
  auto& wrist =
      robot->add<Link>(Transform::Translation({0, 0, -0.25}),
                       MassProperties{25.0, {0, 0, -0.10}, inertia(0.30, 0.30, 0.20)}, "wrist");
  wrist.addPort("rod_pivot", Transform::Translation({0, 0, 0.25}));
  auto& r5 = robot->add<RevoluteJoint>(Axis::Z, DRIVEN, "R5");
  r5.setLimits(limits(-6.28, 6.28, 5.0, 1500));
  auto& flange =
      robot->add<Link>(Transform::Identity(),
                       MassProperties{8.0, {0, 0, -0.05}, inertia(0.05, 0.05, 0.08)}, "flange");
  auto& lower_rod =
      robot->add<ConnectingRod>(0.0, 10.0, "lower_rod");  // length from the zero pose: 1.25
  auto& upper_rod = robot->add<ConnectingRod>(0.0, 8.0, "upper_rod");  // 1.40

  connect(base.frame_b, r1.frame_a);
  connect(r1.frame_b, turret.frame_a);
  connect(turret.frame_b, r2.frame_a);
  connect(r2.frame_b, lower_arm.frame_a);
  connect(lower_arm.frame_b, r3.frame_a);
  connect(r3.frame_b, upper_arm.frame_a);
  connect(upper_arm.frame_b, r4.frame_a);
  connect(r4.frame_b, wrist.frame_a);
  connect(wrist.frame_b, r5.frame_a);
  connect(r5.frame_b, flange.frame_a);
  connect(lower_arm.frame_b, r6.frame_a);
  connect(r6.frame_b, plate.frame_a);
  connect(turret.port("rod_pivot"), lower_rod.frame_a1);
  connect(plate.frame_b, lower_rod.frame_a2);
  connect(plate.port("upper_pivot"), upper_rod.frame_a1);
  connect(wrist.port("rod_pivot"), upper_rod.frame_a2);
  connect(*robot, base);
  robot->init();
  return robot;
}

}  // namespace modyn::examples
