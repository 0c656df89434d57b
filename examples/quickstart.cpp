// The README's example: a two-joint arm from components, forward kinematics and
// the tool Jacobian.
#include <iostream>

#include "modyn/modyn.hpp"

int main() {
  using namespace modyn;
  Base base;
  RevoluteJoint r1(Axis::Z, "r1");
  Link upper(Transform::Translation({0.5, 0, 0}),                            // frame_b in frame_a
             MassProperties{2.0, {0.25, 0, 0}, Matrix3::Identity() * 0.01},  // in frame_a
             "upper");
  RevoluteJoint r2(Axis::Z, "r2");
  Link tool(Transform::Translation({0.3, 0, 0}),
            MassProperties{0.5, {0.15, 0, 0}, Matrix3::Identity() * 1e-3}, "tool");
  connect(base.frame_b, r1.frame_a);
  connect(r1.frame_b, upper.frame_a);
  connect(upper.frame_b, r2.frame_a);
  connect(r2.frame_b, tool.frame_a);

  Manipulator robot("two_link");
  connect(robot, base);
  robot.init();  // compile: the flat Model and its Data workspace

  const Model& model = robot.model();
  Data& data = robot.data();
  const int frame = model.frameId("tool");  // a Link's frame is its frame_b
  VectorX q(model.nq);
  q << 0.3, -0.5;
  forwardKinematics(model, data, q);                              // data.oMi
  const Transform& T = updateFramePlacement(model, data, frame);  // data.oMf[frame]
  const Matrix6X& J = frameJacobian(model, data, frame);          // rows vx vy vz wx wy wz
  std::cout << "tool position: " << T.p.transpose() << "\nJacobian:\n" << J << "\n";
}
