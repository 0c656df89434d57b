#pragma once
// The joint-space sampling of sampleWorkspace (workspace.hpp): which
// coordinates are drawn, and one thread's evaluation of a configuration.
#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>

#include "modyn/compile/data.hpp"

namespace modyn::detail {

// A sampled coordinate: its q index and the range drawn from.
struct SampledCoordinate {
  int q = 0;
  int v = 0;  // its velocity index (Jacobian column)
  double lower = 0.0, width = 0.0;
  bool bounded = true;  // perturbations are clamped to [lower, lower + width]
  bool angular = true;  // rad (revolute, screw) or m (prismatic)
};

// The independent one-coordinate joints that move the frame, with their
// ranges; throws ArgumentError for a joint that cannot be sampled (see
// sampleWorkspace) or when no joint moves the frame.
std::vector<SampledCoordinate> sampledCoordinates(const Model& model, int frame);

// Uniform numbers in [0, 1) from a counter: the stream of (seed, key) is the
// same whichever thread draws it, and any sample can be drawn again alone.
class Stream {
 public:
  Stream(std::uint64_t seed, std::uint64_t key);
  double next();

 private:
  std::uint64_t state_;
};

enum class SampleStatus : std::uint8_t { Reached, NoClosure, PassiveLimit };

// One thread's evaluation: a Data of its own, a configuration at neutral but
// for the sampled coordinates.
class SampleEvaluator {
 public:
  SampleEvaluator(const Model& model, int frame, const std::vector<SampledCoordinate>& coords);
  // The sampled coordinates of sample `index` of the stream `seed`, into x.
  void draw(std::uint64_t seed, std::uint64_t index, double* x) const;
  // The frame's position at the sampled coordinates x (the others neutral):
  // Reached, or why not.
  SampleStatus evaluate(const double* x, Vector3& position);
  // A configuration near x whose frame position is closer to `target`: a
  // damped least-squares step of the position Jacobian at x, into out
  // (clamped to the limits). False when the loops do not close at x.
  bool stepTowards(const double* x, const Vector3& target, double* out);

  // Loops closed numerically: each evaluation runs Newton's method from a
  // reference configuration only (no continuation: a failure is fast, and
  // counted out). The reference is the model's assembly configuration, or a
  // solved one nearby (startFrom), so that a step from a reached
  // configuration stays on its branch.
  bool numericLoops() const { return numeric_; }
  // The frame's pose at the last evaluation that reached.
  const Transform& pose() const { return data_.oMf[static_cast<std::size_t>(frame_)]; }
  // Inverse kinematics of the pose `target` by damped Gauss-Newton steps over
  // the sampled coordinates from x0 (loops: from its solved tree
  // configuration tree0, nullptr for the assembly's), to the tolerances (m,
  // rad); the solution into x. True when it converged within the limits.
  bool solvePose(const double* x0, const double* tree0, const Transform& target,
                 double position_tolerance, double orientation_tolerance, double* x);
  // The tree configuration of the last evaluation (Data::q_tree).
  const VectorX& treeConfiguration() const { return data_.q_tree; }
  // The reference: the assembly configuration ...
  void startFromAssembly();
  // ... or `tree`, the solved tree configuration of the sampled coordinates x
  // (false if the loops do not close there from it).
  bool startFrom(const double* x, const double* tree);

 private:
  const Model& model_;
  int frame_;
  const std::vector<SampledCoordinate>& coords_;
  Data data_;
  VectorX q_;
  std::vector<int> passive_;
  Eigen::Matrix3Xd J_;
  Matrix6X Jpose_;  // the frame Jacobian's sampled columns (6 x n)
  MatrixX JtJ_;     // (n x n)
  VectorX rhs_, dx_, xn_;
  Eigen::LDLT<MatrixX> ldlt_;
  bool numeric_ = false;  // position rows of the frame Jacobian, sampled columns  // dependent
                          // joints with limits that the frame's pose needs
};

}  // namespace modyn::detail
