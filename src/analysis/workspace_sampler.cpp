#include "analysis/workspace_sampler.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "ik/moving_joints.hpp"
#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/jacobian.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/errors.hpp"
#include "modyn/joint/joint_type.hpp"
#include "modyn/math/lie.hpp"

namespace modyn::detail {

namespace {

// splitmix64's finaliser: consecutive inputs give unrelated outputs.
std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace

Stream::Stream(std::uint64_t seed, std::uint64_t key)
    : state_(mix(seed ^ mix(key + 0x632BE59BD9B4E019ULL))) {}

double Stream::next() {
  state_ += 0x9E3779B97F4A7C15ULL;
  return static_cast<double>(mix(state_) >> 11) * 0x1.0p-53;
}

std::vector<SampledCoordinate> sampledCoordinates(const Model& model, int frame) {
  const std::string& name = model.frames[static_cast<std::size_t>(frame)].name;
  std::vector<SampledCoordinate> out;
  for (int b : ikMovingJoints(model, frame)) {
    if (model.isCoupled(b)) continue;  // follows the joint it is coupled to
    const JointType type = model.joint_type[b];
    const JointLimits& l = model.limits[b];
    const std::string joint = "joint '" + model.joint_names[b] + "' (moving frame '" + name + "')";
    if (!isScalar(type))
      throw ArgumentError("workspace: " + joint + " is a " + toString(type) +
                          " joint; only one-coordinate joints can be sampled");
    if (l.lower > l.upper)
      throw ArgumentError("workspace: " + joint + " has its lower limit above its upper limit");
    const bool bounded = std::isfinite(l.lower) && std::isfinite(l.upper);
    const bool angular = isRevolute(type) || type == JointType::Screw;
    if (!bounded && !isRevolute(type))
      throw ArgumentError("workspace: " + joint + " is a " + toString(type) +
                          " joint without limits; give it lower and upper limits to sample it");
    SampledCoordinate c;
    c.q = model.idx_q[b];
    c.v = model.idx_v[b];
    // A revolute joint without (both) limits turns a full turn.
    c.lower = bounded ? l.lower : -std::numbers::pi;
    c.width = bounded ? l.upper - l.lower : 2.0 * std::numbers::pi;
    c.bounded = bounded;
    c.angular = angular;
    out.push_back(c);
  }
  if (out.empty())
    throw ArgumentError("workspace: no joint moves frame '" + name + "'; its workspace is a point");
  return out;
}

SampleEvaluator::SampleEvaluator(const Model& model, int frame,
                                 const std::vector<SampledCoordinate>& coords)
    : model_(model),
      frame_(frame),
      coords_(coords),
      data_(model),
      q_(neutralConfiguration(model)),
      J_(3, static_cast<Eigen::Index>(coords.size())),
      Jpose_(6, static_cast<Eigen::Index>(coords.size())),
      JtJ_(static_cast<Eigen::Index>(coords.size()), static_cast<Eigen::Index>(coords.size())),
      rhs_(static_cast<Eigen::Index>(coords.size())),
      dx_(static_cast<Eigen::Index>(coords.size())),
      xn_(static_cast<Eigen::Index>(coords.size())),
      ldlt_(static_cast<Eigen::Index>(coords.size())) {
  numeric_ = data_.closure.q_ref.size() > 0;
  data_.closure.continuation = false;
  // The passive joints to check: those of the groups the frame's pose needs,
  // which one evaluation marks (at the neutral configuration; whether the
  // loops close there does not matter).
  try {
    framePlacement(model, data_, q_, frame);
  } catch (const ClosureError&) {
  }
  for (int b = 1; b < model.nbodies; ++b) {
    if (!model.isDependent(b) || model.nq_joint[b] != 1) continue;
    if (data_.group_mark[static_cast<std::size_t>(model.group_of[b])] == 0) continue;
    const JointLimits& l = model.limits[b];
    if (std::isfinite(l.lower) || std::isfinite(l.upper)) passive_.push_back(b);
  }
}

void SampleEvaluator::draw(std::uint64_t seed, std::uint64_t index, double* x) const {
  Stream s(seed, index);
  for (std::size_t c = 0; c < coords_.size(); ++c)
    x[c] = coords_[c].lower + coords_[c].width * s.next();
}

SampleStatus SampleEvaluator::evaluate(const double* x, Vector3& position) {
  for (std::size_t c = 0; c < coords_.size(); ++c) q_(coords_[c].q) = x[c];
  try {
    position = framePlacement(model_, data_, q_, frame_).p;
  } catch (const ClosureError&) {
    return SampleStatus::NoClosure;
  }
  for (int b : passive_) {
    const double v = data_.q_tree(model_.idx_q[b]);
    if (v < model_.limits[b].lower || v > model_.limits[b].upper) return SampleStatus::PassiveLimit;
  }
  return SampleStatus::Reached;
}

void SampleEvaluator::startFromAssembly() {
  if (!numeric_) return;
  data_.closure.q_ref = model_.assembly_q_tree;
  data_.closure.G_ref = model_.assembly_G;
}

bool SampleEvaluator::startFrom(const double* x, const double* tree) {
  if (!numeric_) return true;
  data_.closure.q_ref = Eigen::Map<const VectorX>(tree, model_.nq_tree);
  Vector3 p;
  if (evaluate(x, p) == SampleStatus::NoClosure) return false;
  acceptClosure(model_, data_);  // and its G, the next steps' predictor
  return true;
}

bool SampleEvaluator::stepTowards(const double* x, const Vector3& target, double* out) {
  for (std::size_t c = 0; c < coords_.size(); ++c) q_(coords_[c].q) = x[c];
  Vector3 p;
  try {
    p = framePlacement(model_, data_, q_, frame_).p;
    const Matrix6X& J = computeFrameJacobian(model_, data_, q_, frame_);
    for (std::size_t c = 0; c < coords_.size(); ++c)
      J_.col(static_cast<Eigen::Index>(c)) = J.block<3, 1>(0, coords_[c].v);
  } catch (const ClosureError&) {
    return false;
  }
  // Damped, so that a step at a singular configuration stays small.
  Matrix3 A = J_ * J_.transpose();
  A.diagonal().array() += 1e-9 + 1e-6 * A.trace();
  const Vector3 w = A.ldlt().solve(target - p);
  for (std::size_t c = 0; c < coords_.size(); ++c) {
    out[c] = x[c] + J_.col(static_cast<Eigen::Index>(c)).dot(w);
    if (coords_[c].bounded)
      out[c] = std::clamp(out[c], coords_[c].lower, coords_[c].lower + coords_[c].width);
  }
  return true;
}

bool SampleEvaluator::solvePose(const double* x0, const double* tree0, const Transform& target,
                                double position_tolerance, double orientation_tolerance,
                                double* x) {
  constexpr int kIterations = 40;
  const auto n = static_cast<Eigen::Index>(coords_.size());
  if (tree0 != nullptr) {
    if (!startFrom(x0, tree0)) return false;
  } else {
    startFromAssembly();
  }
  std::copy_n(x0, coords_.size(), x);
  Vector3 p;
  if (evaluate(x, p) == SampleStatus::NoClosure) return false;
  auto error = [&](Vector6& e) {
    e.head<3>() = target.p - pose().p;
    e.tail<3>() = logSO3(target.R * pose().R.transpose());
  };
  Vector6 e;
  error(e);
  for (int it = 0; it < kIterations; ++it) {
    if (e.head<3>().norm() <= position_tolerance && e.tail<3>().norm() <= orientation_tolerance) {
      for (std::size_t c = 0; c < coords_.size(); ++c) q_(coords_[c].q) = x[c];
      return evaluate(x, p) == SampleStatus::Reached;  // the passive joints' limits
    }
    if (numeric_) acceptClosure(model_, data_);  // the next step starts from here
    for (std::size_t c = 0; c < coords_.size(); ++c) q_(coords_[c].q) = x[c];
    try {
      const Matrix6X& J = computeFrameJacobian(model_, data_, q_, frame_);
      for (std::size_t c = 0; c < coords_.size(); ++c)
        Jpose_.col(static_cast<Eigen::Index>(c)) = J.col(coords_[c].v);
    } catch (const ClosureError&) {
      return false;
    }
    // Damped: a direction the frame cannot move in (a planar robot's z) gets
    // no step rather than an infinite one.
    JtJ_.noalias() = Jpose_.transpose() * Jpose_;
    JtJ_.diagonal().array() += 1e-12 + 1e-10 * JtJ_.trace();
    rhs_.noalias() = Jpose_.transpose() * e;
    ldlt_.compute(JtJ_);
    dx_ = ldlt_.solve(rhs_);
    // Halve the step until the loops close and the error decreases.
    const double E = e.squaredNorm();
    bool accepted = false;
    for (int h = 0; h < 8 && !accepted; ++h, dx_ *= 0.5) {
      for (Eigen::Index c = 0; c < n; ++c) {
        xn_(c) = x[c] + dx_(c);
        const SampledCoordinate& sc = coords_[static_cast<std::size_t>(c)];
        if (sc.bounded) xn_(c) = std::clamp(xn_(c), sc.lower, sc.lower + sc.width);
      }
      if (evaluate(xn_.data(), p) == SampleStatus::NoClosure) continue;
      Vector6 en;
      error(en);
      if (en.squaredNorm() < E) {
        std::copy_n(xn_.data(), coords_.size(), x);
        e = en;
        accepted = true;
      }
    }
    if (!accepted) return false;
  }
  return false;
}

}  // namespace modyn::detail
