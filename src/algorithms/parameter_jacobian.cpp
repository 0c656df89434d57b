// Kinematic parameter Jacobian. Every parameter of the joint into body i moves
// the whole subtree of i rigidly: a translation of the joint frame, a rotation
// about its origin, or (axis) a change of the joint motion X_J(q) itself. Per
// component, a placement moves rigidly what hangs below the component's
// frame_b in the description (Model::node_parent), which may be only part of
// a merged body.
#include "modyn/algorithms/parameter_jacobian.hpp"
#include "closure/constraint_rows.hpp"
#include "closure/loop_closure.hpp"
#include "closure/tree_coordinates.hpp"
#include "compile/model_joints.hpp"
#include "modyn/algorithms/jacobian.hpp"

namespace modyn {

namespace {

// Whether body `body` is on the path from `point_body` to the root (so that
// its joint and placement move a point fixed to `point_body`).
bool pointMovesWith(const Model& model, int point_body, int body) {
  for (int s = point_body; s > 0; s = model.parent[s])
    if (s == body) return true;
  return false;
}

// Sensitivity (6 x 3, world-aligned twist at pf) of the world point pf moving
// with body `point_body` to the parameters `kind` of body `body`.
// For the axis, `offset` is the joint's offset folded into its placement
// (Joint::setOffset): the axis change acts on X_J(q + offset).
Eigen::Matrix<double, 6, 3> pointSensitivity(const Model& model, const Data& data, ConstVectorRef q,
                                             int point_body, const Vector3& pf, int body,
                                             KinematicParameter kind, double offset = 0.0) {
  Eigen::Matrix<double, 6, 3> J = Eigen::Matrix<double, 6, 3>::Zero();
  if (!pointMovesWith(model, point_body, body)) return J;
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
      const double qi =
          (nqOf(t) == 1 ? detail::treeCoordinate(model, data, q, body) : 0.0) + offset;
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
      // The joint frame before the offset's rotation (prismatic: the same axes).
      const Matrix3 R0 = family(t) == JointFamily::Prismatic || offset == 0.0
                             ? RJ
                             : Matrix3(RJ * expSO3(-offset * a));
      // Rotation about the body origin (where the joint motion has taken it), then translation.
      const Matrix3 W = R0 * dw;
      J.topRows<3>() = -skew(pf - data.oMi[body].p) * W + R0 * dp;
      J.bottomRows<3>() = W;
      return J;
    }
  }
  return J;
}

// Sensitivity (6 x ncols, world-aligned twist at pw) of the world point pw,
// fixed to body `point_body` below node `point_node`, to the parameters of
// component p (Model::component_parameters), into the left columns of J.
void componentPointSensitivity(const Model& model, const Data& data, ConstVectorRef q,
                               const ComponentParameter& p, int point_body, int point_node,
                               const Vector3& pw, Matrix6& J) {
  J.setZero();
  switch (p.kind) {
    case ComponentParameterKind::Placement: {
      if (!model.nodeBelow(point_node, p.node)) return;
      const Transform a = data.oMi[p.body] * p.frame_a;  // world_T_frame_a
      const Transform b = a * p.placement;               // world_T_frame_b
      J.block<3, 3>(0, 0) = a.R;
      J.block<3, 3>(0, 3) = -skew(pw - b.p) * b.R;
      J.block<3, 3>(3, 3) = b.R;
      return;
    }
    case ComponentParameterKind::Axis: {
      Eigen::Matrix<double, 3, 2> U;
      U << p.u1, p.u2;
      J.leftCols<2>() = pointSensitivity(model, data, q, point_body, pw, p.body,
                                         KinematicParameter::Axis, p.offset) *
                        U;
      return;
    }
    case ComponentParameterKind::Offset: {
      // The joint's own motion, as a unit rate of its coordinate.
      if (!pointMovesWith(model, point_body, p.body)) return;
      const Transform& X = data.oMi[p.body];
      const Vector3 a = X.R * model.axis[p.body];
      const JointFamily f = family(model.joint_type[p.body]);
      if (f == JointFamily::Revolute || f == JointFamily::Screw) {
        J.block<3, 1>(0, 0) = a.cross(pw - X.p);
        J.block<3, 1>(3, 0) = a;
      }
      if (f == JointFamily::Prismatic) J.block<3, 1>(0, 0) = a;
      if (f == JointFamily::Screw) J.block<3, 1>(0, 0) += model.pitch[p.body] * a;
      return;
    }
    case ComponentParameterKind::Length:
      return;  // moves nothing by itself: through the loop only
  }
}

