#pragma once
// Design of a Gough-Stewart platform for a required workspace
// (docs/design.md#parallel-robots): the attachment geometry and the leg
// module for which every pose of a sampled box of platform positions and
// orientations is reachable (leg lengths within the module's stroke, joint
// angles within the limit) and free of direct kinematic (type II)
// singularities, with the smallest worst condition number.
//
// The search evaluates designs in closed form: a leg's length is
// |p + R b_k - a_k| and the inverse Jacobian's rows are [d_k, (R b_k x d_k) /
// s] (d_k the unit leg direction, s the length scale), whose condition
// number is that of SingularityAnalyzer's platform Jacobian (its inverse) on
// the model and whose determinant changes sign where the platform crosses a
// type II singularity. The best design is then written as a model and every
// sample re-checked on it with the library (verifyParallelDesign).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "modyn/design/parallel_problem.hpp"
#include "modyn/math/transform.hpp"

namespace modyn::design {

struct StewartDesign {
  double base_radius = 0.0, platform_radius = 0.0;          // m
  double base_separation = 0.0, platform_separation = 0.0;  // rad
  int actuator = 0;                                         // index in ParallelProblem::actuators
};

// The joint centres: a[k] in the base frame, b[k] in the platform frame.
struct StewartGeometry {
  std::vector<Vector3> a, b;
};
StewartGeometry stewartGeometry(const StewartDesign& d);

// One pose of the required workspace (platform frame in the base frame).
struct WorkspaceSample {
  Transform pose;
  Vector3 rpy = Vector3::Zero();  // its orientation offset, rad
  int index = 0;                  // 0-based, in grid order (x fastest, then y, z, roll, pitch, yaw)
};
std::vector<WorkspaceSample> workspaceSamples(const ParallelProblem& p);

struct ParallelEvaluation {
  bool feasible = false;
  std::string reason;  // the first failure ("" when feasible)
  int failed_sample = -1;
  int good = 0;                  // samples reachable, within the limits, not singular
  double violation = 0.0;        // sum over the samples of how far outside the limits (m, rad, log)
  double worst_condition = 0.0;  // over the samples (+inf if a sample is singular)
  double mean_condition = 0.0;
  int worst_sample = -1;
  int det_sign = 0;   // the inverse Jacobian's determinant's sign at every sample (0: it changes)
  double size = 0.0;  // base_radius + platform_radius + the module's max length (tie breaker)
};

// The leg lengths of a pose (closed form), and the inverse Jacobian's
// condition number (length-scaled as in SingularityAnalyzer) and the sign of
// its determinant there.
void stewartLegLengths(const StewartGeometry& g, const Transform& pose, double lengths[6]);
double stewartCondition(const StewartGeometry& g, const Transform& pose, double length_scale,
                        int* det_sign = nullptr);

ParallelEvaluation evaluateStewart(const ParallelProblem& p,
                                   const std::vector<WorkspaceSample>& samples,
                                   const StewartDesign& d);
// Feasible first, then the smaller worst condition, then the smaller size;
// infeasible ones by more good samples, then the smaller violation.
bool betterParallel(const ParallelEvaluation& a, const ParallelEvaluation& b);

struct ParallelDesignOptions {
  int threads = 0;                                         // 0: every core
  std::function<void(std::size_t, std::size_t)> progress;  // evaluations done, planned (per batch)
};

struct ParallelDesignResult {
  StewartDesign best;
  ParallelEvaluation evaluation;
  std::size_t evaluations = 0;    // designs evaluated
  std::size_t grid_feasible = 0;  // of the grid's designs, feasible
  int samples = 0;
  double seconds = 0.0;
  bool ok() const { return evaluation.feasible; }
  // "file:line: no design ... : pose k (xyz ..., rpy ... deg) ..." when nothing is feasible.
  std::string failureMessage(const ParallelProblem& p) const;
};

// Grid over the free variables for every actuator module, then a pattern
// search from the best `starts` grid points. Deterministic: the same answer
// for any thread count.
ParallelDesignResult runParallelDesign(const ParallelProblem& p,
                                       const ParallelDesignOptions& options = {});

// The design as a model file (docs/model-format.md): six actuated rods legK
// from a_k (frame legK_mount, z along the leg at home) to the platform's port
// jointK, a dependent free-flyer platform whose frame "platform" is at home at
// the workspace centre, limits the module's stroke.
std::string stewartModelYaml(const ParallelProblem& p, const StewartDesign& d,
                             const std::string& name = "stewart_design");

// Every sample re-checked on a model (the written one, loaded): the legs set
// to the closed-form lengths, the loops closed by the library, the platform
// pose compared with the sample's, the SingularityAnalyzer's condition number
// with the closed form's, its parallel distance's sign with the centre's.
struct ParallelVerification {
  int samples = 0;
  int closed = 0;                  // samples where the loops closed
  double position_error = 0.0;     // max, m
  double orientation_error = 0.0;  // max, rad
  double condition_error = 0.0;    // max relative difference to the closed form
  double worst_condition = 0.0;    // the analyzer's
  bool parallel_sign_constant = true;
  int type2 = 0;                       // samples the analyzer calls type II singular
  double min_parallel_distance = 0.0;  // smallest |parallel distance|
};
ParallelVerification verifyParallelDesign(const ParallelProblem& p, const StewartDesign& d,
                                          const std::string& model_yaml);

}  // namespace modyn::design
