// Uses the installed library: a planar two-link arm built from components,
// checked against the closed-form forward kinematics and Jacobian.
#include <cmath>
#include <cstdio>

#include <modyn/modyn.hpp>

int main() {
  using namespace modyn;
  const double l1 = 0.7, l2 = 0.4;
  Base base;
  RevoluteJoint r1(Axis::Z, "r1");
  Link link1(Transform::Translation({l1, 0, 0}), 1.0, {l1 / 2, 0, 0}, Matrix3::Identity() * 0.01,
             "link1");
  RevoluteJoint r2(Axis::Z, "r2");
  Link link2(Transform::Translation({l2, 0, 0}), 0.5, {l2 / 2, 0, 0}, Matrix3::Identity() * 0.01,
             "link2");
  connect(base.frame_b, r1.frame_a);
  connect(r1.frame_b, link1.frame_a);
  connect(link1.frame_b, r2.frame_a);
  connect(r2.frame_b, link2.frame_a);
  Manipulator robot("planar");
  connect(robot, base);
  robot.init();

  // A link's named frame is its frame_b: for link2, the tip of the arm.
  const VectorX q = (VectorX(2) << 0.3, -1.1).finished();
  robot.do_position(q);
  const Vector3 tip = robot.framePose("link2").p;
  const double x = l1 * std::cos(q(0)) + l2 * std::cos(q(0) + q(1));
  const double y = l1 * std::sin(q(0)) + l2 * std::sin(q(0) + q(1));
  const double err_pose = std::hypot(tip.x() - x, tip.y() - y) + std::abs(tip.z());

  // Tip Jacobian: columns (-y, x) and (-l2 sin(q1+q2), l2 cos(q1+q2)); both
  // angular rates about world z.
  const Matrix6X& J = robot.do_Jacobian(q, "link2");
  Matrix6X expected = Matrix6X::Zero(6, 2);
  expected.col(0) << -y, x, 0, 0, 0, 1;
  expected.col(1) << -l2 * std::sin(q(0) + q(1)), l2 * std::cos(q(0) + q(1)), 0, 0, 0, 1;
  const double err_jac = (J - expected).cwiseAbs().maxCoeff();
  std::printf("modyn consumer: dof %d, tip (%.6f, %.6f), pose error %.3g, Jacobian error %.3g\n",
              robot.model().nv, tip.x(), tip.y(), err_pose, err_jac);
  return err_pose < 1e-12 && err_jac < 1e-12 ? 0 : 1;
}
