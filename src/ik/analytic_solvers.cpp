// Closed-form solvers on the product of exponentials of the model's joints:
// T(q) = e1(q1) ... e6(q6) M, e_k the rotation q_k about joint k's axis at
// q = 0 (direction w_k through point p_k, world), M = world_T_frame at q = 0.
// With G = T_target M^-1 = e1 ... e6, each solver peels joints off with
// Paden-Kahan-type subproblems (ik::subproblem1..4).
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include "modyn/algorithms/jacobian.hpp"
#include "modyn/errors.hpp"
#include "modyn/ik/analytic_ik.hpp"
#include "modyn/math/lie.hpp"
#include "moving_joints.hpp"

namespace modyn {

namespace {

constexpr double kTol = 1e-9;

bool parallel(const Vector3& a, const Vector3& b) {
  return a.cross(b).norm() < kTol;
}

// Closest point between two non-parallel lines (midpoint) and their distance.
double lineDistance(const Vector3& p1, const Vector3& w1, const Vector3& p2, const Vector3& w2,
                    Vector3& mid) {
  const Vector3 r = p1 - p2;
  const double b = w1.dot(w2), d = w1.dot(r), e = w2.dot(r);
  const double den = 1.0 - b * b;
  const double s = (b * e - d) / den, t = (e - b * d) / den;
  const Vector3 a1 = p1 + s * w1, a2 = p2 + t * w2;
  mid = 0.5 * (a1 + a2);
  return (a1 - a2).norm();
}

double distanceToLine(const Vector3& x, const Vector3& p, const Vector3& w) {
  const Vector3 r = x - p;
  return (r - w.dot(r) * w).norm();
}

Matrix3 rot(const Vector3& w, double t) {
  return expSO3(w * t);
}

// e_k(t) as a transform: rotation t about the line (p, w).
Transform screw(const Vector3& p, const Vector3& w, double t) {
  const Matrix3 R = rot(w, t);
  return Transform(R, p - R * p);
}

// ---------------------------------------------------------------------------
// UR type: axes 2, 3, 4 parallel (direction n), axis 1 not parallel to n,
// axes 5 and 6 meet in a point c56.
//  q1: e2 e3 e4 keep n.x; e5, e6 fix c56, so n.(e1^-1 G c56) = n.c56, i.e.
//      (R1 n).(G c56 - p1) = n.(c56 - p1)                       [subproblem 4]
//  q5: the direction of axis 6 at the target, R_G w6, has n-component
//      (R1 n).(R_G w6) = n.(R5 w6)                               [subproblem 4]
//  q6: n^T R1^T R_G = n^T R5 R6, so R6 (R_G^T R1 n) = R5^T n      [subproblem 1]
//  q2 + s3 q3 + s4 q4: the angle of R1^T R_G R6^T R5^T about n
//  q3, q2: a point c4 on axis 4 goes to e1^-1 G e6^-1 e5^-1 c4 through e2 e3:
//      its distance to axis 2 fixes q3 [subproblem 3], then q2 [subproblem 1].
class UrIk final : public AnalyticIk {
 public:
  UrIk(const Model& model, int frame) : AnalyticIk(model, frame, "ur") {
    const std::string who = "analytic IK 'ur': ";
    if (!parallel(w_[1], w_[2]) || !parallel(w_[1], w_[3]))
      throw ArgumentError(who + "axes 2, 3 and 4 are not parallel");
    if (parallel(w_[0], w_[1])) throw ArgumentError(who + "axis 1 is parallel to axis 2");
    if (parallel(w_[3], w_[4])) throw ArgumentError(who + "axis 5 is parallel to axis 4");
    if (parallel(w_[4], w_[5]) || lineDistance(p_[4], w_[4], p_[5], w_[5], c56_) > kTol)
      throw ArgumentError(who + "axes 5 and 6 do not intersect");
    if (distanceToLine(p_[2], p_[1], w_[1]) < kTol || distanceToLine(p_[3], p_[2], w_[2]) < kTol)
      throw ArgumentError(who + "axes 2, 3, 4 are not distinct lines");
    s3_ = w_[2].dot(w_[1]) > 0 ? 1.0 : -1.0;
    s4_ = w_[3].dot(w_[1]) > 0 ? 1.0 : -1.0;
  }
  const char* name() const override { return "ur"; }

