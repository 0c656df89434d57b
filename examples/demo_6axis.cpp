// A 6-axis arm with UR5 geometry written directly in C++ components: a Base,
// six RevoluteJoints and Links (each Link carries the offset to the next joint
// and its mass properties), joined with connect(), owned by a Manipulator and
// compiled by init(). Then forward kinematics and the tool Jacobian at a few
// configurations, with the Jacobian checked against finite differences.
//
// Offsets and masses are those of the UR5 URDF (ur_description); inertia
// tensors are approximated as solid cylinders.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "modyn/modyn.hpp"

using namespace modyn;

namespace {

constexpr double pi = std::numbers::pi;

// Mass properties of a solid cylinder of radius r and length h, centre of mass
// at `com`, cylinder axis along z.
MassProperties cylinder(double m, double r, double h, const Vector3& com) {
  const double transverse = m * (3 * r * r + h * h) / 12.0;
  return {m, com, Eigen::Vector3d(transverse, transverse, 0.5 * m * r * r).asDiagonal()};
}

Transform xyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  return Transform::FromXyzRpy({x, y, z}, {roll, pitch, yaw});
}

void printPose(const Transform& T) {
  const Vector3 rpy = rpyFromRotation(T.R);
  std::printf("  tool position [m]   % .6f % .6f % .6f\n", T.p.x(), T.p.y(), T.p.z());
  std::printf("  tool rpy [rad]      % .6f % .6f % .6f\n", rpy.x(), rpy.y(), rpy.z());
  std::printf("  world_T_tool\n");
  const Matrix4 M = T.matrix();
  for (int r = 0; r < 4; ++r)
    std::printf("    [% .6f % .6f % .6f % .6f]\n", M(r, 0), M(r, 1), M(r, 2), M(r, 3));
}

