// One candidate against the task: model, IK per pose, collisions, torques,
// manipulability (docs/design.md#evaluation).
#include "modyn/design/evaluate.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "design/indexed_name.hpp"
#include "modyn/algorithms/dynamics.hpp"
#include "modyn/algorithms/jacobian.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/design/collision.hpp"
#include "modyn/errors.hpp"
#include "modyn/ik/numerical_ik.hpp"
#include "modyn/modular/model_builder.hpp"

namespace modyn::design {

ObjectiveWeights parseObjective(const std::string& text) {
  ObjectiveWeights w;
  const auto slot = [&](const std::string& name) -> double& {
    if (name == "modules") return w.modules;
    if (name == "dof") return w.dof;
    if (name == "mass") return w.mass;
    if (name == "torque") return w.torque;
    if (name == "manipulability") return w.manipulability;
    throw ArgumentError("unknown objective '" + name +
                        "'; the objectives are modules, dof, mass, torque, manipulability, or a "
                        "weighted sum such as mass=1,torque=0.01");
  };
  std::stringstream s(text);
  std::string item;
  bool any = false;
  while (std::getline(s, item, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) {
      slot(item) = 1.0;
    } else {
      double v = 0.0;
      try {
        size_t used = 0;
        v = std::stod(item.substr(eq + 1), &used);
        if (used != item.size() - eq - 1) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        throw ArgumentError("objective '" + item + "': the weight must be a number");
      }
      if (!std::isfinite(v) || v < 0.0)
        throw ArgumentError("objective '" + item + "': the weight must be finite and >= 0");
      slot(item.substr(0, eq)) = v;
    }
    any = true;
  }
  if (!any)
    throw ArgumentError("empty objective; give modules, dof, mass, torque or manipulability");
  return w;
}

std::uint64_t signatureHash(const std::vector<std::int64_t>& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::int64_t v : s)
    for (int b = 0; b < 8; ++b) {
      h ^= static_cast<std::uint64_t>(v >> (8 * b)) & 0xffU;
      h *= 1099511628211ULL;
    }
  return h;
}

bool better(const Evaluation& a, const Evaluation& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) {
    if (a.score != b.score) return a.score < b.score;
  } else {
    if (a.reached != b.reached) return a.reached > b.reached;
    if (a.miss != b.miss) return a.miss < b.miss;
  }
  const Objectives &x = a.objectives, &y = b.objectives;
  if (x.modules != y.modules) return x.modules < y.modules;
  if (x.dof != y.dof) return x.dof < y.dof;
  if (x.mass != y.mass) return x.mass < y.mass;
  if (x.torque != y.torque) return x.torque < y.torque;
  return x.manipulability > y.manipulability;
}

Evaluator::Evaluator(const SearchSpace& space, const Task& task, const ObjectiveWeights& weights)
    : space_(space), task_(task), weights_(weights) {
  // Everything in the base module's frame, where the generated model lives.
  const Transform base_T_world = task.base_placement.inverse();
  for (TaskPose& p : task_.poses) p.pose = base_T_world * p.pose;
  for (ObstacleBox& b : task_.obstacles) {
    b.center = base_T_world.R * b.center + base_T_world.p;
    b.R = base_T_world.R * b.R;
  }
  gravity_ = base_T_world.R * Vector3(0.0, 0.0, -9.81);
}

namespace {

// Yoshikawa's manipulability of the rows the pose constrains: the product of
// the singular values.
double manipulability(const Matrix6X& J, bool position_only) {
  const MatrixX A = position_only ? MatrixX(J.topRows(3)) : MatrixX(J);
  const Eigen::JacobiSVD<MatrixX> svd(A);
  double m = 1.0;
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i) m *= svd.singularValues()(i);
  return m;
}

class Run {
 public:
  Run(const Evaluator& ev, const Candidate& c) : ev_(ev), t_(ev.task()), c_(c) {}