// Through the loops: a parameter also moves the rods' ends (Phi: the rods'
// residual |p_a - p_b| - L per parameter, filled by the caller), and the
// dependent coordinates re-solve, K_dep dq_dep = -Phi (the independent ones
// held), which moves the frame by J_tree,dep dq_dep.
void addLoopResolve(const Model& model, Data& data, int frame, MatrixX& Phi, MatrixX& dq,
                    Matrix6X& Jp) {
  data.lu_loops.compute(data.K_dep);
  // The kept constraints' rows first (ascending, so in place): a redundant
  // constraint moves with them.
  detail::forEachKeptRow(model, [&](Eigen::Index i, Eigen::Index row) {
    if (i != row) Phi.row(i) = Phi.row(row);
  });
  dq = data.lu_loops.solve(Phi.topRows(model.closure_dofs));
  frameJacobian(model, data, frame, ReferenceFrame::WorldAligned);  // data.J_tree: tree columns
  detail::forEachDependentColumn(
      model, [&](Eigen::Index j, int v) { Jp.noalias() -= data.J_tree.col(v) * dq.row(j); });
}

void addLoopTerms(const Model& model, Data& data, ConstVectorRef q, int frame) {
  detail::loopConstraintRows(model, data);  // the poses of forwardKinematics(q)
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
  addLoopResolve(model, data, frame, data.Phi_param, data.dq_param, data.Jparam);
}

void addComponentLoopTerms(const Model& model, Data& data, ConstVectorRef q, int frame) {
  detail::loopConstraintRows(model, data);
  data.Phi_comp.setZero();
  Matrix6 S;
  for (size_t k = 0; k < model.loops.size(); ++k) {
    const LoopClosure& l = model.loops[k];
    Vector3 pa, pb;
    const detail::ElementRows r = detail::elementRows(l, data, pa, pb);
    for (const ComponentParameter& p : model.component_parameters) {
      if (p.kind == ComponentParameterKind::Length) {  // a rod's only row
        if (p.loop == static_cast<int>(k)) data.Phi_comp(l.row, p.col) = -1.0;
        continue;
      }
      for (int side = 0; side < 2; ++side) {
        const bool a = side == 0;
        componentPointSensitivity(model, data, q, p, a ? l.body_a : l.body_b,
                                  a ? l.node_a : l.node_b, a ? pa : pb, S);
        for (int i = 0; i < r.n; ++i)
          for (int c = 0; c < p.ncols(); ++c)
            data.Phi_comp(l.row + i, p.col + c) +=
                (a ? 1.0 : -1.0) *
                (r.lin[i].dot(S.col(c).head<3>()) + r.ang[i].dot(S.col(c).tail<3>()));
      }
    }
  }
  addLoopResolve(model, data, frame, data.Phi_comp, data.dq_comp, data.Jcomp);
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

const Matrix6X& frameComponentParameterJacobian(const Model& model, Data& data, ConstVectorRef q,
                                                int frame) {
  checkData(model, data);
  checkFrame(model, frame, "frameComponentParameterJacobian");
  forwardKinematics(model, data, q);
  const Frame& f = model.frames.at(static_cast<size_t>(frame));
  const Vector3 pw = data.oMi[f.body].act(f.placement.p);
  Matrix6 S;
  for (const ComponentParameter& p : model.component_parameters) {
    componentPointSensitivity(model, data, q, p, f.body, f.node, pw, S);
    data.Jcomp.middleCols(p.col, p.ncols()) = S.leftCols(p.ncols());
  }
  if (!model.loops.empty()) addComponentLoopTerms(model, data, q, frame);
  return data.Jcomp;
}

}  // namespace modyn