 protected:
  void candidates(const Transform& target, std::vector<std::array<double, 6>>& out) const override {
    const Transform G = target * M_.inverse();
    const Vector3& n = w_[1];
    const Vector3 c56 = G.act(c56_);
    double t1[2], t5[2], t3[2];
    const int n1 = ik::subproblem4(w_[0], c56 - p_[0], n, n.dot(c56_ - p_[0]), t1);
    for (int i1 = 0; i1 < n1; ++i1) {
      const Matrix3 R1 = rot(w_[0], t1[i1]);
      const Vector3 n_1 = R1 * n;
      const int n5 = ik::subproblem4(w_[4], n, w_[5], n_1.dot(G.R * w_[5]), t5);
      for (int i5 = 0; i5 < n5; ++i5) {
        const Matrix3 R5 = rot(w_[4], t5[i5]);
        const Vector3 u = R5.transpose() * n;
        const Vector3 v = G.R.transpose() * n_1;
        // Wrist singular (axis 6 along n): only q4 + q6 matters; take q6 = 0.
        const double q6 =
            (u - w_[5].dot(u) * w_[5]).norm() < 1e-12 ? 0.0 : ik::subproblem1(w_[5], v, u);
        const Matrix3 R6 = rot(w_[5], q6);
        const Matrix3 R234 = R1.transpose() * G.R * R6.transpose() * R5.transpose();
        const Vector3 x = n.unitOrthogonal();
        const double phi = ik::subproblem1(n, x, R234 * x);
        const Transform G4 =
            G * screw(p_[5], w_[5], q6).inverse() * screw(p_[4], w_[4], t5[i5]).inverse();
        const Vector3 p4 = G4.act(p_[3]);
        const Vector3 p = R1.transpose() * (p4 - p_[0]) + p_[0];  // e1^-1 p4
        const Vector3 u3 = p_[3] - p_[2], d3 = p_[1] - p_[2];
        const double h = w_[2].dot(u3 - d3);
        const double dplane = distanceToLine(p, p_[1], w_[1]);
        const int n3 = ik::subproblem3(w_[2], u3, d3, std::sqrt(dplane * dplane + h * h), t3);
        for (int i3 = 0; i3 < n3; ++i3) {
          const Vector3 x3 = rot(w_[2], t3[i3]) * u3 + p_[2];
          const double q2 = ik::subproblem1(w_[1], x3 - p_[1], p - p_[1]);
          const double q4 = s4_ * (phi - q2 - s3_ * t3[i3]);
          out.push_back({t1[i1], q2, t3[i3], q4, t5[i5], q6});
        }
      }
    }
  }

 private:
  Vector3 c56_;
  double s3_ = 1.0, s4_ = 1.0;
};

// ---------------------------------------------------------------------------
// Pieper type: axes 4, 5, 6 meet in the wrist point c, axes 1 and 2 in c12.
//  q3: e1 e2 keep distances to c12: |e3 c - c12| = |G c - c12|  [subproblem 3]
//  q1, q2: R1 R2 (e3 c - c12) = G c - c12                         [subproblem 2]
//  q4, q5: R4 R5 w6 = Rw w6, Rw = (R1 R2 R3)^T R_G               [subproblem 2]
//  q6: R6 y = R5^T R4^T Rw y for y normal to w6                  [subproblem 1]
class PieperIk final : public AnalyticIk {
 public:
  PieperIk(const Model& model, int frame) : AnalyticIk(model, frame, "pieper") {
    const std::string who = "analytic IK 'pieper': ";
    Vector3 a, b;
    if (parallel(w_[3], w_[4]) || parallel(w_[4], w_[5]) ||
        lineDistance(p_[3], w_[3], p_[4], w_[4], a) > kTol ||
        lineDistance(p_[4], w_[4], p_[5], w_[5], b) > kTol || (a - b).norm() > kTol)
      throw ArgumentError(who + "axes 4, 5 and 6 do not meet in one point (no spherical wrist)");
    wrist_ = 0.5 * (a + b);
    if (parallel(w_[0], w_[1]) || lineDistance(p_[0], w_[0], p_[1], w_[1], c12_) > kTol)
      throw ArgumentError(who + "axes 1 and 2 do not intersect");
    if (distanceToLine(wrist_, p_[2], w_[2]) < kTol || distanceToLine(c12_, p_[2], w_[2]) < kTol)
      throw ArgumentError(who + "axis 3 passes through the wrist point or the shoulder point");
  }
  const char* name() const override { return "pieper"; }

