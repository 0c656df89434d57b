// Closure of loops through connecting rods, group by group: the analytic ones
// here, the numeric ones in numeric_closure.cpp.
// Analytic closure of loops through connecting rods. The rod keeps its two end
// points at a fixed distance L: |p_a - p_b|^2 = L^2. Written in the joint frame
// of the loop's dependent joint, with the end point x on the joint's side in its
// body frame and u the other end in its joint frame:
//   revolute (axis a):  |R(a, q) x - u|^2 = L^2  ->  P cos q + Q sin q + K = 0
//   prismatic (axis a): |x + a q - u|^2 = L^2    ->  q^2 + 2 (a.w) q + |w|^2 - L^2 = 0
// Each has two roots; the one chosen at the initial configuration (`branch`) is
// kept. Rates and accelerations come from the differentiated constraint
//   e . (v_a - v_b) = 0,   |v_a - v_b|^2 + e . (acc_a - acc_b) = 0,  e = p_a - p_b,
// solved for the dependent joint, given every joint solved before it.
#include "closure/loop_closure.hpp"

#include <cmath>
#include <string>

#include "closure/constraint_rows.hpp"
#include "closure/loop_geometry.hpp"
#include "closure/numeric_closure.hpp"
#include "joint/joint_configuration.hpp"
#include "modyn/errors.hpp"

