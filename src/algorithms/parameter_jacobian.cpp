// Kinematic parameter Jacobian. Every parameter of the joint into body i moves
// the whole subtree of i rigidly: a translation of the joint frame, a rotation
// about its origin, or (axis) a change of the joint motion X_J(q) itself.
#include "modyn/algorithms/parameter_jacobian.hpp"
#include "closure/constraint_rows.hpp"
#include "closure/loop_closure.hpp"
#include "closure/tree_coordinates.hpp"
#include "compile/model_joints.hpp"
#include "modyn/algorithms/jacobian.hpp"

namespace modyn {

namespace {

// Sensitivity (6 x 3, world-aligned twist at pf) of the world point pf moving
// with body `point_body` to the parameters `kind` of body `body`.
Eigen::Matrix<double, 6, 3> pointSensitivity(const Model& model, const Data& data, ConstVectorRef q,
                                             int point_body, const Vector3& pf, int body,
                                             KinematicParameter kind) {
  Eigen::Matrix<double, 6, 3> J = Eigen::Matrix<double, 6, 3>::Zero();
  bool supports = false;
  for (int s = point_body; s > 0; s = model.parent[s]) supports |= s == body;
  if (!supports) return J;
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

// Through the loops: a parameter also moves the rods' ends, and the
// dependent coordinates re-solve, K_dep dq_dep = -dPhi/dp (the independent
// ones held), which moves the frame by J_tree,dep dq_dep.
void addLoopTerms(const Model& model, Data& data, ConstVectorRef q, int frame) {
  detail::loopConstraintRows(model, data);  // the poses of forwardKinematics(q)
  data.lu_loops.compute(data.K_dep);
  data.Phi_param.setZero();
  for (const LoopClosure& l : model.loops) {
    Vector3 pa, pb;
    const detail::ElementRows r = detail::elementRows(l, data, pa, pb);
    for (int side = 0; side < 2; ++side) {
      const int end = side == 0 ? l.body_a : l.body_b;
      const Vector3& p = side == 0 ? pa : pb;
      const double sign = side == 0 ? 1.0 : -1.0;
      for (int i = end; i > 0; i = model.parent[i])
        for (int kind = 0; kind < 3; ++kind) {
          const Eigen::Matrix<double, 6, 3> dp =
              pointSensitivity(model, data, q, end, p, i, static_cast<KinematicParameter>(kind));
          for (int c = 0; c < r.n; ++c)
            data.Phi_param.block<1, 3>(l.row + c, 9 * (i - 1) + 3 * kind) +=
                sign * (r.lin[c].transpose() * dp.topRows<3>() +
                        r.ang[c].transpose() * dp.bottomRows<3>());
        }
    }
  }
  data.dq_param = data.lu_loops.solve(data.Phi_param);
  frameJacobian(model, data, frame, ReferenceFrame::WorldAligned);  // data.J_tree: tree columns
  detail::forEachDependentColumn(model, [&](Eigen::Index j, int v) {
    data.Jparam.noalias() -= data.J_tree.col(v) * data.dq_param.row(j);
  });
}

}  // namespace

Eigen::Matrix<double, 6, 3> frameParameterJacobian(const Model& model, const Data& data,
                                                   ConstVectorRef q, int frame, int body,
                                                   KinematicParameter kind) {
  checkData(model, data);
  checkFrame(model, frame, "frameParameterJacobian");
  checkConfiguration(model, q);
  if (body < 1 || body >= model.nbodies)
    throw ArgumentError("frameParameterJacobian: body must be in 1.." +
                        std::to_string(model.nbodies - 1));
  const Frame& f = model.frames.at(static_cast<size_t>(frame));
  return pointSensitivity(model, data, q, f.body, data.oMi[f.body].act(f.placement.p), body, kind);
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
  if (!model.loops.empty()) addLoopTerms(model, data, q, frame);
  return data.Jparam;
}

}  // namespace modyn
