#include "modyn/ik/numerical_ik.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <numbers>

#include "modyn/algorithms/jacobian.hpp"
#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"
#include "moving_joints.hpp"

namespace modyn {

namespace {
using Clock = std::chrono::steady_clock;

// t0 + budget, saturated at the clock's end: a budget of 9.2e15 us (about
// 292 years) or more overflows the clock's nanosecond count, which would put
// the deadline in the past.
Clock::time_point deadlineAfter(Clock::time_point t0, std::chrono::microseconds budget) {
  if (budget <= std::chrono::microseconds::zero()) return t0;
  const auto room =
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::time_point::max() - t0);
  if (budget >= room) return Clock::time_point::max();
  return t0 + std::chrono::duration_cast<Clock::duration>(budget);
}

// Restores the solver's options when solveMany() leaves, also by an exception.
struct OptionsRestorer {
  IkOptions& options;
  IkOptions saved;
  ~OptionsRestorer() { options = saved; }
};
}  // namespace

const char* toString(IkStatus s) {
  switch (s) {
    case IkStatus::Success:
      return "success";
    case IkStatus::BudgetExhausted:
      return "unreachable within budget";
    case IkStatus::JointLimits:
      return "blocked by joint limits";
    case IkStatus::NotConverged:
      return "not converged";
  }
  return "?";
}

std::string IkResult::message() const {
  if (success) return "success";
  std::string m = toString(status);
  switch (status) {
    case IkStatus::BudgetExhausted:
      m += ": no configuration within tolerance found in the time budget (" +
           std::to_string(restarts) + " restarts); the target is likely out of reach";
      break;
    case IkStatus::JointLimits:
      m += ": the closest configuration found has joints at their limits, and without the limits "
           "the target is reached from it";
      break;
    default:
      break;
  }
  return m;
}

namespace {
double wrapAngle(double x) {
  return std::remainder(x, 2.0 * std::numbers::pi);
}

}  // namespace

namespace detail {

std::vector<int> ikMovingJoints(const Model& model, int frame) {
  std::vector<int> path = chainJoints(model, frame);
  if (model.loops.empty()) return path;
  std::vector<char> in(model.nbodies, 0);
  for (int b : path) in[b] = 1;
  std::vector<char> group_done(model.closure_groups.size(), 0);
  for (size_t k = 0; k < path.size(); ++k) {  // grows while it is walked
    const int b = path[k];
    if (!model.isDependent(b) || group_done[model.group_of[b]]) continue;
    const ClosureGroup& g = model.closure_groups[model.group_of[b]];
    group_done[model.group_of[b]] = 1;
    for (int l = g.first_loop; l < g.first_loop + g.nloops; ++l)
      for (int j : model.loops[l].path)
        if (!in[j]) {
          in[j] = 1;
          path.push_back(j);
        }
  }
  std::vector<int> out;
  for (int b = 1; b < model.nbodies; ++b)  // parents come before children
    if (in[b] && !model.isDependent(b) && model.nv_joint[b] > 0) out.push_back(b);
  return out;
}

}  // namespace detail

NumericalIk::NumericalIk(const Model& model, const std::string& frame, const IkOptions& options)
    : NumericalIk(model, model.frameId(frame), options) {}

