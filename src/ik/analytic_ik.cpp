#include "modyn/ik/analytic_ik.hpp"

#include <cmath>
#include <mutex>
#include <numbers>

#include "modyn/algorithms/dh.hpp"
#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"

namespace modyn {

namespace {
// Slack for acos / sqrt arguments that rounding pushed just outside their domain.
constexpr double kSlack = 1e-9;
}  // namespace

namespace ik {

double subproblem1(const Vector3& w, const Vector3& u, const Vector3& v) {
  const Vector3 up = u - w.dot(u) * w;
  const Vector3 vp = v - w.dot(v) * w;
  return std::atan2(w.dot(up.cross(vp)), up.dot(vp));
}

int subproblem2(const Vector3& w1, const Vector3& w2, const Vector3& u, const Vector3& v,
                double t1[2], double t2[2]) {
  // z = Rot(w2, t2) u = Rot(w1, -t1) v keeps w2.z = w2.u, w1.z = w1.v, |z| = |u|.
  // z = a w1 + b w2 + g (w1 x w2).
  const double c = w1.dot(w2);
  const double s2 = 1.0 - c * c;
  const double a = (w1.dot(v) - c * w2.dot(u)) / s2;
  const double b = (w2.dot(u) - c * w1.dot(v)) / s2;
  double g2 = (u.squaredNorm() - a * a - b * b - 2.0 * a * b * c) / s2;
  const double scale = std::max(u.squaredNorm(), 1e-300);
  if (g2 < -kSlack * scale) return 0;
  g2 = std::max(g2, 0.0);
  const Vector3 n = w1.cross(w2);
  const double g = std::sqrt(g2);
  const int count = g2 <= kSlack * kSlack * scale ? 1 : 2;
  for (int k = 0; k < count; ++k) {
    const Vector3 z = a * w1 + b * w2 + (k == 0 ? g : -g) * n;
    t2[k] = subproblem1(w2, u, z);
    t1[k] = subproblem1(w1, z, v);
  }
  return count;
}

int subproblem3(const Vector3& w, const Vector3& u, const Vector3& d, double delta, double t[2]) {
  const Vector3 up = u - w.dot(u) * w;
  const Vector3 dp = d - w.dot(d) * w;
  const double h = w.dot(u - d);
  const double dp2 = delta * delta - h * h;  // squared distance left in the plane
  const double nu = up.norm(), nd = dp.norm();
  if (nu < 1e-12 || nd < 1e-12) return 0;
  const double theta0 = subproblem1(w, up, dp);
  double cphi = (nu * nu + nd * nd - dp2) / (2.0 * nu * nd);
  if (std::abs(cphi) > 1.0 + kSlack) return 0;
  cphi = std::clamp(cphi, -1.0, 1.0);
  const double phi = std::acos(cphi);
  t[0] = theta0 + phi;
  t[1] = theta0 - phi;
  return phi < 1e-12 ? 1 : 2;
}

int subproblem4(const Vector3& w, const Vector3& a, const Vector3& b, double c, double t[2]) {
  const Vector3 bp = b - w.dot(b) * w;
  const double A = a.dot(bp);
  const double B = a.dot(w.cross(bp));
  const double C = c - a.dot(w) * w.dot(b);
  const double rho = std::hypot(A, B);
  if (rho < 1e-12) return 0;
  double x = C / rho;
  if (std::abs(x) > 1.0 + kSlack) return 0;
  x = std::clamp(x, -1.0, 1.0);
  const double base = std::atan2(B, A);
  const double phi = std::acos(x);
  t[0] = base + phi;
  t[1] = base - phi;
  return phi < 1e-12 ? 1 : 2;
}

}  // namespace ik

namespace {
// The frame's chain when it has exactly 6 joints (the 6R solvers).
std::vector<int> sixJoints(const Model& model, int frame, const char* solver) {
  std::vector<int> bodies = chainJoints(model, frame);
  if (bodies.size() != 6)
    throw ArgumentError(std::string("analytic IK '") + solver + "' for frame '" +
                        model.frames[frame].name + "': " + std::to_string(bodies.size()) +
                        " joints move the frame; the closed form needs exactly 6");
  return bodies;
}
}  // namespace

AnalyticIk::AnalyticIk(const Model& model, int frame, const char* solver)
    : AnalyticIk(model, frame, solver, sixJoints(model, frame, solver)) {}

AnalyticIk::AnalyticIk(const Model& model, int frame, const char* solver, std::vector<int> bodies)
    : model_(model), frame_(frame), bodies_(std::move(bodies)), data_(model) {
  const std::string who =
      std::string("analytic IK '") + solver + "' for frame '" + model.frames[frame].name + "': ";
  if (bodies_.empty() || bodies_.size() > 6)
    throw ArgumentError(who + std::to_string(bodies_.size()) +
                        " joints move the frame; a closed form takes 1 to 6");
  for (int b : bodies_) {
    if (!isRevolute(model.joint_type[b]) && !isPrismatic(model.joint_type[b]))
      throw ArgumentError(who + "joint '" + model.joint_names[b] +
                          "' is neither revolute nor prismatic");
    if (model.isCoupled(b))
      throw ArgumentError(who + "joint '" + model.joint_names[b] +
                          "' is coupled (mimic) to another joint");
  }
  // The axes at q = 0, or where the loops do not close there (a leg length
  // of 0), at the assembly configuration.
  VectorX q0 = VectorX::Zero(model.nq);
  try {
    M_ = framePlacement(model, data_, q0, frame);
  } catch (const ClosureError& e) {
    q0 = model.assembly_q_tree.head(model.nq);
    try {
      M_ = framePlacement(model, data_, q0, frame);
    } catch (const ClosureError&) {
      throw ArgumentError(who + "the loops do not close at q = 0: " + e.what());
    }
  }
  for (size_t k = 0; k < bodies_.size(); ++k) {
    const Transform& oMi = data_.oMi[bodies_[k]];
    w_[k] = (oMi.R * model.axis[bodies_[k]]).normalized();
    p_[k] = oMi.p;
  }
}

int AnalyticIk::solveAll(const Transform& target, std::vector<VectorX>& solutions) {
  solutions.clear();
  if (!target.R.allFinite() || !target.p.allFinite())
    throw ArgumentError(std::string("analytic IK '") + name() +
                        "': the target pose has non-finite entries");
  cand_.clear();
  candidates(target, cand_);
  VectorX q = VectorX::Zero(model_.nq);
  for (const auto& c : cand_) {
    bool ok = true;
    for (int k = 0; k < size() && ok; ++k) {
      const JointLimits& l = model_.limits[bodies_[k]];
      double x = c[k];
      if (!std::isfinite(x)) ok = false;
      if (ok && isRevolute(model_.joint_type[bodies_[k]])) {
        x = std::remainder(x, 2.0 * std::numbers::pi);  // (-pi, pi]
        // Into the limits by 2 pi shifts when the canonical angle is outside.
        while (x > l.upper && x - 2.0 * std::numbers::pi >= l.lower) x -= 2.0 * std::numbers::pi;
        while (x < l.lower && x + 2.0 * std::numbers::pi <= l.upper) x += 2.0 * std::numbers::pi;
      }
      if (!(x >= l.lower && x <= l.upper)) ok = false;
      q(model_.idx_q[bodies_[k]]) = x;
    }
    if (!ok) continue;
    Transform T;
    try {
      T = framePlacement(model_, data_, q, frame_);
    } catch (const ClosureError&) {
      continue;  // the loops do not close there: no configuration
    }
    if ((T.p - target.p).norm() > 1e-8 || logSO3(target.R * T.R.transpose()).norm() > 1e-8)
      continue;
    bool distinct = true;
    for (const VectorX& s : solutions)
      if ((s - q).cwiseAbs().maxCoeff() < 1e-7) distinct = false;
    if (distinct) solutions.push_back(q);
  }
  return static_cast<int>(solutions.size());
}

bool AnalyticIk::solveNearest(const Transform& target, ConstVectorRef q_near, VectorX& q) {
  checkConfiguration(model_, q_near);
  std::vector<VectorX> all;
  if (solveAll(target, all) == 0) return false;
  double best = std::numeric_limits<double>::infinity();
  VectorX cand = q_near;
  for (const VectorX& s : all) {
    double dist = 0.0;
    for (int k = 0; k < size(); ++k) {
      const int iq = model_.idx_q[bodies_[k]];
      const JointLimits& l = model_.limits[bodies_[k]];
      // Among x + 2 pi m within the limits, the one nearest to q_near.
      double x = s(iq);
      const double m = std::round((q_near(iq) - x) / (2.0 * std::numbers::pi));
      if (isRevolute(model_.joint_type[bodies_[k]]))
        for (double shift : {m, m - 1.0, m + 1.0}) {
          const double y = s(iq) + 2.0 * std::numbers::pi * shift;
          if (y >= l.lower && y <= l.upper && std::abs(y - q_near(iq)) < std::abs(x - q_near(iq)))
            x = y;
        }
      cand(iq) = x;
      dist += (x - q_near(iq)) * (x - q_near(iq));
    }
    if (dist < best) {
      best = dist;
      q = cand;
    }
  }
  return true;
}

namespace {
struct Registered {
  std::string name;
  AnalyticIkFactory factory;
};
// Registered factories, guarded: registerAnalyticIk and findAnalyticIk may be
// called from several threads. Lookups work on a copy, so that a factory runs
// without the lock (it may itself look up or register solvers).
struct Registry {
  std::mutex mutex;
  std::vector<Registered> entries;
};
Registry& registry() {
  static Registry r;
  return r;
}
template <class F>
std::unique_ptr<AnalyticIk> tryBuild(F&& f, const Model& model, int frame) {
  try {
    return f(model, frame);
  } catch (const ArgumentError&) {
    return nullptr;  // the geometry is not this solver's
  }
}
}  // namespace

void registerAnalyticIk(const std::string& name, AnalyticIkFactory factory) {
  if (!factory) throw ArgumentError("registerAnalyticIk('" + name + "'): the factory is empty");
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.entries.push_back({name, std::move(factory)});
}

std::unique_ptr<AnalyticIk> findAnalyticIk(const Model& model, int frame) {
  std::vector<Registered> entries;
  {
    Registry& r = registry();
    const std::lock_guard<std::mutex> lock(r.mutex);
    entries = r.entries;
  }
  for (size_t k = entries.size(); k-- > 0;)  // the newest registration first
    if (auto s = tryBuild(entries[k].factory, model, frame)) return s;
  if (auto s = tryBuild(makeUrIk, model, frame)) return s;
  if (auto s = tryBuild(makePieperIk, model, frame)) return s;
  if (auto s = tryBuild(makePalletizerIk, model, frame)) return s;
  if (auto s = tryBuild(makeStewartIk, model, frame)) return s;
  return nullptr;
}

}  // namespace modyn
