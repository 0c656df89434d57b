// Kinematic parameter Jacobian. Every parameter of the joint into body i moves
// the whole subtree of i rigidly: a translation of the joint frame, a rotation
// about its origin, or (axis) a change of the joint motion X_J(q) itself.
#include "modyn/algorithms/parameter_jacobian.hpp"
#include "closure/tree_coordinates.hpp"
#include "compile/model_joints.hpp"

namespace modyn {

Eigen::Matrix<double, 6, 3> frameParameterJacobian(const Model& model, const Data& data,
                                                   ConstVectorRef q, int frame, int body,
                                                   KinematicParameter kind) {
  checkData(model, data);
  checkFrame(model, frame, "frameParameterJacobian");
  checkConfiguration(model, q);
  if (body < 1 || body >= model.nbodies)
    throw ArgumentError("frameParameterJacobian: body must be in 1.." +
                        std::to_string(model.nbodies - 1));
  Eigen::Matrix<double, 6, 3> J = Eigen::Matrix<double, 6, 3>::Zero();
  const Frame& f = model.frames.at(static_cast<size_t>(frame));
  bool supports = false;
  for (int s = f.body; s > 0; s = model.parent[s]) supports |= s == body;
  if (!supports) return J;

  const Vector3 pf = data.oMi[f.body].act(f.placement.p);
  const Transform& parent = data.oMi[model.parent[body]];
  const Matrix3 RJ = parent.R * model.placement[body].R;  // joint frame axes in the world
  switch (kind) {
    case KinematicParameter::Translation:
      J.topRows<3>() = parent.R;
      return J;
    case KinematicParameter::Rotation: {
      const Vector3 oJ = parent.act(model.placement[body].p);
      J.topRows<3>() = -skew(pf - oJ) * RJ;
      J.bottomRows<3>() = RJ;
      return J;
    }
    case KinematicParameter::Axis: {
      const JointType t = model.joint_type[body];
      const double qi = nqOf(t) == 1 ? detail::treeCoordinate(model, data, q, body) : 0.0;
      const Vector3& a = model.axis[body];
      Matrix3 dw = Matrix3::Zero(),
              dp = Matrix3::Zero();  // joint-frame rotation and translation per d
      switch (family(t)) {
        case JointFamily::None:
        case JointFamily::Free:
        case JointFamily::Spherical:
          return J;  // no axis
        case JointFamily::Revolute:
          dw = leftJacobianSO3(a * qi) * qi;
          break;
        case JointFamily::Prismatic:
          dp = Matrix3::Identity() * qi;
          break;
        case JointFamily::Screw:
          dw = leftJacobianSO3(a * qi) * qi;
          dp = Matrix3::Identity() * (model.pitch[body] * qi);
          break;
      }
      // Rotation about the body origin (where the joint motion has taken it), then translation.
      const Matrix3 W = RJ * dw;
      J.topRows<3>() = -skew(pf - data.oMi[body].p) * W + RJ * dp;
      J.bottomRows<3>() = W;
      return J;
    }
  }
  return J;
}

const Matrix6X& frameKinematicParameterJacobian(const Model& model, Data& data, ConstVectorRef q,
                                                int frame) {
  checkData(model, data);
  checkFrame(model, frame, "frameKinematicParameterJacobian");
  forwardKinematics(model, data, q);
  data.Jparam.setZero();
  const int fb = model.frames.at(static_cast<size_t>(frame)).body;
  for (int i = fb; i > 0; i = model.parent[i]) {
    const int c = 9 * (i - 1);
    data.Jparam.middleCols<3>(c) =
        frameParameterJacobian(model, data, q, frame, i, KinematicParameter::Translation);
    data.Jparam.middleCols<3>(c + 3) =
        frameParameterJacobian(model, data, q, frame, i, KinematicParameter::Rotation);
    data.Jparam.middleCols<3>(c + 6) =
        frameParameterJacobian(model, data, q, frame, i, KinematicParameter::Axis);
  }
  return data.Jparam;
}

}  // namespace modyn
