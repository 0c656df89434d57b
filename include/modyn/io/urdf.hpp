#pragma once
// URDF import and export.
//
// Import maps each URDF <link> to a Link component named after it (its frame is
// the URDF link frame, its mass properties the <inertial>), and each <joint> to
// an unnamed FixedJoint for the joint <origin> followed by the joint itself
// (named after the URDF joint; fixed joints become named FixedJoints). The model's
// joint order is depth-first from the root link, children of a link visited in
// the byte order of their joint names (the order urdfdom, and so Pinocchio and
// KDL's parsers, give). The Base is named "world", or "__world__" when a link or
// joint is called "world". <mimic> couples the joint to its master (Model::couplings) and is
// recorded in Model::mimics.
// docs/urdf.md has the details.
#include <memory>
#include <string>

#include "modyn/manipulator.hpp"

namespace modyn {

struct UrdfOptions {
  // Reject inertias that break the triangle inequality or are not positive
  // definite (default: load them and record a warning in Model::warnings).
  bool strict_inertia = false;
  // Put a free-flyer joint between the world and the root link.
  bool floating_base = false;
  // <mimic> joints follow their master and have no coordinate of their own
  // (false: they stay independent joints, as KDL and MuJoCo load them; the
  // mimics are recorded in Model::mimics either way).
  bool couple_mimics = true;
};

// Parse and init() a URDF file. Throws ParseError ("file:line: what") for
// malformed files and ModelError for invalid models.
std::unique_ptr<Manipulator> loadUrdf(const std::string& path, const UrdfOptions& options = {});
std::unique_ptr<Manipulator> loadUrdfString(const std::string& xml, const UrdfOptions& options = {},
                                            const std::string& source_name = "<string>");

// Write a compiled model as URDF (one link per body and named frame, fixed
// joints for frames), such that loadUrdf() of the result gives the same joint
// order, kinematics and dynamics, and every frame of the model. Throws Error for
// joints URDF cannot express (screw joints).
std::string toUrdf(const Model& model);
void saveUrdf(const Model& model, const std::string& path);

}  // namespace modyn
