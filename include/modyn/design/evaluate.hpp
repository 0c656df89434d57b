#pragma once
// The evaluation of one candidate assembly against a task
// (docs/design.md#evaluation): generate its model, solve each task pose by
// numerical IK within the joint limits (a fixed number of restarts, so the
// result does not depend on the machine's speed), reject solutions that
// collide, then the objectives.
#include <cstdint>
#include <string>
#include <vector>

#include "modyn/design/search_space.hpp"
#include "modyn/design/task.hpp"

namespace modyn::design {

struct Objectives {
  int modules = 0;            // every module, base and tool included
  int dof = 0;                // joint modules
  double mass = 0.0;          // kg, every module
  double torque = 0.0;        // N m (N), peak |static joint torque| over the poses and paths
  double torque_ratio = 0.0;  // peak |torque| / the joint module's effort limit
  double manipulability =
      0.0;  // worst case over the poses (Yoshikawa, tool Jacobian rows of the pose's kind)
};

// The objective: a weighted sum of the objectives (manipulability counts
// negatively: more is better). One objective is a weight of 1 on it.
struct ObjectiveWeights {
  double modules = 0, dof = 0, mass = 0, torque = 0, manipulability = 0;
  double score(const Objectives& o) const {
    return modules * o.modules + dof * o.dof + mass * o.mass + torque * o.torque -
           manipulability * o.manipulability;
  }
};
// "modules", "dof", "mass", "torque", "manipulability", or a weighted sum
// "mass=1,torque=0.01". Throws ArgumentError naming the valid names.
ObjectiveWeights parseObjective(const std::string& text);

struct PoseResult {
  bool reached = false;  // within the tolerances, the limits, and collision-free
  double position_error = 0.0, orientation_error = 0.0;  // of the best solution found
  VectorX q;                                             // that solution (model order)
  std::string note;                                      // why not reached ("" if reached)
};

struct Evaluation {
  bool feasible = false;
  std::string reason;  // why not feasible: the first failure
  int reached = 0;     // poses reached
  double miss = 0.0;   // sum of the position errors of the poses not reached (m)
  Objectives objectives;
  double score = 0.0;
  std::vector<PoseResult> poses;
};

// Evaluates candidates of one space and task; evaluate() is const and may run
// on several threads at once (each call builds its own model).
class Evaluator {
 public:
  Evaluator(const SearchSpace& space, const Task& task, const ObjectiveWeights& weights);
  Evaluation evaluate(const Candidate& c) const;
  const SearchSpace& space() const { return space_; }
  const Task& task() const { return task_; }  // poses and obstacles in the base module's frame
  const ObjectiveWeights& weights() const { return weights_; }

 private:
  const SearchSpace& space_;
  Task task_;  // copy, with poses, obstacles and gravity in the base module's frame
  Vector3 gravity_;
  ObjectiveWeights weights_;
};

// Whether a is better than b: feasible first, then the score, then more poses
// reached and a smaller miss, then fewer modules, dof, mass, torque, more
// manipulability; equal in all these: false (callers break the tie by order).
bool better(const Evaluation& a, const Evaluation& b);

// A 64-bit hash (FNV-1a) of a signature: the IK's seed of the candidate, so
// that equal robots get equal evaluations in any order.
std::uint64_t signatureHash(const std::vector<std::int64_t>& s);

}  // namespace modyn::design