NumericalIk::NumericalIk(const Model& model, int frame, const IkOptions& options)
    : model_(model), frame_(frame), options_(options), data_(model), rng_(options.seed) {
  const std::vector<int> bodies = detail::ikMovingJoints(model, frame);
  if (!model.loops.empty() && options_.formulation == Formulation::DenavitHartenberg)
    throw ArgumentError(
        "inverse kinematics: the Denavit-Hartenberg formulation takes serial chains; model '" +
        model.name + "' has closed loops");
  for (int b : bodies) {
    if (!isScalar(model.joint_type[b]))
      throw ArgumentError("inverse kinematics: joint '" + model.joint_names[b] +
                          "' on the path to frame '" + model.frames[frame].name + "' is a " +
                          toString(model.joint_type[b]) +
                          " joint; only one-coordinate joints are supported");
    if (model.isCoupled(b))
      throw ArgumentError(
          "inverse kinematics: joint '" + model.joint_names[b] + "' on the path to frame '" +
          model.frames[frame].name +
          "' is coupled (mimic) to another joint; the IK solvers take independent joints only");
    chain_q_.push_back(model.idx_q[b]);
    chain_v_.push_back(model.idx_v[b]);
    const JointLimits& l = model.limits[b];
    const bool revolute =
        isRevolute(model.joint_type[b]) || model.joint_type[b] == JointType::Screw;
    wraps_.push_back(revolute && !std::isfinite(l.lower) && !std::isfinite(l.upper) ? 1 : 0);
  }
  n_ = static_cast<int>(chain_q_.size());
  if (n_ == 0)
    throw ArgumentError("inverse kinematics: no joint moves frame '" + model.frames[frame].name +
                        "'");
  if (options_.formulation == Formulation::DenavitHartenberg) dh_ = dhFromModel(model, frame);

  lo_ = VectorX::Constant(model.nq, -std::numeric_limits<double>::infinity());
  hi_ = VectorX::Constant(model.nq, std::numeric_limits<double>::infinity());
  clo_.resize(n_);
  chi_.resize(n_);
  rlo_.resize(n_);
  rhi_.resize(n_);
  for (int k = 0; k < n_; ++k) {
    const int b = bodies[k];
    const JointLimits& l = model.limits[b];
    if (l.lower > l.upper)
      throw ArgumentError("inverse kinematics: joint '" + model.joint_names[b] +
                          "' has lower limit above its upper limit");
    clo_(k) = l.lower;
    chi_(k) = l.upper;
    lo_(chain_q_[k]) = l.lower;
    hi_(chain_q_[k]) = l.upper;
    const double span = isPrismatic(model.joint_type[b]) ? 1.0 : std::numbers::pi;
    rlo_(k) = std::isfinite(l.lower) ? l.lower : std::min(-span, l.upper - 2 * span);
    rhi_(k) = std::isfinite(l.upper) ? l.upper : std::max(span, l.lower + 2 * span);
  }
  qfull_ = VectorX::Zero(model.nq);
  qc_.resize(n_);
  qn_.resize(n_);
  dq_.resize(n_);
  best_.resize(n_);
  start_.resize(n_);
  J_.resize(6, n_);
  Jw_.resize(6, n_);
  Jd_.resize(6, n_);
}

bool NumericalIk::withinLimits(ConstVectorRef q, double eps) const {
  for (int k = 0; k < n_; ++k) {
    const double x = q(chain_q_[k]);
    if (!(x >= clo_(k) - eps && x <= chi_(k) + eps)) return false;
  }
  return true;
}

void NumericalIk::project(VectorX& x) const {
  for (int k = 0; k < n_; ++k) {
    if (wraps_[k]) {
      if (std::abs(x(k)) > std::numbers::pi) x(k) = wrapAngle(x(k));
    } else if (!unconstrained_) {
      x(k) = std::min(std::max(x(k), clo_(k)), chi_(k));
    }
  }
}

void NumericalIk::randomChain(VectorX& x) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < n_; ++k) x(k) = rlo_(k) + (rhi_(k) - rlo_(k)) * u(rng_);
}

bool NumericalIk::evalPose(const VectorX& x) {
  if (!dh_.empty()) {
    dh_.poseAndJacobian(x.data(), T_, Jd_);
    return true;
  }
  for (int k = 0; k < n_; ++k) qfull_(chain_q_[k]) = x(k);
  if (model_.loops.empty()) {
    T_ = framePlacement(model_, data_, qfull_, frame_);
    return true;
  }
  try {
    T_ = framePlacement(model_, data_, qfull_, frame_);
  } catch (const ClosureError&) {
    return false;
  }
  return true;
}

void NumericalIk::evalJacobian() {
  if (!dh_.empty()) {
    if (options_.error == ErrorModel::Se3Log) {
      // Spatial Jacobian from the world-aligned one: v_world = v - p x w.
      for (int k = 0; k < n_; ++k) {
        J_.col(k).tail<3>() = Jd_.col(k).tail<3>();
        J_.col(k).head<3>() = Jd_.col(k).head<3>() - T_.p.cross(Jd_.col(k).tail<3>());
      }
    } else {
      J_ = Jd_;
    }
    return;
  }
  const ReferenceFrame rf =
      options_.error == ErrorModel::Se3Log ? ReferenceFrame::World : ReferenceFrame::WorldAligned;
  const Matrix6X& J = frameJacobian(model_, data_, frame_, rf);
  for (int k = 0; k < n_; ++k) J_.col(k) = J.col(chain_v_[k]);
}

double NumericalIk::evalError(const Transform& target, Vector6& e, double& perr,
                              double& oerr) const {
  const Vector3 dp = target.p - T_.p;
  const Matrix3 dR = target.R * T_.R.transpose();
  const Vector3 w = logSO3(dR);
  perr = dp.norm();
  oerr = w.norm();
  if (options_.error == ErrorModel::Se3Log) {
    e = logSE3(Transform(dR, target.p - dR * T_.p)).vector();  // log(T_d T^-1)
  } else {
    e.head<3>() = dp;
    e.tail<3>() = w;
  }
  if (options_.target == IkTarget::Position) {
    if (options_.error == ErrorModel::Se3Log) e.head<3>() = dp;
    e.tail<3>().setZero();
  }
  return 0.5 * e.squaredNorm();
}

