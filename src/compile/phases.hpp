#pragma once
// The phases of compile(), each in its own file.
#include <vector>

#include "modyn/compile/compile.hpp"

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

// Phase 2: walk the tree from the base depth-first, creating one body per
// moving joint and merging rigidly attached components into it; validates
// joint axes and inertias. Reports cycles that no connecting rod closes.
void buildTree(Base& base, const std::vector<Component*>& components, const CompileOptions& options,
               Model& model, std::vector<PendingCoupling>& couplings);

// Phase 3: the couplings by name (options.mimics) turned into bodies.
void addNamedCouplings(const Model& model, const std::vector<MimicRecord>& mimics,
                       std::vector<PendingCoupling>& couplings);

// Phase 4: couplings resolved (chains to their independent joint, cycles and
// joint kinds checked), q/v indices (independent coordinates first), support
// paths.
void finalizeModel(Model& model, const std::vector<PendingCoupling>& couplings);

}  // namespace modyn::detail