void printJacobian(const Matrix6X& J) {
  static const char* const rows[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  std::printf("  tool Jacobian (world-aligned, at the tool origin)\n");
  std::printf("         ");
  for (int c = 0; c < J.cols(); ++c) std::printf("       q%d", c + 1);
  std::printf("\n");
  for (int r = 0; r < 6; ++r) {
    std::printf("    %s  ", rows[r]);
    for (int c = 0; c < J.cols(); ++c) std::printf(" % .5f", J(r, c));
    std::printf("\n");
  }
}

// Largest difference between J and central finite differences of the tool pose.
double finiteDifferenceError(const Model& model, const VectorX& q, int tool, const Matrix6X& J) {
  Data data(model);
  const double h = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < model.nv; ++k) {
    VectorX dq = VectorX::Zero(model.nv);
    dq(k) = h;
    const Transform Tp = framePlacement(model, data, q + dq, tool);
    const Transform Tm = framePlacement(model, data, q - dq, tool);
    Vector6 col;
    col.head<3>() = (Tp.p - Tm.p) / (2 * h);
    col.tail<3>() = logSO3(Tp.R * Tm.R.transpose()) / (2 * h);
    worst = std::max(worst, (col - J.col(k)).cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace

int main() {
  // --- describe: components and connections ---
  Manipulator robot("ur5_like");
  auto& base = robot.add<Base>("base");
  auto& base_link = robot.add<Link>(xyzRpy(0, 0, 0.089159, 0, 0, 0),
                                    cylinder(4.0, 0.06, 0.05, {0, 0, 0}), "base_link");
  auto& shoulder_pan = robot.add<RevoluteJoint>(Axis::Z, "shoulder_pan");
  auto& shoulder_link = robot.add<Link>(xyzRpy(0, 0.13585, 0, 0, pi / 2, 0),
                                        cylinder(3.7, 0.06, 0.15, {0, 0, 0}), "shoulder_link");
  auto& shoulder_lift = robot.add<RevoluteJoint>(Axis::Y, "shoulder_lift");
  auto& upper_arm = robot.add<Link>(xyzRpy(0, -0.1197, 0.425, 0, 0, 0),
                                    cylinder(8.393, 0.06, 0.425, {0, 0, 0.28}), "upper_arm");
  auto& elbow = robot.add<RevoluteJoint>(Axis::Y, "elbow");
  auto& forearm = robot.add<Link>(xyzRpy(0, 0, 0.39225, 0, pi / 2, 0),
                                  cylinder(2.275, 0.05, 0.39225, {0, 0, 0.25}), "forearm");
  auto& wrist_1 = robot.add<RevoluteJoint>(Axis::Y, "wrist_1");
  auto& wrist_1_link = robot.add<Link>(xyzRpy(0, 0.093, 0, 0, 0, 0),
                                       cylinder(1.219, 0.04, 0.12, {0, 0, 0}), "wrist_1_link");
  auto& wrist_2 = robot.add<RevoluteJoint>(Axis::Z, "wrist_2");
  auto& wrist_2_link = robot.add<Link>(xyzRpy(0, 0, 0.09465, 0, 0, 0),
                                       cylinder(1.219, 0.04, 0.12, {0, 0, 0}), "wrist_2_link");
  auto& wrist_3 = robot.add<RevoluteJoint>(Axis::Y, "wrist_3");
  // The flange: 0.0823 m along y, tool z axis turned onto the flange normal.
  // A Link's own frame is its frame_b, so the frame "tool" is the tool flange.
  auto& tool = robot.add<Link>(xyzRpy(0, 0.0823, 0, -pi / 2, 0, 0),
                               cylinder(0.1879, 0.04, 0.03, {0, 0.07, 0}), "tool");

  connect(base.frame_b, base_link.frame_a);
  connect(base_link.frame_b, shoulder_pan.frame_a);
  connect(shoulder_pan.frame_b, shoulder_link.frame_a);
  connect(shoulder_link.frame_b, shoulder_lift.frame_a);
  connect(shoulder_lift.frame_b, upper_arm.frame_a);
  connect(upper_arm.frame_b, elbow.frame_a);
  connect(elbow.frame_b, forearm.frame_a);
  connect(forearm.frame_b, wrist_1.frame_a);
  connect(wrist_1.frame_b, wrist_1_link.frame_a);
  connect(wrist_1_link.frame_b, wrist_2.frame_a);
  connect(wrist_2.frame_b, wrist_2_link.frame_a);
  connect(wrist_2_link.frame_b, wrist_3.frame_a);
  connect(wrist_3.frame_b, tool.frame_a);
  connect(robot, base);

  // --- compile: the flat Model and its Data workspace ---
  robot.init();
  const Model& model = robot.model();
  std::printf("modyn demo: '%s', %d dof, %d moving bodies, total mass %.4f kg\n", model.name.c_str(),
              model.nv, model.nbodies - 1, model.totalMass());
  std::printf("joints in model order:");
  for (const std::string& n : model.jointNamesInOrder()) std::printf(" %s", n.c_str());
  std::printf("\n");

  // --- evaluate: forward kinematics and the tool Jacobian ---
  const VectorX configurations[] = {
      VectorX::Zero(6),
      (VectorX(6) << 0.0, -pi / 2, 0.0, -pi / 2, 0.0, 0.0).finished(),
      (VectorX(6) << 0.4, -1.1, 1.3, -0.6, 0.9, 0.2).finished(),
  };
  const int tool_frame = model.frameId("tool");
  double worst = 0.0;
  for (const VectorX& q : configurations) {
    std::printf("\nq [rad] = [");
    for (int i = 0; i < q.size(); ++i) std::printf("%s%.4f", i ? ", " : "", q(i));
    std::printf("]\n");
    robot.do_position(q);  // forward kinematics of every body and frame
    printPose(robot.framePose("tool"));
    const Matrix6X& J = robot.do_Jacobian(q, "tool");
    printJacobian(J);
    const double err = finiteDifferenceError(model, q, tool_frame, J);
    std::printf("  Jacobian vs central finite differences: max |difference| %.2e\n", err);
    worst = std::max(worst, err);
  }
  // A wrong Jacobian makes the demo fail (it also runs as a test).
  return worst < 1e-7 ? 0 : 1;
}