bool NumericalIk::converged(double perr, double oerr) const {
  if (perr > options_.position_tolerance) return false;
  return options_.target == IkTarget::Position || oerr <= options_.orientation_tolerance;
}

bool NumericalIk::attempt(const Transform& target, int& iterations,
                          const std::chrono::steady_clock::time_point& deadline) {
  Vector6 e, en;
  double perr, oerr, nperr, noerr;
  project(qc_);
  if (!evalPose(qc_)) return false;  // the loops do not close at the start: restart
  acceptClosure(model_, data_);
  double E = evalError(target, e, perr, oerr);
  if (E < best_cost_) {
    best_cost_ = E;
    best_ = qc_;
  }
  double mu = 0.1;
  int slow = 0;
  bool jacobian_valid = false;
  const bool position_only = options_.target == IkTarget::Position;
  for (int it = 0; it < options_.max_iterations; ++it) {
    if (converged(perr, oerr)) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    if (!jacobian_valid) {
      evalJacobian();
      jacobian_valid = true;
    }
    const double lambda = mu * (E + options_.damping_bias);
    // Damped least-squares step; joints that the step would push through a
    // limit are then locked at it and the step is solved again for the others.
    Jw_ = J_;
    Vector6 r = e;
    dq_.setZero();
    for (int pass = 0; pass < 2; ++pass) {
      if (position_only) {
        Matrix3 A;
        A.noalias() = Jw_.topRows<3>() * Jw_.topRows<3>().transpose();
        A.diagonal().array() += lambda;
        const Vector3 y = A.llt().solve(r.head<3>());
        qn_.noalias() = Jw_.topRows<3>().transpose() * y;
      } else {
        Matrix6 A;
        A.noalias() = Jw_ * Jw_.transpose();
        A.diagonal().array() += lambda;
        const Vector6 y = A.llt().solve(r);
        qn_.noalias() = Jw_.transpose() * y;
      }
      dq_ += qn_;
      if (pass == 1 || unconstrained_) break;
      bool locked = false;
      for (int k = 0; k < n_; ++k) {
        if (wraps_[k]) continue;
        const double x = qc_(k) + dq_(k);
        const double bound = x < clo_(k) ? clo_(k) : (x > chi_(k) ? chi_(k) : x);
        if (bound == x) continue;
        locked = true;
        dq_(k) = bound - qc_(k);
        Jw_.col(k).setZero();
      }
      if (!locked) break;
      // Residual left for the free joints once the locked ones sit at their bounds.
      r = e;
      for (int k = 0; k < n_; ++k)
        if (Jw_.col(k).isZero(0.0)) r.noalias() -= J_.col(k) * dq_(k);
      for (int k = 0; k < n_; ++k)  // the second pass adds the free joints' step
        if (!Jw_.col(k).isZero(0.0)) dq_(k) = 0.0;
    }
    qn_ = qc_ + dq_;
    project(qn_);
    const bool closes = evalPose(qn_);
    ++iterations;
    const double En =
        closes ? evalError(target, en, nperr, noerr) : std::numeric_limits<double>::infinity();
    if (En < E) {
      acceptClosure(model_, data_);  // the loops follow the accepted steps
      slow = (En > 0.9 * E) ? slow + 1 : 0;
      qc_.swap(qn_);
      e = en;
      perr = nperr;
      oerr = noerr;
      E = En;
      jacobian_valid = false;
      mu = std::max(mu * 0.5, 1e-3);
      if (E < best_cost_) {
        best_cost_ = E;
        best_ = qc_;
      }
      if (slow >= 5 && !converged(perr, oerr)) return false;  // stagnation: restart
    } else {
      // qc_ stays; the model data now holds qn_ (or a failed closure), but J_
      // (a copy) is still J(qc_).
      mu *= 8.0;
      if (mu > 1e6) return false;
    }
  }
  return converged(perr, oerr);
}