 protected:
  void candidates(const Transform& target, std::vector<std::array<double, 6>>& out) const override {
    const Transform G = target * M_.inverse();
    const Vector3 pw = G.act(wrist_);
    double t3[2], t1[2], t2[2], t4[2], t5[2];
    const int n3 = ik::subproblem3(w_[2], wrist_ - p_[2], c12_ - p_[2], (pw - c12_).norm(), t3);
    for (int i3 = 0; i3 < n3; ++i3) {
      const Matrix3 R3 = rot(w_[2], t3[i3]);
      const Vector3 x = R3 * (wrist_ - p_[2]) + p_[2];
      const int n12 = ik::subproblem2(w_[0], w_[1], x - c12_, pw - c12_, t1, t2);
      for (int i12 = 0; i12 < n12; ++i12) {
        const Matrix3 R123 = rot(w_[0], t1[i12]) * rot(w_[1], t2[i12]) * R3;
        const Matrix3 Rw = R123.transpose() * G.R;
        const int n45 = ik::subproblem2(w_[3], w_[4], w_[5], Rw * w_[5], t4, t5);
        for (int i45 = 0; i45 < n45; ++i45) {
          const Matrix3 R45 = rot(w_[3], t4[i45]) * rot(w_[4], t5[i45]);
          const Vector3 y = w_[5].unitOrthogonal();
          const double q6 = ik::subproblem1(w_[5], y, R45.transpose() * Rw * y);
          out.push_back({t1[i12], t2[i12], t3[i3], t4[i45], t5[i45], q6});
        }
      }
    }
  }

