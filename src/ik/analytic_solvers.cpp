// Closed-form solvers on the product of exponentials of the model's joints:
// T(q) = e1(q1) ... e6(q6) M, e_k the rotation q_k about joint k's axis at
// q = 0 (direction w_k through point p_k, world), M = world_T_frame at q = 0.
// With G = T_target M^-1 = e1 ... e6, each solver peels joints off with
// Paden-Kahan-type subproblems (ik::subproblem1..4).
#include <cmath>

#include "modyn/errors.hpp"
#include "modyn/ik/analytic_ik.hpp"
#include "modyn/math/lie.hpp"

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

}  // namespace

std::unique_ptr<AnalyticIk> makeUrIk(const Model& model, int frame) {
  return std::make_unique<UrIk>(model, frame);
}
std::unique_ptr<AnalyticIk> makePieperIk(const Model& model, int frame) {
  return std::make_unique<PieperIk>(model, frame);
}

}  // namespace modyn