bool NumericalIk::solve(const Transform& target, ConstVectorRef q0, IkResult& result) {
  const auto t0 = std::chrono::steady_clock::now();
  checkConfiguration(model_, q0);
  if (!q0.allFinite())
    throw ArgumentError("inverse kinematics: the initial guess q0 has non-finite entries");
  if (!target.R.allFinite() || !target.p.allFinite())
    throw ArgumentError("inverse kinematics: the target pose has non-finite entries");
  const auto deadline = deadlineAfter(t0, options_.time_budget);
  if (result.q.size() != model_.nq) result.q.resize(model_.nq);
  qfull_ = q0;
  for (int k = 0; k < n_; ++k) qc_(k) = q0(chain_q_[k]);
  best_cost_ = std::numeric_limits<double>::infinity();
  best_ = qc_;
  int iterations = 0, restarts = 0;
  bool ok = false;
  for (;;) {
    ok = attempt(target, iterations, deadline);
    if (ok) {
      best_ = qc_;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    if (options_.max_restarts >= 0 && restarts >= options_.max_restarts) break;
    ++restarts;
    randomChain(qc_);
  }
  // Report the best configuration, its errors measured on the model itself.
  result.q = q0;
  for (int k = 0; k < n_; ++k) result.q(chain_q_[k]) = best_(k);
  for (int k = 0; k < n_; ++k) qfull_(chain_q_[k]) = best_(k);
  const Transform& T = framePlacement(model_, data_, qfull_, frame_);
  result.position_error = (target.p - T.p).norm();
  result.orientation_error = logSO3(target.R * T.R.transpose()).norm();
  result.success = ok && converged(result.position_error, result.orientation_error);
  result.iterations = iterations;
  result.restarts = restarts;
  if (result.success) {
    result.status = IkStatus::Success;
  } else {
    bool at_limit = false;
    for (int k = 0; k < n_; ++k) {
      if (wraps_[k]) continue;
      const double tol = 1e-9 * (1.0 + std::abs(best_(k)));
      if (best_(k) <= clo_(k) + tol || best_(k) >= chi_(k) - tol) at_limit = true;
    }
    // Blocked by the limits, or out of reach? With joints pinned at limits,
    // iterate once more from the best configuration with the limits lifted:
    // if that converges, the limits are what stands in the way.
    bool limits_block = false;
    if (at_limit) {
      start_ = best_;
      const double saved_cost = best_cost_;
      unconstrained_ = true;
      qc_ = best_;
      int extra = 0;
      limits_block =
          attempt(target, extra, std::chrono::steady_clock::now() + std::chrono::milliseconds(1));
      unconstrained_ = false;
      best_ = start_;
      best_cost_ = saved_cost;
    }
    if (limits_block)
      result.status = IkStatus::JointLimits;
    else if (options_.max_restarts == 0)
      result.status = IkStatus::NotConverged;
    else
      result.status = IkStatus::BudgetExhausted;
  }
  result.time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return result.success;
}

void NumericalIk::poseError(const Transform& target, ConstVectorRef q, double& position_error,
                            double& orientation_error) {
  checkConfiguration(model_, q);
  const Transform& T = framePlacement(model_, data_, q, frame_);
  position_error = (target.p - T.p).norm();
  orientation_error = logSO3(target.R * T.R.transpose()).norm();
}

int NumericalIk::solveMany(const Transform& target, ConstVectorRef q0, int count,
                           std::vector<IkResult>& solutions, double min_distance) {
  solutions.clear();
  if (count <= 0) return 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = deadlineAfter(t0, options_.time_budget);
  checkConfiguration(model_, q0);
  // Each solve() below is one attempt within what is left of the budget; the
  // caller's options come back however this returns (solve() throws on a
  // non-finite target or q0).
  const OptionsRestorer restore{options_, options_};
  const IkOptions& saved = restore.saved;
  options_.max_restarts = 0;
  int restarts = 0;
  VectorX qstart = q0;
  while (static_cast<int>(solutions.size()) < count) {
    const auto now = std::chrono::steady_clock::now();
    if (now > deadline) break;
    if (saved.max_restarts >= 0 && restarts > saved.max_restarts) break;
    options_.time_budget =
        deadline == Clock::time_point::max()
            ? std::chrono::microseconds::max()
            : std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    IkResult r;
    if (solve(target, qstart, r)) {
      bool distinct = true;
      for (const IkResult& s : solutions)
        if ((s.q - r.q).cwiseAbs().maxCoeff() <= min_distance) distinct = false;
      if (distinct) {
        r.restarts = restarts;
        r.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                        .count();
        solutions.push_back(std::move(r));
      }
    }
    ++restarts;
    qstart = q0;
    randomChain(qc_);
    for (int k = 0; k < n_; ++k) qstart(chain_q_[k]) = qc_(k);
  }
  return static_cast<int>(solutions.size());
}

}  // namespace modyn