 private:
  Vector3 wrist_, c12_;
};

// ---------------------------------------------------------------------------
// Palletizer type (closed loops keep the flange level): the independent joints
// moving the frame are R1 (axis vertical), R2, R3 (parallel, horizontal) and
// R5 (vertical); the frame cannot tilt. Nothing of the linkage is read from
// its parts: the arm is identified from the model's forward kinematics (loops
// closed) and the identification checked at random configurations.
//  c:  the point of axis 5 level with the frame origin, c = p - R r (r the
//      origin's offset from axis 5, constant in the flange);
//  R1: rotates the arm rigidly about axis 1 (e_z through p_1); in the arm
//      frame (u, v, e_z) at R1 = 0 the horizontal part of c - p_1 is
//      x u + l v with l constant (the offset along axis 2), so x = +-sqrt(|h|^2 - l^2) and R1 the
//      angle that turns (x, l) onto the target's horizontal h (two solutions);
//  R2, R3: in the plane normal to axis 2 (complex coordinates P, a rotation
//      about axis 2 by t multiplies by e^{it}) the point is
//      P = C + e^{i q2} (A + B e^{i s q3}), s = +-1 the sense of axis 3: A the
//      elbow, B the upper arm, C the offset the last parallelogram carries
//      without turning it (the flange below the wrist axis); A, B, C from
//      P(0, 0), P(0, t) and P(t, 0). |P - C| gives q3 (two elbows), then
//      arg(P - C) gives q2;
//  R5: the frame's yaw about e_z is s1 q1 + s5 q5 (+ its yaw at q = 0).
class PalletizerIk final : public AnalyticIk {
 public:
  PalletizerIk(const Model& model, int frame, std::vector<int> bodies)
      : AnalyticIk(model, frame, "palletizer", std::move(bodies)) {
    const std::string who = "analytic IK 'palletizer': ";
    if (size() != 4) throw ArgumentError(who + "the frame is not moved by 4 joints");
    const Vector3 z = Vector3::UnitZ();
    const auto named = [&](int k) { return "'" + model.joint_names[bodies_[k]] + "'"; };
    if (!parallel(w_[0], z) || !parallel(w_[3], z))
      throw ArgumentError(who + "the axes of joints " + named(0) + " and " + named(3) +
                          " (first and last) are not vertical at q = 0");
    if (!parallel(w_[1], w_[2]) || std::abs(w_[1].dot(z)) > kTol)
      throw ArgumentError(who + "the axes of joints " + named(1) + " and " + named(2) +
                          " are not parallel and horizontal at q = 0");
    ez_ = w_[0].dot(z) > 0 ? w_[0] : Vector3(-w_[0]);
    s1_ = w_[0].dot(ez_) > 0 ? 1.0 : -1.0;
    s5_ = w_[3].dot(ez_) > 0 ? 1.0 : -1.0;
    s3_ = w_[2].dot(w_[1]) > 0 ? 1.0 : -1.0;
    u_ = w_[1].cross(ez_).normalized();
    v_ = ez_.cross(u_);
    ea_ = u_;
    eb_ = w_[1].cross(ea_);
    // The frame origin's offset from axis 5, in the flange.
    const Vector3 d5 = M_.p - p_[3];
    r_ = M_.R.transpose() * (d5 - w_[3].dot(d5) * w_[3]);

    Data d(model);
    VectorX q = VectorX::Zero(model.nq);
    const std::complex<double> P0 = arm(d, q);
    l_ = v_.dot(point(d, q) - p_[0]);
    d_ = w_[1].dot(point(d, q) - p_[1]);
    bool identified = false;
    for (double t : {0.25, -0.25, 0.1, -0.1}) {
      try {
        q.setZero();
        q(model.idx_q[bodies_[2]]) = t;
        B_ = (arm(d, q) - P0) / (std::polar(1.0, s3_ * t) - 1.0);
        q.setZero();
        q(model.idx_q[bodies_[1]]) = t;
        A_ = (arm(d, q) - P0) / (std::polar(1.0, t) - 1.0) - B_;
        C_ = P0 - A_ - B_;
        identified = true;
        break;
      } catch (const ClosureError&) {
      }
    }
    if (!identified) throw ArgumentError(who + "the loops do not close near q = 0");
    if (std::abs(A_) < 1e-6 || std::abs(B_) < 1e-6)
      throw ArgumentError(who + "the arm has a link of zero length");

    // Check at random configurations within the limits. Where the loops hold
    // the frame level (the angular x, y rows of its Jacobian vanish: the
    // parallelogram branch), the identified model must reproduce its pose. The
    // loops may close on another branch in part of the limits (a crossed
    // parallelogram, the flange tilted): those poses have no solution here,
    // but they must stay a minority of the samples.
    std::mt19937_64 rng(20261218);
    int level = 0, tilted = 0;
    for (int attempt = 0; attempt < 400 && level + tilted < 40; ++attempt) {
      for (int k = 0; k < 4; ++k) {
        const JointLimits& lim = model.limits[bodies_[k]];
        const double lo = std::isfinite(lim.lower) ? lim.lower : -std::numbers::pi;
        const double hi = std::isfinite(lim.upper) ? lim.upper : std::numbers::pi;
        q(model.idx_q[bodies_[k]]) = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      try {
        const Transform T = framePlacement(model, d, q, frame);
        const Matrix6X& J = computeFrameJacobian(model, d, q, frame);
        if (J.block(3, 0, 2, J.cols()).cwiseAbs().maxCoeff() > kTol) {
          ++tilted;
          continue;
        }
        std::array<double, 4> a;
        for (int k = 0; k < 4; ++k) a[k] = q(model.idx_q[bodies_[k]]);
        const Transform F = forward(a);
        const double dp = (F.p - T.p).norm(), dr = (F.R - T.R).cwiseAbs().maxCoeff();
        if (!(dp <= kTol && dr <= kTol))
          throw ArgumentError(
              who +
              "the frame's pose is not a 2R function of the middle joints turned by "
              "the first and last (at a random configuration: off by " +
              std::to_string(dp) + " m, " + std::to_string(dr) + " in R)");
        ++level;
      } catch (const ClosureError&) {
      }
    }
    if (level < 5 || tilted * 4 > level + tilted)
      throw ArgumentError(who +
                          "the frame tilts (its angular x, y Jacobian rows are not zero) at " +
                          std::to_string(tilted) + " of " + std::to_string(level + tilted) +
                          " random configurations where the loops close");
  }
  const char* name() const override { return "palletizer"; }

 protected:
  void candidates(const Transform& target, std::vector<std::array<double, 6>>& out) const override {
    const Vector3 c = target.p - target.R * r_;
    const Vector3 rel = c - p_[0];
    const double hz = ez_.dot(rel);
    const Vector3 h = rel - hz * ez_;
    const double x2 = h.squaredNorm() - l_ * l_;
    if (x2 < -kTol * std::max(1.0, h.squaredNorm())) return;
    const double xr = std::sqrt(std::max(x2, 0.0));
    const double ah = std::atan2(v_.dot(h), u_.dot(h));
    // Yaw of the target relative to the frame at q = 0, about e_z.
    const Matrix3 Rrel = target.R * M_.R.transpose();
    const double yaw = ik::subproblem1(ez_, u_, Rrel * u_);
    const double a2 = std::norm(A_), b2 = std::norm(B_);
    const double beta = std::arg(std::conj(A_) * B_);
    for (double x : {xr, -xr}) {
      const double alpha = ah - std::atan2(l_, x);
      const double q1 = s1_ * alpha;
      // The point in the arm plane at R1 = 0, relative to axis 2.
      const Vector3 g = p_[0] + x * u_ + l_ * v_ + hz * ez_ - p_[1];
      const std::complex<double> P = std::complex<double>(ea_.dot(g), eb_.dot(g)) - C_;
      double cphi = (std::norm(P) - a2 - b2) / (2.0 * std::sqrt(a2 * b2));
      if (std::abs(cphi) > 1.0 + 1e-9) continue;
      cphi = std::clamp(cphi, -1.0, 1.0);
      const double phi = std::acos(cphi);
      for (double sg : {1.0, -1.0}) {
        const double q3 = s3_ * (sg * phi - beta);
        const double q2 = std::arg(P) - std::arg(A_ + B_ * std::polar(1.0, s3_ * q3));
        const double q5 = s5_ * (yaw - alpha);
        out.push_back({q1, q2, q3, q5, 0.0, 0.0});
        if (phi < 1e-12) break;
      }
      if (xr == 0.0) break;
    }
  }

 private:
  // The point of axis 5 level with the frame origin, world, at q.
  Vector3 point(Data& d, const VectorX& q) const {
    const Transform& T = framePlacement(model_, d, q, frame_);
    return T.p - T.R * r_;
  }
  // That point in the plane normal to axis 2 (R1 = 0), relative to axis 2.
  std::complex<double> arm(Data& d, const VectorX& q) const {
    const Vector3 g = point(d, q) - p_[1];
    return {ea_.dot(g), eb_.dot(g)};
  }
  // The identified forward kinematics, a = (q1, q2, q3, q5).
  Transform forward(const std::array<double, 4>& a) const {
    const std::complex<double> P =
        C_ + std::polar(1.0, a[1]) * (A_ + B_ * std::polar(1.0, s3_ * a[2]));
    const Vector3 g = p_[1] + P.real() * ea_ + P.imag() * eb_ + d_ * w_[1] - p_[0];
    const Matrix3 R1 = rot(ez_, s1_ * a[0]);
    const Matrix3 R = rot(ez_, s1_ * a[0] + s5_ * a[3]) * M_.R;
    const Vector3 c = p_[0] + R1 * g;
    return Transform(R, c + R * r_);
  }

  Vector3 ez_, u_, v_, ea_, eb_, r_;
  double s1_ = 1.0, s3_ = 1.0, s5_ = 1.0, l_ = 0.0, d_ = 0.0;
  std::complex<double> A_, B_, C_;
};

// ---------------------------------------------------------------------------
// Stewart type (six linear actuators between the base and the frame's body):
// each independent joint moving the frame is a prismatic leg on the path of
// a spherical cut joint to the frame's body (the platform). The leg's base
// centre a_k is its joint frame's origin, which the joints below it (the
// universal joint) must keep fixed in the world, and its tip (the cut's
// other end) must be q_k + s_k from a_k for one constant s_k; both are
// identified at the assembly configuration and checked at a second one.
// Then q_k = |T_platform b_k - a_k| - s_k, b_k the cut's point on the
// platform: one solution.
class StewartIk final : public AnalyticIk {
 public:
  StewartIk(const Model& model, int frame, std::vector<int> bodies)
      : AnalyticIk(model, frame, "stewart", std::move(bodies)) {
    const std::string who = "analytic IK 'stewart': ";
    const int platform = model.frames[frame].body;
    const Transform to_frame = model.frames[frame].placement.inverse();
    for (int k = 0; k < size(); ++k) {
      const int j = bodies_[k];
      if (!isPrismatic(model.joint_type[j]))
        throw ArgumentError(who + "joint '" + model.joint_names[j] + "' is not prismatic");
      const LoopClosure* leg = nullptr;
      for (const LoopClosure& l : model.loops)
        if (l.kind == ConstraintKind::Spherical &&
            std::find(l.path.begin(), l.path.end(), j) != l.path.end())
          leg = &l;
      if (leg == nullptr || (leg->body_a != platform && leg->body_b != platform))
        throw ArgumentError(who + "joint '" + model.joint_names[j] +
                            "' is on no spherical cut joint's loop to the frame's body");
      const bool platform_a = leg->body_a == platform;
      b_[k] = to_frame.act(platform_a ? leg->point_a : leg->point_b);
      tip_body_[k] = platform_a ? leg->body_b : leg->body_a;
      tip_[k] = platform_a ? leg->point_b : leg->point_a;
    }
    // Identified at the assembly, checked at the legs moved by a few mm.
    VectorX q = model.assembly_q_tree.head(model.nq);
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1)
        for (int k = 0; k < size(); ++k) q(model.idx_q[bodies_[k]]) += 0.002 * (k % 3 - 1);
      try {
        forwardKinematics(model, data_, q);
      } catch (const ClosureError&) {
        throw ArgumentError(who + "the loops do not close at or near the assembly configuration");
      }
      for (int k = 0; k < size(); ++k) {
        const int j = bodies_[k];
        const Vector3 a = (data_.oMi[model.parent[j]] * model.placement[j]).p;
        const double s = (data_.oMi[tip_body_[k]].act(tip_[k]) - a).norm() - q(model.idx_q[j]);
        if (pass == 0) {
          a_[k] = a;
          s_[k] = s;
        } else if ((a - a_[k]).norm() > kTol || std::abs(s - s_[k]) > kTol) {
          throw ArgumentError(who + "leg '" + model.joint_names[j] +
                              "' does not turn about a fixed base point with its tip on its "
                              "axis");
        }
      }
    }
  }
  const char* name() const override { return "stewart"; }