namespace modyn::detail {

namespace {

std::string describeLoop(const Model& m, const LoopClosure& l) {
  return "loop closed by connecting rod '" + l.rod + "' (dependent joint '" +
         m.joint_names[l.joint] + "')";
}

// The closed form's rows are the rod's distance (along e, no angular part).
const Vector3 kNoTurn = Vector3::Zero();

double wrapAngle(double x) {
  return std::remainder(x, 2.0 * M_PI);
}

// row += scale * (d q_tree[j] / d q): joint j independent, coupled, or solved
// by an earlier loop (its row of G_tree is current).
void addJointRow(const Model& m, Data& d, int j, double scale, Eigen::Index row) {
  d.G_tree.row(row) += scale * d.G_tree.row(m.idx_v[j]);
}

}  // namespace

double loopEndDistance(const Model& m, Data& d, const LoopClosure& l) {
  composeSupport(m, d, l.body_a);
  const Vector3 pa = d.oMi[l.body_a].act(l.point_a);
  composeSupport(m, d, l.body_b);
  return (pa - d.oMi[l.body_b].act(l.point_b)).norm();
}

namespace {
void noteMargin(const Model& m, Data& d, const LoopClosure& l, double margin) {
  if (margin < d.closure_margin) {
    d.closure_margin = margin;
    d.closure_margin_loop = static_cast<int>(&l - m.loops.data());
  }
}
}  // namespace

double solveLoopJoint(const Model& m, Data& d, const LoopClosure& l, int branch,
                      double* other_root) {
  const int j = l.joint;
  // Pose of the dependent joint's frame and its body's placement of the near end.
  const bool joint_on_a = l.joint_side > 0;
  const int near_body = joint_on_a ? l.body_a : l.body_b,
            far_body = joint_on_a ? l.body_b : l.body_a;
  const Vector3& near_point = joint_on_a ? l.point_a : l.point_b;
  const Vector3& far_point = joint_on_a ? l.point_b : l.point_a;
  // x: the near end in the dependent joint's body frame (independent of q_j),
  // composed from the near body up to j only: the dependent joint's own
  // placement in data.liMi is left from an earlier call, and reading it (even
  // where it cancels) would make the result depend on what was solved before.
  Vector3 x = near_point;
  for (int b = near_body; b != j; b = m.parent[b]) x = d.liMi[b].act(x);
  composeSupport(m, d, m.parent[j]);
  const Transform joint_frame = d.oMi[m.parent[j]] * m.placement[j];
  composeSupport(m, d, far_body);
  const Vector3 u = joint_frame.actInv(d.oMi[far_body].act(far_point));
  const Vector3& a = m.axis[j];
  const double L2 = l.length * l.length;
  double roots[2];
  if (isPrismatic(m.joint_type[j])) {
    const Vector3 w = x - u;
    const double b = a.dot(w);
    double disc = b * b - w.squaredNorm() + L2;
    if (disc < 0.0) {
      if (disc < -1e-12 * (L2 + w.squaredNorm()))
        throw ClosureError(
            describeLoop(m, l) + " cannot close at this configuration: the rod of length " +
                std::to_string(l.length) + " m is too short to reach the joint's axis (closest " +
                "miss " +
                std::to_string(std::sqrt(std::max(0.0, w.squaredNorm() - b * b)) - l.length) +
                " m)",
            ElementKind::Rod, l.rod);
      disc = 0.0;
    }
    roots[0] = -b + std::sqrt(disc);
    roots[1] = -b - std::sqrt(disc);
    // Half the roots' distance against the rod: 0 where the two branches meet.
    noteMargin(m, d, l, std::sqrt(disc) / l.length);
  } else {
    const double ax = a.dot(x), au = a.dot(u);
    const double P = -2.0 * (u.dot(x) - ax * au);
    const double Q = -2.0 * u.dot(a.cross(x));
    const double K = x.squaredNorm() + u.squaredNorm() - 2.0 * ax * au - L2;
    const double rho = std::hypot(P, Q);
    if (!(rho > 1e-12 * (x.squaredNorm() + u.squaredNorm() + L2)))
      throw ClosureError(describeLoop(m, l) +
                             ": the joint does not change the rod's end distance at this "
                             "configuration (its end lies on the joint axis)",
                         ElementKind::Rod, l.rod);
    double c = -K / rho;
    if (std::abs(c) > 1.0) {
      if (std::abs(c) > 1.0 + 1e-10)
        throw ClosureError(
            describeLoop(m, l) + " cannot close at this configuration: the rod of length " +
                std::to_string(l.length) + " m is " + (c > 0 ? "too long" : "too short") +
                " for the loop (closure equation needs cos = " + std::to_string(c) + ")",
            ElementKind::Rod, l.rod);
      c = c > 0 ? 1.0 : -1.0;
    }
    const double theta = std::atan2(Q, P), s = std::acos(c);
    roots[0] = wrapAngle(theta + s);
    roots[1] = wrapAngle(theta - s);
    noteMargin(m, d, l, std::sin(s));  // 0 where the roots meet
  }
  if (other_root != nullptr) *other_root = roots[branch > 0 ? 1 : 0];
  return roots[branch > 0 ? 0 : 1];
}

namespace {
// Velocity (world) of a point r fixed to `body` (body axes), from data.v.
Vector3 pointVelocity(const Data& d, int body, const Vector3& r) {
  const Motion& v = d.v[body];
  return d.oMi[body].R * (v.v + v.w.cross(r));
}
}  // namespace

void addRodMiddleForces(const Model& m, Data& d) {
  for (const LoopClosure& l : m.loops) {
    if (l.mass <= 0.0) continue;
    // Classical accelerations of the ends minus gravity, world axes.
    const auto acc = [&](int body, const Vector3& r) -> Vector3 {
      const Motion& v = d.v[body];
      const Motion& a = d.a[body];
      return d.oMi[body].R * (a.v + a.w.cross(r) + v.w.cross(v.v + v.w.cross(r)));
    };
    const Vector3 half =
        (2.0 * l.mass / 3.0) * 0.5 * (acc(l.body_a, l.point_a) + acc(l.body_b, l.point_b)) * 0.5;
    for (int side = 0; side < 2; ++side) {
      const int body = side == 0 ? l.body_a : l.body_b;
      const Vector3& r = side == 0 ? l.point_a : l.point_b;
      const Vector3 f = d.oMi[body].R.transpose() * half;
      d.f[body] += Force(f, r.cross(f));
    }
  }
}

void addRodMiddleInertia(const Model& m, Data& d, MatrixX& M_tree) {
  d.oMi[0] = Transform::Identity();
  for (int i = 1; i < m.nbodies; ++i) d.oMi[i] = d.oMi[m.parent[i]] * d.liMi[i];
  for (const LoopClosure& l : m.loops) {
    if (l.mass <= 0.0) continue;
    d.Jrod.setZero();
    for (int side = 0; side < 2; ++side) {
      const int body = side == 0 ? l.body_a : l.body_b;
      const Vector3 p = d.oMi[body].act(side == 0 ? l.point_a : l.point_b);
      for (int j = body; j > 0; j = m.parent[j])
        for (int c = 0; c < m.nv_joint[j]; ++c)
          d.Jrod.col(m.idx_v[j] + c) += 0.5 * pointJacobianColumn(m, d, j, c, p);
    }
    M_tree.noalias() += (2.0 * l.mass / 3.0) * d.Jrod.transpose().lazyProduct(d.Jrod);
  }
}

double rodMiddleKineticEnergy(const Model& m, const Data& d) {
  double T = 0.0;
  for (const LoopClosure& l : m.loops)
    if (l.mass > 0.0)
      T += 0.5 * (2.0 * l.mass / 3.0) *
           (0.5 * (pointVelocity(d, l.body_a, l.point_a) + pointVelocity(d, l.body_b, l.point_b)))
               .squaredNorm();
  return T;
}

double rodMiddlePotentialEnergy(const Model& m, const Data& d) {
  double V = 0.0;
  for (const LoopClosure& l : m.loops)
    if (l.mass > 0.0)
      V -= (2.0 * l.mass / 3.0) *
           m.gravity.dot(0.5 * (d.oMi[l.body_a].act(l.point_a) + d.oMi[l.body_b].act(l.point_b)));
  return V;
}

void setLoopJoint(const Model& m, Data& d, const LoopClosure& l, double q) {
  d.q_tree(m.idx_q[l.joint]) = q;
  jointPlacement(m, l.joint, &q, d.liMi[l.joint]);
}

namespace {

// Loop l of an analytic group: its dependent joint in closed form and its row of G.
void solveAnalyticLoop(const Model& m, Data& d, const LoopClosure& l) {
  setLoopJoint(m, d, l, solveLoopJoint(m, d, l, l.branch, nullptr));
  // The solve left the far end's poses current (the joint is not on its
  // path) and the near end's up to the joint: update those from the joint on.
  composeSupport(m, d, l.joint_side > 0 ? l.body_a : l.body_b, l.joint);
  // Rate row: e . (v_a - v_b) = sum_j c_j v_j = 0 solved for v_joint.
  const Vector3 pa = d.oMi[l.body_a].act(l.point_a);
  const Vector3 pb = d.oMi[l.body_b].act(l.point_b);
  const Vector3 e = pa - pb;
  const double cj = rowCoefficient(m, d, l.joint, l.joint_side, 0, pa, pb, e, kNoTurn);
  if (!(std::abs(cj) > 1e-12 * (1.0 + e.squaredNorm())))
    throw ClosureError(describeLoop(m, l) +
                           " is singular at this configuration: the dependent joint cannot move "
                           "the rod's ends along the rod, so its rate is not determined",
                       ElementKind::Rod, l.rod);
  const Eigen::Index row = m.idx_v[l.joint];
  d.G_tree.row(row).setZero();
  for (size_t p = 0; p < l.path.size(); ++p) {
    const int b = l.path[p];
    if (b != l.joint)
      addJointRow(m, d, b, -rowCoefficient(m, d, b, l.path_side[p], 0, pa, pb, e, kNoTurn) / cj,
                  row);
  }
}

void analyticLoopAcceleration(const Model& m, Data& d, const LoopClosure& l, ConstVectorRef a,
                              VectorX& a_tree) {
  // With all joint accelerations zero: the ends' velocities and bias accelerations.
  Vector3 pa, va, aa, pb, vb, ab;
  supportMotions(m, d, l.body_b);
  endPointMotion(d, l.body_b, l.point_b, pb, vb, ab);
  // Poses of side b stay current (supportMotions(a) touches only a's path and
  // the common ancestors, which it recomputes to the same values).
  supportMotions(m, d, l.body_a);
  endPointMotion(d, l.body_a, l.point_a, pa, va, aa);
  const Vector3 e = pa - pb, de = va - vb;
  double rhs = de.squaredNorm() + e.dot(aa - ab);
  for (size_t p = 0; p < l.path.size(); ++p) {
    const int b = l.path[p];
    if (b != l.joint && m.isDependent(b))
      rhs +=
          rowCoefficient(m, d, b, l.path_side[p], 0, pa, pb, e, kNoTurn) * d.gamma_tree(m.idx_v[b]);
  }
  const double cj = rowCoefficient(m, d, l.joint, l.joint_side, 0, pa, pb, e, kNoTurn);
  const Eigen::Index row = m.idx_v[l.joint];
  d.gamma_tree(row) = -rhs / cj;
  a_tree(row) = d.G_tree.row(row).dot(a) + d.gamma_tree(row);
}

}  // namespace

namespace {

// Every group in order, from data.q_tree's independent and mimic entries.
// Analytic loops throw; the first numeric group that fails ends it.
// With `marked`, only the groups marked in data.group_mark.
ClosureOutcome solveGroups(const Model& m, Data& d, int max_iterations, bool marked) {
  for (int i = 1; i < m.nbodies; ++i)
    if (!m.isDependent(i)) jointPlacement(m, i, d.q_tree.data() + m.idx_q[i], d.liMi[i]);
  if (d.closure.q_ref.size() > 0) closurePredictorStep(m, d);
  d.groups_solved = 0;
  for (size_t g = 0; g < m.closure_groups.size(); ++g) {
    if (marked && d.group_mark[g] == 0) continue;
    ++d.groups_solved;
    const ClosureGroup& group = m.closure_groups[g];
    if (group.analytic) {
      solveAnalyticLoop(m, d, m.loops[group.first_loop]);
      continue;
    }
    const ClosureOutcome r = solveNumericGroup(m, d, static_cast<int>(g), max_iterations);
    if (r.status != ClosureStatus::Ok) return r;
  }
  return {};
}

// The closure followed from the reference to q_target along the straight path
// of the independent coordinates, in `steps` steps (the reference moving with
// them); the reference is restored afterwards.
ClosureOutcome followFromReference(const Model& m, Data& d, int steps, bool marked) {
  Data::ClosureWork& w = d.closure;
  w.q_ref = w.q_ref_kept;
  w.G_ref = w.G_ref_kept;
  ClosureOutcome r;
  for (int s = 1; s <= steps && r.status == ClosureStatus::Ok; ++s) {
    if (s == steps) {
      d.q_tree = w.q_target;
    } else {
      // The independent joints a fraction s / steps of the way, the mimics following.
      for (int i = 1; i < m.nbodies; ++i)
        if (!m.isCoupled(i))
          joint::integrate(m.joint_type[i], w.q_ref_kept.data() + m.idx_q[i],
                           w.dq_way.data() + m.idx_v[i], double(s) / steps,
                           d.q_tree.data() + m.idx_q[i]);
      for (const JointCoupling& c : m.couplings)
        d.q_tree(c.q) = c.ratio * d.q_tree(c.q_master) + c.offset;
    }
    r = solveGroups(m, d, m.closure_max_iterations, marked);
    w.q_ref = d.q_tree;
    w.G_ref = d.G_tree;
  }
  w.q_ref = w.q_ref_kept;
  w.G_ref = w.G_ref_kept;
  return r;
}

}  // namespace

namespace {

void solvePositions(const Model& m, Data& d, bool marked) {
  d.closure.iterations = 0;
  d.closure_margin = 1.0;
  d.closure_margin_loop = -1;
  ClosureOutcome r = solveGroups(m, d, m.closure_max_iterations, marked);
  if (r.status != ClosureStatus::Ok && !d.closure.continuation) throwClosureFailure(m, r);
  if (r.status != ClosureStatus::Ok) {
    // Newton's method from the reference did not reach this branch's solution:
    // follow the closure there in more and more steps.
    Data::ClosureWork& w = d.closure;
    w.q_target = d.q_tree;
    w.q_ref_kept = w.q_ref;
    w.G_ref_kept = w.G_ref;
    for (int i = 1; i < m.nbodies; ++i)
      if (!m.isCoupled(i))
        joint::difference(m.joint_type[i], w.q_ref.data() + m.idx_q[i],
                          w.q_target.data() + m.idx_q[i], w.dq_way.data() + m.idx_v[i]);
    for (int steps : {4, 16, 64}) {
      r = followFromReference(m, d, steps, marked);
      if (r.status == ClosureStatus::Ok) break;
    }
    if (r.status != ClosureStatus::Ok) throwClosureFailure(m, r);
  }
  // A partial solve leaves other groups' entries stale: it is no reference.
  if (d.closure.follow && !marked) acceptClosureReference(d);
}

}  // namespace

void solveLoopPositions(const Model& m, Data& d) {
  solvePositions(m, d, false);
}

void solveLoopPositionsFor(const Model& m, Data& d, int body) {
  std::fill(d.group_mark.begin(), d.group_mark.end(), 0);
  bool any = false;
  for (int b = body; b > 0; b = m.parent[b])
    if (m.isDependent(b)) {
      d.group_mark[m.group_of[b]] = 1;
      any = true;
    }
  // Groups come after those they need: marking from the last one down reaches
  // every prerequisite.
  for (size_t g = m.closure_groups.size(); g-- > 0;)
    if (d.group_mark[g] != 0)
      for (int h : m.closure_groups[g].needs) d.group_mark[h] = 1;
  if (!any) {
    // No loop on the path: only the placements the pose reads.
    d.groups_solved = 0;
    return;
  }
  solvePositions(m, d, true);
}

void loopConstraintRows(const Model& m, Data& d) {
  for (const LoopClosure& l : m.loops) {
    Vector3 pa, pb;
    const ElementRows r = elementRows(l, d, pa, pb);
    for (int i = 0; i < r.n; ++i) writeElementRow(m, d, l, r, i, pa, pb, d.K_loops.row(l.row + i));
  }
  forEachDependentColumn(m, [&](Eigen::Index j, int v) {
    forEachKeptRow(m, [&](Eigen::Index i, Eigen::Index row) { d.K_dep(i, j) = d.K_loops(row, v); });
  });
}

void acceptClosureReference(Data& d) {
  if (d.closure.q_ref.size() == 0) return;  // no numeric group: nothing to follow
  d.closure.q_ref = d.q_tree;
  d.closure.G_ref = d.G_tree;
}

void solveLoopRates(const Model& m, const Data& d, ConstVectorRef v, VectorX& v_tree) {
  for (const ClosureGroup& g : m.closure_groups)
    for (int b : g.bodies)
      for (int c = 0; c < m.nv_joint[b]; ++c)
        v_tree(m.idx_v[b] + c) = d.G_tree.row(m.idx_v[b] + c).dot(v);
}

void solveLoopAccelerations(const Model& m, Data& d, ConstVectorRef a, VectorX& a_tree) {
  for (size_t g = 0; g < m.closure_groups.size(); ++g) {
    const ClosureGroup& group = m.closure_groups[g];
    if (group.analytic)
      analyticLoopAcceleration(m, d, m.loops[group.first_loop], a, a_tree);
    else
      solveNumericGroupAccelerations(m, d, static_cast<int>(g), a, a_tree);
  }
}

}  // namespace modyn::detail
