// Numeric closure of a block of loops. Unknowns: the velocity coordinates of
// the block's dependent joints (n of them, as many as its constraints).
// Residuals (metres; radians for a rigid cut's orientation) and constraint
// rows of each element as in constraint_rows.hpp. Newton's method on the
// block's own columns K_d, stepping each joint along its own integrate (a
// quaternion stays unit), with at most four halvings of a step that does not
// reduce |phi|. Once |phi| <= 1e-10 scale, one more step takes it to rounding.
// Then K_d G_dep = -K_rest G_rest gives the block's rows of G, and at the
// accelerations K_d gamma = -(lin . (acc_a - acc_b) + ang . (alpha_a - alpha_b) +
// velocity term) - K_rest gamma_rest.
// The start is a function of q and the reference (data.closure.q_ref): the
// reference's dependent values moved by G_ref (q - q_ref).
#include "closure/numeric_closure.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "closure/constraint_rows.hpp"
#include "closure/loop_geometry.hpp"
#include "joint/joint_configuration.hpp"
#include "modyn/errors.hpp"

namespace modyn::detail {

std::string threeDigits(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

std::string describeGroup(const Model& m, const ClosureGroup& g) {
  std::string elements, joints;
  for (int k = g.first_loop; k < g.first_loop + g.nloops; ++k)
    elements += (elements.empty() ? "" : ", ") + describeElement(m.loops[k]);
  for (int b : g.bodies) joints += (joints.empty() ? "'" : ", '") + m.joint_names[b] + "'";
  return std::string(g.nloops > 1 ? "loops closed by " : "loop closed by ") + elements +
         " (dependent joint" + (g.bodies.size() > 1 ? "s " : " ") + joints + ")";
}

namespace {

// Residuals into closure.phi and constraint rows into closure.K at the
// group's coordinates in data.q_tree (all the group's rows); returns max
// |phi| over its kept rows, and over the redundant ones in `redundant`.
double evaluate(const Model& m, Data& d, const ClosureGroup& g, double& redundant) {
  for (int b : g.bodies) jointPlacement(m, b, d.q_tree.data() + m.idx_q[b], d.liMi[b]);
  double worst = 0.0;
  redundant = 0.0;
  for (int k = 0; k < g.nloops; ++k) {
    const LoopClosure& l = m.loops[g.first_loop + k];
    composeSupport(m, d, l.body_a);
    composeSupport(m, d, l.body_b);  // leaves end a's side below the lca as it was
    Vector3 pa, pb;
    const ElementRows r = elementRows(l, d, pa, pb);
    for (int i = 0; i < r.n; ++i) {
      const Eigen::Index k_row = l.row - g.row + i;
      d.closure.phi(k_row) = r.phi[i];
      double& w = g.keep_pos[static_cast<size_t>(k_row)] >= 0 ? worst : redundant;
      // NaN propagates: max() would drop it.
      w = std::isnan(r.phi[i]) ? r.phi[i] : std::max(w, std::abs(r.phi[i]));
      writeElementRow(m, d, l, r, i, pa, pb, d.closure.K.row(k_row));
    }
  }
  return worst;
}

double evaluate(const Model& m, Data& d, const ClosureGroup& g) {
  double redundant = 0.0;
  return evaluate(m, d, g, redundant);
}

// Factor the group's own columns of its kept rows of closure.K.
void factor(const Model& m, Data& d, int group) {
  const ClosureGroup& g = m.closure_groups[group];
  MatrixX& Kd = d.closure.Kd[group];
  const bool all_kept = g.rows == g.ndofs;
  for (size_t i = 0; i < g.bodies.size(); ++i) {
    const int b = g.bodies[i];
    for (int c = 0; c < m.nv_joint[b]; ++c) {
      const auto from = d.closure.K.col(m.idx_v[b] + c);
      auto to = Kd.col(g.offset[i] + c);
      if (all_kept) {
        to = from.head(g.ndofs);
      } else {
        for (int r = 0; r < g.ndofs; ++r) to(r) = from(g.keep[static_cast<size_t>(r)]);
      }
    }
  }
  d.closure.lu[group].compute(Kd);
}

void gatherKept(const ClosureGroup& g, Data& d) {
  for (int r = 0; r < g.ndofs; ++r) d.closure.phi_kept(r) = d.closure.phi(g.keep[r]);
}

// q_tree of the group's joints = saved (+) scale * step.
void applyStep(const Model& m, Data& d, const ClosureGroup& g, double scale) {
  for (size_t i = 0; i < g.bodies.size(); ++i) {
    const int b = g.bodies[i];
    double v[kMaxJointNv];
    for (int c = 0; c < m.nv_joint[b]; ++c) v[c] = scale * d.closure.step(g.offset[i] + c);
    joint::integrate(m.joint_type[b], d.closure.q_save.data() + m.idx_q[b], v, 1.0,
                     d.q_tree.data() + m.idx_q[b]);
  }
}

void saveGroup(const Model& m, Data& d, const ClosureGroup& g) {
  for (int b : g.bodies)
    d.closure.q_save.segment(m.idx_q[b], m.nq_joint[b]) =
        d.q_tree.segment(m.idx_q[b], m.nq_joint[b]);
}

}  // namespace

int chooseKeptRows(Model& m, Data& d, int group) {
  ClosureGroup& g = m.closure_groups[static_cast<size_t>(group)];
  g.keep.resize(static_cast<size_t>(g.ndofs));
  for (int r = 0; r < g.ndofs; ++r) g.keep[static_cast<size_t>(r)] = r;
  g.keep_pos.assign(static_cast<size_t>(g.rows), 0);  // evaluate every row
  evaluate(m, d, g);
  // The rows over the group's own columns, then over the independent rates
  // (the other path joints' columns times their rows of G), as columns; each
  // normalised, so that rows of metres and of radians compare as directions.
  MatrixX rows_t = MatrixX::Zero(g.ndofs + m.nv, g.rows);
  for (int k = 0; k < g.nloops; ++k) {
    const LoopClosure& l = m.loops[g.first_loop + k];
    for (int r = l.row - g.row; r < l.row - g.row + l.rows; ++r)
      for (const int b : l.path)
        for (int c = 0; c < m.nv_joint[b]; ++c) {
          const double coefficient = d.closure.K(r, m.idx_v[b] + c);
          if (m.group_of[b] == group) {
            const auto at = std::find(g.bodies.begin(), g.bodies.end(), b) - g.bodies.begin();
            rows_t(g.offset[static_cast<size_t>(at)] + c, r) = coefficient;
          } else {
            rows_t.bottomRows(m.nv).col(r) +=
                coefficient * d.G_tree.row(m.idx_v[b] + c).transpose();
          }
        }
  }
  // A row zero up to rounding (a planar loop's out-of-plane rows, away from
  // q = 0) stays zero: normalised, its rounding would look independent.
  const double largest = rows_t.colwise().norm().maxCoeff();
  for (int r = 0; r < g.rows; ++r) {
    const double norm = rows_t.col(r).norm();
    if (norm > 1e-10 * largest)
      rows_t.col(r) /= norm;
    else
      rows_t.col(r).setZero();
  }
  // The rows independent over all the rates: a redundant row is a
  // combination of the kept ones over the independent rates too (over the
  // group's own columns alone, a singular start would let a zero row in).
  Eigen::ColPivHouseholderQR<MatrixX> all(rows_t);
  all.setThreshold(1e-9);
  if (g.rows > g.ndofs) {
    for (int r = 0; r < g.ndofs; ++r)
      g.keep[static_cast<size_t>(r)] = all.colsPermutation().indices()(r);
    std::sort(g.keep.begin(), g.keep.end());
  }
  g.keep_pos.assign(static_cast<size_t>(g.rows), -1);
  for (int r = 0; r < g.ndofs; ++r)
    g.keep_pos[static_cast<size_t>(g.keep[static_cast<size_t>(r)])] = r;
  return static_cast<int>(all.rank());
}

void closurePredictorStep(const Model& m, Data& d) {
  for (int i = 1; i < m.nbodies; ++i)
    if (!m.isCoupled(i))
      joint::difference(m.joint_type[i], d.closure.q_ref.data() + m.idx_q[i],
                        d.q_tree.data() + m.idx_q[i], d.closure.dq.data() + m.idx_v[i]);
}

void throwClosureFailure(const Model& m, const ClosureOutcome& r) {
  const std::string what = describeGroup(m, m.closure_groups[r.group]);
  const LoopClosure& first = m.loops[m.closure_groups[r.group].first_loop];
  const std::string& rod = first.rod;
  const ElementKind kind = elementKind(first);
  switch (r.status) {
    case ClosureStatus::NoConvergence:
      throw ClosureError(what + " did not close: residual " + threeDigits(r.residual) +
                             " m after " + std::to_string(r.iterations) + " Newton iterations",
                         kind, rod);
    case ClosureStatus::Singular:
      throw ClosureError(what +
                             " is singular at this configuration: its dependent joints cannot move "
                             "the loop ends along every constraint, so their rates are not "
                             "determined",
                         kind, rod);
    case ClosureStatus::BranchChanged:
      throw ClosureError(
          what +
              " closes here only on another branch than the model's: the way from the "
              "reference configuration passes a singular configuration, where two "
              "branches meet",
          kind, rod);
    case ClosureStatus::Inconsistent:
      throw ClosureError(what +
                             " cannot close: its dependent joints meet the constraints kept "
                             "for them, but not the others, which miss by " +
                             threeDigits(r.residual) +
                             " (m or rad); the loop has fewer dependent coordinates than "
                             "independent constraints",
                         kind, rod);
    case ClosureStatus::Ok:
      break;
  }
  throw ClosureError(what + ": closure failed", kind, rod);  // not reached
}

ClosureOutcome solveNumericGroup(const Model& m, Data& d, int group, int max_iterations) {
  const ClosureGroup& g = m.closure_groups[group];
  const int n = g.ndofs;
  ClosureOutcome out;
  out.group = group;
  // Start: the reference moved to first order.
  for (int b : g.bodies) {
    double v[kMaxJointNv];
    for (int c = 0; c < m.nv_joint[b]; ++c)
      v[c] = d.closure.G_ref.row(m.idx_v[b] + c).dot(d.closure.dq);
    joint::integrate(m.joint_type[b], d.closure.q_ref.data() + m.idx_q[b], v, 1.0,
                     d.q_tree.data() + m.idx_q[b]);
  }
  const double tolerance = 1e-10 * g.scale;
  double redundant = 0.0;  // the redundant rows' residual at the last evaluation
  double residual = evaluate(m, d, g, redundant);
  bool polished = false;
  while (!polished) {
    if (!std::isfinite(residual) || out.iterations == max_iterations) {
      out.status = ClosureStatus::NoConvergence;
      out.residual = residual;
      d.closure.iterations += out.iterations;
      return out;
    }
    polished = residual <= tolerance;  // this step is the last
    factor(m, d, group);
    gatherKept(g, d);
    d.closure.step.head(n) = d.closure.lu[group].solve(d.closure.phi_kept.head(n));
    d.closure.step.head(n) *= -1.0;
    if (!d.closure.step.head(n).allFinite()) {  // K_d singular here: no step to take
      out.status = ClosureStatus::NoConvergence;
      out.residual = residual;
      d.closure.iterations += out.iterations;
      return out;
    }
    saveGroup(m, d, g);
    applyStep(m, d, g, 1.0);
    double next = evaluate(m, d, g, redundant);
    for (int h = 1; !polished && h <= 4 && !(next < residual); ++h) {
      applyStep(m, d, g, std::ldexp(1.0, -h));
      next = evaluate(m, d, g, redundant);
    }
    residual = next;
    ++out.iterations;
  }
  d.closure.iterations += out.iterations;
  out.residual = residual;
  if (!(residual <= tolerance)) {
    out.status = ClosureStatus::NoConvergence;
    return out;
  }
  // The redundant rows close with the kept ones, or the loop cannot close.
  if (!(redundant <= tolerance)) {
    out.status = ClosureStatus::Inconsistent;
    out.residual = redundant;
    return out;
  }
  // G rows at the solution (closure.K is current).
  factor(m, d, group);
  const auto& lu = d.closure.lu[group];
  const auto U = lu.matrixLU().diagonal().cwiseAbs();
  if (U.minCoeff() / U.maxCoeff() < d.closure_margin) {
    d.closure_margin = U.minCoeff() / U.maxCoeff();
    d.closure_margin_loop = g.first_loop;
  }
  if (!(U.minCoeff() > 1e-10 * std::max(1.0, U.maxCoeff()))) {
    out.status = ClosureStatus::Singular;
    return out;
  }
  if (g.det_sign != 0 && (lu.determinant() > 0.0 ? 1 : -1) != g.det_sign) {
    out.status = ClosureStatus::BranchChanged;
    return out;
  }
  auto rhs = d.closure.rhs.topRows(n);
  rhs.setZero();
  for (int k = 0; k < g.nloops; ++k) {
    const LoopClosure& l = m.loops[g.first_loop + k];
    for (int i = l.row - g.row; i < l.row - g.row + l.rows; ++i) {
      const int kept = g.keep_pos[static_cast<size_t>(i)];
      if (kept < 0) continue;
      for (const int b : l.path)
        if (m.group_of[b] != group)
          for (int c = 0; c < m.nv_joint[b]; ++c)
            rhs.row(kept) -= d.closure.K(i, m.idx_v[b] + c) * d.G_tree.row(m.idx_v[b] + c);
    }
  }
  d.closure.G_dep.topRows(n) = lu.solve(rhs);
  for (size_t i = 0; i < g.bodies.size(); ++i) {
    const int b = g.bodies[i];
    for (int c = 0; c < m.nv_joint[b]; ++c)
      d.G_tree.row(m.idx_v[b] + c) = d.closure.G_dep.row(g.offset[i] + c);
  }
  return out;
}

void solveNumericGroupAccelerations(const Model& m, Data& d, int group, ConstVectorRef a,
                                    VectorX& a_tree) {
  const ClosureGroup& g = m.closure_groups[group];
  const int n = g.ndofs;
  for (int k = 0; k < g.nloops; ++k) {
    const LoopClosure& l = m.loops[g.first_loop + k];
    Vector3 pa, va, aa, pb, vb, ab;
    supportMotions(m, d, l.body_b);
    endPointMotion(d, l.body_b, l.point_b, pb, vb, ab);
    supportMotions(m, d, l.body_a);  // end b's side below the lca is left as it was
    endPointMotion(d, l.body_a, l.point_a, pa, va, aa);
    const ElementRows r =
        elementRows(l, pa, pb, d.oMi[l.body_a].R * l.rot_a, d.oMi[l.body_b].R * l.rot_b);
    // The end bodies' angular velocities and bias accelerations, world axes.
    const Vector3 wa = d.oMi[l.body_a].R * d.v[l.body_a].w;
    const Vector3 wb = d.oMi[l.body_b].R * d.v[l.body_b].w;
    const Vector3 alpha = d.oMi[l.body_a].R * d.a[l.body_a].w - d.oMi[l.body_b].R * d.a[l.body_b].w;
    for (int i = 0; i < r.n; ++i) {
      const int local = l.row - g.row + i;
      const int kept = g.keep_pos[static_cast<size_t>(local)];
      if (kept < 0) continue;
      double rhs = r.lin[i].dot(aa - ab) + r.ang[i].dot(alpha) +
                   elementVelocityTerm(l, r, i, va - vb, wa, wb);
      for (size_t p = 0; p < l.path.size(); ++p) {
        const int b = l.path[p];
        if (m.group_of[b] < 0 || m.group_of[b] == group) continue;  // gamma is 0 off dependents
        for (int c = 0; c < m.nv_joint[b]; ++c)
          rhs += rowCoefficient(m, d, b, l.path_side[p], c, pa, pb, r.lin[i], r.ang[i]) *
                 d.gamma_tree(m.idx_v[b] + c);
      }
      d.closure.phi_kept(kept) = -rhs;
    }
  }
  d.closure.step.head(n) = d.closure.lu[group].solve(d.closure.phi_kept.head(n));
  for (size_t i = 0; i < g.bodies.size(); ++i) {
    const int b = g.bodies[i];
    for (int c = 0; c < m.nv_joint[b]; ++c) {
      const int row = m.idx_v[b] + c;
      d.gamma_tree(row) = d.closure.step(g.offset[i] + c);
      a_tree(row) = d.G_tree.row(row).dot(a) + d.gamma_tree(row);
    }
  }
}

}  // namespace modyn::detail
