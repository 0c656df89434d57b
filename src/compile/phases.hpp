#pragma once
// The phases of compile(), each in its own file.
#include <vector>

#include "modyn/compile/compile.hpp"
#include "modyn/errors.hpp"

namespace modyn::detail {

// Phase 1: every component joined to the base (through any connector), base
// first. Checks each connection: one parent per A connector, no loose ends,
// expected components present.
std::vector<Component*> collectComponents(Base& base, const CompileOptions& options);

// A coupling found while building the tree (Joint::couple) or named in the
// options (URDF <mimic>), by body; resolved and checked by finalizeModel.
struct PendingCoupling {
  int body = 0;    // coupled joint's body
  int master = 0;  // body of the joint it follows
  double ratio = 1.0, offset = 0.0;
};

// A connecting rod met while building the tree (both ends recorded).
// A loop-closing element: a connecting rod (distance) or a cut joint.
struct PendingRod {
  std::string what;  // "connecting rod 'name'", "cut joint 'name'"
  std::string name;
  ConstraintKind kind = ConstraintKind::Distance;
  int body_a = -1, body_b = -1;
  Vector3 point_a = Vector3::Zero(), point_b = Vector3::Zero();
  double length = 0.0, mass = 0.0;
  Matrix3 rot_a = Matrix3::Identity(), rot_b = Matrix3::Identity();  // the ends' frames' axes
  int node_a = -1, node_b = -1;  // Model::node_parent of each end
};
// A loop: rod index, the dependent joint assigned to it, its bodies.
struct PendingLoop {
  int rod = 0;
  int joint = 0;
  int lca = 0;
  std::vector<int> path;
};
// A block of loops solved together (PendingLoops first .. first + n - 1).
struct PendingGroup {
  bool analytic = false;
  int first = 0, n = 0;
  std::vector<int> bodies;  // its dependent joints
};
// A joint's value in the assembly configuration (Joint::setAssembly).
struct PendingAssembly {
  int body = 0;
  double value = 0.0;
};
struct TreeExtras {
  std::vector<PendingCoupling> couplings;
  std::vector<PendingRod> rods;
  std::vector<int> dependent;  // bodies of DEPENDENT joints
  std::vector<PendingAssembly> assembly;
};

// Phase 2: walk the tree from the base depth-first, creating one body per
// moving joint and merging rigidly attached components into it; validates
// joint axes and inertias. Reports cycles that no connecting rod closes.
void buildTree(Base& base, const std::vector<Component*>& components, const CompileOptions& options,
               Model& model, TreeExtras& extras);

// Phase 2b: loops of the connecting rods, a matching of their constraints to
// the dependent joints' coordinates, the blocks that must be solved together
// and their order of solution (loops in `loops` are in that order, grouped).
void analyzeLoops(const Model& model, const std::vector<PendingRod>& rods,
                  const std::vector<int>& dependent, ClosureMethod method,
                  std::vector<PendingLoop>& loops, std::vector<PendingGroup>& groups);

// Phase 3: the couplings by name (options.mimics) turned into bodies.
void addNamedCouplings(const Model& model, const std::vector<MimicRecord>& mimics,
                       std::vector<PendingCoupling>& couplings);

// Phase 4: couplings resolved (chains to their independent joint, cycles and
// joint kinds checked), q/v indices (independent coordinates first), support
// paths.
void finalizeModel(Model& model, const std::vector<PendingCoupling>& pending,
                   const std::vector<int>& dependent);

// Phase 5: Model::loops from the analysis; rod lengths not given are taken and
// the branch of each closure chosen at the assembly configuration (every
// joint at its Joint::setAssembly value, else 0).
void setUpLoops(Model& model, const std::vector<PendingRod>& rods,
                const std::vector<PendingLoop>& loops, const std::vector<PendingGroup>& groups,
                const std::vector<PendingAssembly>& assembly);

}  // namespace modyn::detail
