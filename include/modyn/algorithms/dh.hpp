#pragma once
// Standard Denavit-Hartenberg parameters of the serial chain that moves one
// frame of a Model, extracted from the model's geometry at q = 0, so that the
// same robot can be evaluated in the D-H formulation and in the model's own
// (product-of-exponentials-like) formulation and the two compared.
//
//   world_T_tool(q) = base * A_1(q_1) * ... * A_n(q_n) * tool
//   A_k = Rz(theta_k) Tz(d_k) Tx(a_k) Rx(alpha_k)
//   revolute:  theta_k = q_k + theta_offset_k;  prismatic: d_k = q_k + d_offset_k
//
// Frame k-1 has its z axis on the axis of joint k (oriented like the joint
// axis). x_k lies on the common normal of the axes of joints k and k+1; for
// parallel axes the normal through the origin of frame k-1 is taken (d_k = 0),
// for intersecting axes x_k = z_{k-1} x z_k. The last frame is frame n-1
// rotated by joint n (a_n = alpha_n = 0), and `tool` carries the rest.
// Every serial chain of revolute and prismatic joints admits these parameters.
#include <vector>

#include "modyn/algorithms/kinematics.hpp"

namespace modyn {

struct DhJoint {
  double theta = 0.0;  // theta offset (revolute) or constant theta (prismatic), rad
  double d = 0.0;      // d offset (prismatic) or constant d (revolute), m
  double a = 0.0;      // link length, m
  double alpha = 0.0;  // link twist, rad
  bool prismatic = false;
};

struct DhChain {
  Transform base;               // world_T_frame0
  std::vector<DhJoint> joints;  // one per chain coordinate, root first
  Transform tool;               // frame_n_T_tool

  bool empty() const { return joints.empty(); }
  int size() const { return static_cast<int>(joints.size()); }
  // world_T_tool for chain coordinates x (size() entries).
  Transform pose(const double* x) const;
  // world_T_tool and the world-aligned tool Jacobian (6 x size(), rows vx vy vz
  // wx wy wz). J must have size() columns; nothing allocates.
  void poseAndJacobian(const double* x, Transform& T, Matrix6X& J) const;
};

// D-H parameters of the joints on the path from the world to `frame`, in model
// order. Throws ArgumentError when a joint on the path is neither revolute nor
// prismatic (free-flyer, screw) or no joint moves the frame.
DhChain dhFromModel(const Model& model, int frame);

// Bodies whose joints move `frame` (joints with at least one coordinate on the
// path from the world), root first.
std::vector<int> chainJoints(const Model& model, int frame);

}  // namespace modyn