 protected:
  void candidates(const Transform& target, std::vector<std::array<double, 6>>& out) const override {
    std::array<double, 6> q{};
    for (int k = 0; k < size(); ++k) q[k] = (target.act(b_[k]) - a_[k]).norm() - s_[k];
    out.push_back(q);
  }

 private:
  std::array<Vector3, 6> a_, b_, tip_;
  std::array<int, 6> tip_body_{};
  std::array<double, 6> s_{};
};

}  // namespace

std::unique_ptr<AnalyticIk> makeUrIk(const Model& model, int frame) {
  return std::make_unique<UrIk>(model, frame);
}
std::unique_ptr<AnalyticIk> makePieperIk(const Model& model, int frame) {
  return std::make_unique<PieperIk>(model, frame);
}
std::unique_ptr<AnalyticIk> makePalletizerIk(const Model& model, int frame) {
  if (model.loops.empty())
    throw ArgumentError("analytic IK 'palletizer': the model has no closed loops");
  std::vector<int> bodies = detail::ikMovingJoints(model, frame);
  if (bodies.size() != 4)
    throw ArgumentError("analytic IK 'palletizer': " + std::to_string(bodies.size()) +
                        " independent joints move frame '" + model.frames[frame].name +
                        "'; the closed form needs exactly 4");
  return std::make_unique<PalletizerIk>(model, frame, std::move(bodies));
}
std::unique_ptr<AnalyticIk> makeStewartIk(const Model& model, int frame) {
  std::vector<int> bodies = detail::ikMovingJoints(model, frame);
  if (bodies.size() != 6)
    throw ArgumentError("analytic IK 'stewart': " + std::to_string(bodies.size()) +
                        " independent joints move frame '" + model.frames[frame].name +
                        "'; the closed form needs exactly 6 legs");
  return std::make_unique<StewartIk>(model, frame, std::move(bodies));
}

}  // namespace modyn
