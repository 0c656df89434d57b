#pragma once
// The phases of compile(), each in its own file.
#include <vector>

#include "modyn/compile/compile.hpp"

namespace modyn::detail {

// Phase 1: every component joined to the base (through any connector), base
// first. Checks each connection: one parent per A connector, no loose ends,
// expected components present.
std::vector<Component*> collectComponents(Base& base, const CompileOptions& options);

// Phase 2: walk the tree from the base depth-first, creating one body per
// moving joint and merging rigidly attached components into it; validates
// joint axes and inertias. Reports cycles that no connecting rod closes.
void buildTree(Base& base, const std::vector<Component*>& components, const CompileOptions& options,
               Model& model);

// Phase 3: q/v indices, support paths, name checks.
void finalizeModel(Model& model);

}  // namespace modyn::detail
