#pragma once
// The constraints of a loop-closing element, written once for every closure
// path (numeric solve, accelerations, constraint forces, parameter Jacobian).
// Each constraint i is a row over the tree rates,
//   lin_i . (v_a - v_b) + ang_i . (w_a - w_b)
// (v: the element's end points' world velocities, w: its end bodies' world
// angular velocities; see rowCoefficient), and its second derivative is that
// row times the accelerations plus lin_i . (acc_a - acc_b) + ang_i . (alpha_a
// - alpha_b) (the bias accelerations) + the velocity term below.
//   connecting rod (Distance):  |e| = L, e = p_a - p_b, lin = e / L, residual
//                               (|e|^2 - L^2) / (2 L), velocity term |de|^2 / L;
//   spherical cut (Spherical):  e = 0: lin = the world axes, residual e_i;
//   rigid cut (Rigid):          e = 0 and R_a = R_b (the element's frames): the
//                               spherical rows, then ang = the world axes with
//                               residual vee(skew(R_a R_b^T)) (its rate at
//                               closure is w_a - w_b, which stays zero: no
//                               velocity term);
//   revolute cut (Revolute):    e = 0 and z_b = z_a (x_a, y_a, z_a: frame a's
//                               world axes): the spherical rows, then
//                               residuals y_a . z_b and -x_a . z_b, whose
//                               rates at closure are x_a . (w_a - w_b) and
//                               y_a . (w_a - w_b) (ang = x_a, y_a; velocity
//                               terms (w_a x x_a) . (w_a - w_b), (w_a x y_a) .
//                               (w_a - w_b));
//   universal cut (Universal):  e = 0 and x_a . y_b = 0 (the cross's two
//                               axes, one on each body): the spherical rows,
//                               then residual x_a . y_b, rate n . (w_a - w_b)
//                               with n = x_a x y_b, velocity term dn/dt .
//                               (w_a - w_b).
// Rows are written at the element's configuration; their rates equal the
// residuals' on the closed configurations, which is where they are used.
#include <string>

#include "compile/model_joints.hpp"
#include "modyn/compile/data.hpp"
#include "modyn/errors.hpp"