  Evaluation evaluate(const Vector3& gravity) {
    Evaluation e;
    const SearchSpace& space = ev_.space();
    e.objectives.modules = c_.modules();
    e.objectives.dof = c_.dof();
    const modular::AssemblySpec spec = toAssembly(space, c_);
    const std::unique_ptr<Manipulator> robot = modular::assemble(*space.catalogue, spec);
    Model model = robot->model();
    model.gravity = gravity;
    Data data(model);
    e.objectives.mass = model.totalMass();
    const int tool = model.frameId("tool");
    const std::vector<CapsuleSegment> capsules = designCapsules(model, space, c_);
    const std::uint64_t seed = signatureHash(signature(space, c_)) ^ t_.seed;
    ExternalForces fext(model);

    // A bound on the reach: the distances between successive joint origins
    // (and the tool point) do not change with revolute joints; a prismatic
    // joint adds its stroke.
    forwardKinematics(model, data, VectorX::Zero(model.nq));
    updateFramePlacements(model, data);
    double reach = 0.0;
    Vector3 first = Vector3::Zero(), prev = Vector3::Zero();
    for (int k = 1; k <= c_.dof(); ++k) {
      const Vector3 p =
          data.oMf[static_cast<size_t>(model.frameId(indexedName("j", k) + "_mount"))].p;
      if (k == 1) first = p;
      reach += (p - prev).norm() * (k > 1 ? 1.0 : 0.0);
      const modular::JointModule& jm =
          space.catalogue->joints[static_cast<size_t>(c_.joints[static_cast<size_t>(k - 1)])];
      if (jm.kind == JointKind::Prismatic)
        reach += std::isfinite(jm.limits.upper - jm.limits.lower)
                     ? std::max(std::abs(jm.limits.lower), std::abs(jm.limits.upper))
                     : 1e9;
      prev = p;
    }
    reach += (data.oMf[static_cast<size_t>(tool)].p - prev).norm();

    IkOptions opt;
    opt.position_tolerance = t_.position_tolerance;
    opt.orientation_tolerance = t_.orientation_tolerance;
    opt.time_budget = std::chrono::microseconds(60'000'000);  // never binding: restarts decide
    opt.max_restarts = t_.ik_restarts;
    NumericalIk pose_ik(model, tool, opt);
    opt.target = IkTarget::Position;
    NumericalIk position_ik(model, tool, opt);
    std::mt19937_64 rng(seed);

    VectorX q0 = VectorX::Zero(model.nq);  // the first guess: zero, within the limits
    for (Eigen::Index i = 0; i < q0.size(); ++i)
      q0(i) = std::clamp(0.0, pose_ik.lower()(i), pose_ik.upper()(i));
    e.objectives.manipulability = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < t_.poses.size(); ++k) {
      const TaskPose& tp = t_.poses[k];
      PoseResult pr;
      const double gap = (tp.pose.p - first).norm() - reach;
      if (gap > t_.position_tolerance) {
        pr.position_error = gap;
        pr.q = q0;
        pr.note = "out of reach (at least " + num(gap) + " m beyond the arm's reach)";
        fail(e, k, pr);
        continue;
      }
      NumericalIk& ik = tp.position_only ? position_ik : pose_ik;
      IkResult best;
      bool found = false;
      std::string collision;
      for (int attempt = 0; attempt < 4 && !found; ++attempt) {
        ik.reseed(seed + 7919 * k + attempt);
        VectorX start = q0;
        if (attempt > 0) randomWithin(ik, rng, start);
        IkResult r;
        const bool ok = ik.solve(tp.pose, start, r);
        if (attempt == 0 || r.position_error < best.position_error) best = r;
        if (!ok) break;  // the restarts have searched already: only collisions ask for more
        forwardKinematics(model, data, r.q);
        updateFramePlacements(model, data);
        const CollisionReport cr = checkCollisions(model, data, capsules, t_.collision_radius,
                                                   t_.obstacles, t_.self_collision);
        if (cr.collides) {
          collision = cr.what;
          continue;
        }
        best = r;
        found = true;
      }
      pr.position_error = best.position_error;
      pr.orientation_error = tp.position_only ? 0.0 : best.orientation_error;
      pr.q = best.q;
      if (!found) {
        pr.note = collision.empty() ? std::string("IK: ") + best.message()
                                    : "every solution found collides: " + collision;
        fail(e, k, pr);
        continue;
      }
      pr.reached = true;
      ++e.reached;
      q0 = best.q;
      torque(model, data, fext, tool, best.q, VectorX::Zero(model.nv), e,
             "pose " + std::to_string(k + 1));
      e.objectives.manipulability = std::min(
          e.objectives.manipulability,
          manipulability(computeFrameJacobian(model, data, best.q, tool), tp.position_only));
      e.poses.push_back(pr);
    }
    if (e.reached < static_cast<int>(t_.poses.size())) {
      e.objectives.manipulability = 0.0;
      return e;
    }
    for (const TaskPath& path : t_.paths)
      followPath(model, data, fext, tool, capsules, position_ik, pose_ik, path, e);
    e.feasible = e.reason.empty();
    e.score = ev_.weights().score(e.objectives);
    return e;
  }

 private:
  static std::string num(double v) {
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
  }

  void fail(Evaluation& e, size_t k, PoseResult& pr) const {
    e.miss += pr.position_error;
    if (e.reason.empty()) e.reason = "pose " + std::to_string(k + 1) + ": " + pr.note;
    e.poses.push_back(pr);
  }

  static void randomWithin(const NumericalIk& ik, std::mt19937_64& rng, VectorX& q) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double lo = std::isfinite(ik.lower()(i)) ? ik.lower()(i) : -M_PI;
      const double hi = std::isfinite(ik.upper()(i)) ? ik.upper()(i) : M_PI;
      q(i) = lo + u(rng) * (hi - lo);
    }
  }

  // Static (v = 0) or moving (v, a = 0) joint torques with the payload's
  // weight at the tool; the peak and its ratio to each joint's effort limit.
  void torque(const Model& model, Data& data, ExternalForces& fext, int tool, const VectorX& q,
              const VectorX& v, Evaluation& e, const std::string& where) const {
    fext.clear();
    if (t_.payload_mass > 0.0) {
      forwardKinematics(model, data, q);
      const Transform& T = updateFramePlacement(model, data, tool);
      const Vector3 f = t_.payload_mass * model.gravity;
      fext.addAtFrame(data, tool, Force(f, (T.R * t_.payload_com).cross(f)));
    }
    const VectorX& tau = rnea(model, data, q, v, VectorX::Zero(model.nv), fext.bodyForces());
    for (int b = 1; b < model.nbodies; ++b) {
      if (model.isCoupled(b) || model.nv_joint[static_cast<size_t>(b)] != 1) continue;
      const double t = std::abs(tau(model.idx_v[static_cast<size_t>(b)]));
      const double limit = model.limits[static_cast<size_t>(b)].effort;
      e.objectives.torque = std::max(e.objectives.torque, t);
      const double ratio = std::isfinite(limit) && limit > 0.0 ? t / limit : 0.0;
      e.objectives.torque_ratio = std::max(e.objectives.torque_ratio, ratio);
      if (ratio > 1.0 && e.reason.empty())
        e.reason = where + ": joint " + model.joint_names[static_cast<size_t>(b)] + " needs " +
                   num(t) + " N m, more than its module's limit " + num(limit);
    }
  }

  void followPath(const Model& model, Data& data, ExternalForces& fext, int tool,
                  const std::vector<CapsuleSegment>& capsules, NumericalIk& position_ik,
                  NumericalIk& pose_ik, const TaskPath& path, Evaluation& e) const {
    const VectorX qa = e.poses[static_cast<size_t>(path.from)].q,
                  qb = e.poses[static_cast<size_t>(path.to)].q;
    const TaskPose &a = t_.poses[static_cast<size_t>(path.from)],
                   &b = t_.poses[static_cast<size_t>(path.to)];
    const bool position_only = a.position_only || b.position_only;
    const int n = path.samples;
    const double dt = path.duration > 0.0 ? path.duration / (n + 1) : 0.0;
    const std::string where =
        "path " + std::to_string(path.from + 1) + "-" + std::to_string(path.to + 1);
    std::vector<VectorX> qs;
    qs.push_back(qa);
    VectorX q = qa;
    const Eigen::Quaterniond ra(a.pose.R), rb(b.pose.R);
    for (int i = 1; i <= n; ++i) {
      const double s = static_cast<double>(i) / (n + 1);
      if (path.kind == TaskPath::Kind::Joint) {
        q = qa + s * (qb - qa);
      } else {
        Transform target;
        target.p = a.pose.p + s * (b.pose.p - a.pose.p);
        target.R = ra.slerp(s, rb).toRotationMatrix();
        NumericalIk& ik = position_only ? position_ik : pose_ik;
        IkResult r;
        if (!ik.solve(target, q, r)) {
          if (e.reason.empty())
            e.reason = where + ": IK fails at sample " + std::to_string(i) + ": " + r.message();
          return;
        }
        q = r.q;
      }
      qs.push_back(q);
    }
    qs.push_back(qb);
    for (size_t i = 1; i + 1 < qs.size(); ++i) {
      forwardKinematics(model, data, qs[i]);
      updateFramePlacements(model, data);
      const CollisionReport cr = checkCollisions(model, data, capsules, t_.collision_radius,
                                                 t_.obstacles, t_.self_collision);
      if (cr.collides && e.reason.empty())
        e.reason = where + ": sample " + std::to_string(i) + " collides: " + cr.what;
      const VectorX v =
          dt > 0.0 ? VectorX((qs[i + 1] - qs[i - 1]) / (2.0 * dt)) : VectorX::Zero(model.nv);
      torque(model, data, fext, tool, qs[i], v, e, where);
    }
  }

  const Evaluator& ev_;
  const Task& t_;
  const Candidate& c_;
};

}  // namespace

Evaluation Evaluator::evaluate(const Candidate& c) const {
  return Run(*this, c).evaluate(gravity_);
}

}  // namespace modyn::design
