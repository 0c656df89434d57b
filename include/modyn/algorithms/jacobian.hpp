#pragma once
// Frame Jacobians J (6 x nv): [v; w] of a frame = J * qdot, rows vx vy vz wx wy wz.
#include "modyn/algorithms/kinematics.hpp"

namespace modyn {

// Jacobian of `frame` from the poses in data.oMi (run forwardKinematics first).
// Fills and returns data.J; columns of joints not supporting the frame are zero.
const Matrix6X& frameJacobian(const Model& model, Data& data, int frame,
                              ReferenceFrame rf = ReferenceFrame::WorldAligned);
// Partial forward kinematics up to `frame`, then its Jacobian.
const Matrix6X& computeFrameJacobian(const Model& model, Data& data, ConstVectorRef q, int frame,
                                     ReferenceFrame rf = ReferenceFrame::WorldAligned);
// Classical acceleration bias dJ/dt * qdot of `frame` (world-aligned or local):
// the frame's classical acceleration at zero joint acceleration. Runs
// forwardKinematics(q, v, 0) and so overwrites data.oMi, data.v, data.a.
Motion frameAccelerationBias(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                             int frame, ReferenceFrame rf = ReferenceFrame::WorldAligned);

}  // namespace modyn
