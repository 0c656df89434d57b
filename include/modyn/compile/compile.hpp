#pragma once
// compile(): check a component description and lay it out as a flat Model.
// Phases (one file each in src/compile/): collect the components reachable from
// the base; validate connections and parameters; build the spanning tree, merging
// rigidly connected components into bodies; number joints depth-first; record
// frames and support paths.
#include "modyn/compile/model.hpp"
#include "modyn/model/bodies.hpp"

namespace modyn {

enum class InertiaCheck {
  Reject,  // non-physical inertia (not positive definite, triangle inequality) is an error
  Warn     // ... is recorded in Model::warnings; negative mass is still an error
};

struct CompileOptions {
  InertiaCheck inertia = InertiaCheck::Reject;
  // Components that must be part of the model (e.g. owned by the robot or an
  // assembly); any of them not connected to the base is an error.
  std::vector<const Component*> expected;
  std::string name = "robot";
  // Mimic couplings (URDF <mimic>) copied into Model::mimics; recorded only.
  std::vector<MimicRecord> mimics;
  // Gravity of the model (copied into Model::gravity).
  Vector3 gravity{0.0, 0.0, -9.81};
};

Model compile(Base& base, const CompileOptions& options = {});

}  // namespace modyn