namespace modyn::detail {

// Constraints an element keeps.
inline int rowsOf(ConstraintKind kind) {
  switch (kind) {
    case ConstraintKind::Distance:
      return 1;
    case ConstraintKind::Spherical:
      return 3;
    case ConstraintKind::Universal:
      return 4;
    case ConstraintKind::Revolute:
      return 5;
    case ConstraintKind::Rigid:
      return 6;
  }
  return 1;
}

struct ElementRows {
  int n = 1;
  Vector3 lin[6], ang[6];
  double phi[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  // residuals, m or rad
  Vector3 xa, ya, yb;  // the frames' world axes the orientation rows are made of
};

// The rows at the ends' world points pa, pb and the element frames' world
// orientations Ra, Rb.
inline ElementRows elementRows(const LoopClosure& l, const Vector3& pa, const Vector3& pb,
                               const Matrix3& Ra, const Matrix3& Rb) {
  ElementRows r;
  const Vector3 e = pa - pb;
  if (l.kind == ConstraintKind::Distance) {
    r.n = 1;
    r.lin[0] = e / l.length;
    r.ang[0].setZero();
    r.phi[0] = (e.squaredNorm() - l.length * l.length) / (2.0 * l.length);
    return r;
  }
  r.n = rowsOf(l.kind);
  for (int i = 0; i < 3; ++i) {
    r.lin[i] = Vector3::Unit(i);
    r.ang[i].setZero();
    r.phi[i] = e(i);
  }
  for (int i = 3; i < r.n; ++i) r.lin[i].setZero();
  r.xa = Ra.col(0);
  r.ya = Ra.col(1);
  r.yb = Rb.col(1);
  if (l.kind == ConstraintKind::Revolute) {
    const Vector3 zb = Rb.col(2);
    r.ang[3] = r.xa;
    r.phi[3] = r.ya.dot(zb);
    r.ang[4] = r.ya;
    r.phi[4] = -r.xa.dot(zb);
  } else if (l.kind == ConstraintKind::Universal) {
    r.ang[3] = r.xa.cross(r.yb);
    r.phi[3] = r.xa.dot(r.yb);
  } else if (l.kind == ConstraintKind::Rigid) {
    const Matrix3 X = Ra * Rb.transpose();
    const Vector3 w(X(2, 1) - X(1, 2), X(0, 2) - X(2, 0), X(1, 0) - X(0, 1));
    for (int i = 0; i < 3; ++i) {
      r.lin[3 + i].setZero();
      r.ang[3 + i] = Vector3::Unit(i);
      r.phi[3 + i] = 0.5 * w(i);
    }
  }
  return r;
}

// The rows from the poses in data.oMi.
inline ElementRows elementRows(const LoopClosure& l, const Data& d, Vector3& pa, Vector3& pb) {
  pa = d.oMi[l.body_a].act(l.point_a);
  pb = d.oMi[l.body_b].act(l.point_b);
  return elementRows(l, pa, pb, d.oMi[l.body_a].R * l.rot_a, d.oMi[l.body_b].R * l.rot_b);
}

// Coefficient of coordinate k of path joint j (on end a's side when side > 0,
// else on end b's) in the row (lin, ang), from data.oMi[j].
inline double rowCoefficient(const Model& m, const Data& d, int j, int side, int k,
                             const Vector3& pa, const Vector3& pb, const Vector3& lin,
                             const Vector3& ang) {
  const Motion S = jointAxisMotion(m, j, k);
  const Transform& T = d.oMi[j];
  const Vector3 w = T.R * S.w;
  const Vector3& p = side > 0 ? pa : pb;
  const double c = lin.dot(T.R * S.v + w.cross(p - T.p)) + ang.dot(w);
  return side > 0 ? c : -c;
}

// Constraint i of element l over the tree rates into `row` (nv_tree entries;
// zero off the loop's joints), from data.oMi.
template <class Row>
void writeElementRow(const Model& m, const Data& d, const LoopClosure& l, const ElementRows& r,
                     int i, const Vector3& pa, const Vector3& pb, Row&& row) {
  row.setZero();
  for (size_t p = 0; p < l.path.size(); ++p) {
    const int b = l.path[p];
    for (int c = 0; c < m.nv_joint[b]; ++c)
      row(m.idx_v[b] + c) = rowCoefficient(m, d, b, l.path_side[p], c, pa, pb, r.lin[i], r.ang[i]);
  }
}

// The velocity term of constraint i: the rows' own rate times the relative
// motion, given the ends' relative point velocity de and the end bodies'
// world angular velocities wa, wb.
inline double elementVelocityTerm(const LoopClosure& l, const ElementRows& r, int i,
                                  const Vector3& de, const Vector3& wa, const Vector3& wb) {
  const Vector3 dw = wa - wb;
  switch (l.kind) {
    case ConstraintKind::Distance:
      return de.squaredNorm() / l.length;
    case ConstraintKind::Spherical:
    case ConstraintKind::Rigid:
      return 0.0;
    case ConstraintKind::Revolute:
      if (i < 3) return 0.0;
      return wa.cross(i == 3 ? r.xa : r.ya).dot(dw);
    case ConstraintKind::Universal:
      if (i < 3) return 0.0;
      return (wa.cross(r.xa).cross(r.yb) + r.xa.cross(wb.cross(r.yb))).dot(dw);
  }
  return 0.0;
}

// What each element keeps, for messages about counts.
inline const char* constraintCountsNote() {
  return "(each connecting rod keeps one distance, each spherical cut joint three coordinates "
         "of a point, each universal cut joint four, each revolute cut joint five, each rigid "
         "cut joint six)";
}

// "; the model has N dependent coordinate(s) (DEPENDENT joints J) but M loop
// constraint(s) (each ...)", for messages about counts; joints: "'a', 'b'".
inline std::string constraintCounts(int ndofs, const std::string& joints, int nrows) {
  return "; the model has " + std::to_string(ndofs) +
         " dependent coordinate(s) (DEPENDENT joints " + joints + ") but " + std::to_string(nrows) +
         " loop constraint(s) " + constraintCountsNote();
}

// Its kind in error reports.
inline ElementKind elementKind(ConstraintKind kind) {
  return kind == ConstraintKind::Distance ? ElementKind::Rod : ElementKind::CutJoint;
}
inline ElementKind elementKind(const LoopClosure& l) {
  return elementKind(l.kind);
}

// "connecting rod 'name'", "spherical cut joint 'name'", "rigid cut joint 'name'", ...
inline std::string describeElement(const LoopClosure& l) {
  return std::string(toString(l.kind)) + " '" + l.rod + "'";
}

}  // namespace modyn::detail
