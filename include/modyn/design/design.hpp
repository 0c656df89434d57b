#pragma once
// Task-based design of serial modular robots (docs/design.md): the
// assemblies of an inventory that do a task, ranked by an objective. Either
// every distinct assembly is evaluated (enumeration, with the count of
// distinct robots), or a genetic algorithm searches the space (fixed seed:
// the same answer for any thread count).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "modyn/design/evaluate.hpp"
#include "modyn/design/search_space.hpp"
#include "modyn/design/task.hpp"

namespace modyn::design {

enum class Method { Enumerate, Genetic };
const char* toString(Method m);

struct GeneticOptions {
  int population = 100;
  int generations = 100;
  double mutation = 0.6;   // probability that a child is mutated (after crossover)
  double crossover = 0.7;  // probability that a child comes from two parents
  int elite = 2;           // best individuals kept unchanged each generation
};

struct DesignOptions {
  ObjectiveWeights objective = parseObjective("modules");
  Method method = Method::Enumerate;
  int max_modules = 0;  // > 0 overrides the task's limit
  int max_dof = 0;
  unsigned long long seed = 1;  // the genetic search's; the task's 'ik' seed is the IK's
  int threads = 0;              // 0: every core
  GeneticOptions genetic;
  std::size_t max_sequences = 2'000'000;  // the enumeration's limit (before pruning)
  std::size_t keep = 20;                  // ranked candidates returned
  // Called from the calling thread: evaluations done of those planned.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct RankedCandidate {
  Candidate candidate;
  std::string description;  // module names along the chain
  Evaluation evaluation;
};

// The smallest position error any evaluated candidate reached for a pose.
struct NearestMiss {
  double position_error = 0.0;
  double orientation_error = 0.0;
  std::string assembly;  // description of that candidate
  bool reached = false;  // some candidate reached the pose (collision-free, within the limits)
};

struct DesignResult {
  Method method = Method::Enumerate;
  double sequences = 0;                  // chains the inventory builds (before pruning)
  std::size_t distinct = 0;              // distinct robots among them (enumeration only)
  std::size_t evaluations = 0;           // candidates evaluated
  std::size_t feasible = 0;              // of them, feasible
  std::vector<RankedCandidate> ranking;  // best first: the feasible ones, else the nearest
  std::vector<NearestMiss> nearest;      // per pose
  double seconds = 0.0;
  bool ok() const { return feasible > 0; }
  // When nothing is feasible: "no assembly of this inventory reaches pose k
  // (file:line): the nearest miss is ... by ..." or why the best candidate fails.
  std::string failureMessage(const Task& task) const;
};

// Run the design; the task must be checked against the catalogue (checkTask).
DesignResult runDesign(const modular::Catalogue& catalogue, const Task& task,
                       const DesignOptions& options);

// Evaluate candidates on `threads` threads (0: every core), results in order.
std::vector<Evaluation> evaluateAll(
    const Evaluator& evaluator, const std::vector<Candidate>& cs, int threads,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace modyn::design
