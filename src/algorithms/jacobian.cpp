#include "modyn/algorithms/jacobian.hpp"

#include "closure/tree_coordinates.hpp"
#include "compile/model_joints.hpp"

namespace modyn {

const Matrix6X& frameJacobian(const Model& model, Data& data, int frame, ReferenceFrame rf) {
  checkData(model, data);
  checkFrame(model, frame, "frameJacobian");
  const Frame& f = model.frames[frame];
  const Transform& oMf = updateFramePlacement(model, data, frame);
  const bool coupled = model.hasCouplings();
  Matrix6X& J = coupled ? data.J_tree : data.J;  // columns over the tree coordinates
  J.setZero();
  // Column of joint dof k of body i: its unit motion in world axes, taken to
  // the frame origin (WorldAligned), the world origin (World) or frame axes (Local).
  for (int i = f.body; i > 0; i = model.parent[i]) {
    const Transform& oMi = data.oMi[i];
    for (int k = 0; k < model.nv_joint[i]; ++k) {
      const Motion S = detail::jointAxisMotion(model, i, k);
      const Vector3 w = oMi.R * S.w;
      Vector3 v = oMi.R * S.v + w.cross(oMf.p - oMi.p);
      const int col = model.idx_v[i] + k;
      switch (rf) {
        case ReferenceFrame::WorldAligned:
          J.col(col) << v, w;
          break;
        case ReferenceFrame::Local:
          J.col(col) << oMf.R.transpose() * v, oMf.R.transpose() * w;
          break;
        case ReferenceFrame::World:
          v += oMf.p.cross(w);
          J.col(col) << v, w;
          break;
      }
    }
  }
  if (coupled) detail::foldColumns(model, data, data.J_tree, data.J);
  return data.J;
}

const Matrix6X& computeFrameJacobian(const Model& model, Data& data, ConstVectorRef q, int frame,
                                     ReferenceFrame rf) {
  checkData(model, data);
  checkFrame(model, frame, "computeFrameJacobian");
  framePlacement(model, data, q, frame);
  return frameJacobian(model, data, frame, rf);
}

Motion frameAccelerationBias(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                             int frame, ReferenceFrame rf) {
  checkData(model, data);
  checkFrame(model, frame, "frameAccelerationBias");
  checkVelocity(model, v);
  // Zero independent accelerations; a loop's dependent joints still accelerate
  // (their velocity term), which forwardKinematics includes.
  data.ddq.setZero();
  forwardKinematics(model, data, q, v, data.ddq);
  return frameClassicalAcceleration(model, data, frame, rf);
}

}  // namespace modyn
