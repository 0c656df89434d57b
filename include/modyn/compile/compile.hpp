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
  // Mimic couplings by joint name (URDF <mimic>), added to those set with
  // Joint::couple. All are kept in Model::mimics.
  std::vector<MimicRecord> mimics;
  // true: a mimic joint follows its master and has no coordinate of its own
  // (Model::couplings). false: every joint stays independent and the mimics
  // are only recorded (as KDL and MuJoCo's URDF import treat them).
  bool couple_mimics = true;
  // Gravity of the model (copied into Model::gravity).
  Vector3 gravity{0.0, 0.0, -9.81};
  // Findings of the file the model came from (e.g. a URDF transmission modyn
  // does not model); they open Model::warnings.
  std::vector<std::string> source_warnings;
  // Closed form where a loop allows it, or Newton's method for every loop.
  ClosureMethod closure_method = ClosureMethod::Auto;
};

Model compile(Base& base, const CompileOptions& options = {});

}  // namespace modyn
