#pragma once
// The constraints of a loop-closing element, written once for every closure
// path (numeric solve, accelerations, constraint forces, parameter Jacobian).
// Each constraint i keeps a component of the ends' separation e = p_a - p_b:
// its row over the tree rates is dir_i . (J_a - J_b) (J: the end points'
// world velocities per rate, see rateCoefficient), and its second derivative
// is that row times the accelerations plus dir_i . (acc_a - acc_b) + the
// velocity term below.
//   connecting rod (Distance):  |e| = L, dir = e / L, residual (|e|^2 - L^2) / (2 L),
//                               velocity term |de|^2 / L;
//   spherical cut (Spherical):  e = 0, dir = the world axes, residual e_i, no velocity term.
#include <string>

#include "modyn/compile/model.hpp"
#include "modyn/errors.hpp"

namespace modyn::detail {

struct ElementRows {
  int n = 1;
  Vector3 dir[3];
  double phi[3] = {0.0, 0.0, 0.0};  // residuals, m
};

inline ElementRows elementRows(const LoopClosure& l, const Vector3& pa, const Vector3& pb) {
  ElementRows r;
  const Vector3 e = pa - pb;
  if (l.kind == ConstraintKind::Distance) {
    r.n = 1;
    r.dir[0] = e / l.length;
    r.phi[0] = (e.squaredNorm() - l.length * l.length) / (2.0 * l.length);
  } else {
    r.n = 3;
    for (int i = 0; i < 3; ++i) {
      r.dir[i] = Vector3::Unit(i);
      r.phi[i] = e(i);
    }
  }
  return r;
}

inline double elementVelocityTerm(const LoopClosure& l, const Vector3& de) {
  return l.kind == ConstraintKind::Distance ? de.squaredNorm() / l.length : 0.0;
}

inline ElementKind elementKind(const LoopClosure& l) {
  return l.kind == ConstraintKind::Distance ? ElementKind::Rod : ElementKind::CutJoint;
}

// "connecting rod 'name'", "spherical cut joint 'name'".
inline std::string describeElement(const LoopClosure& l) {
  return (l.kind == ConstraintKind::Distance ? "connecting rod '" : "spherical cut joint '") +
         l.rod + "'";
}

}  // namespace modyn::detail
