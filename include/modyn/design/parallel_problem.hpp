#pragma once
// A parallel design problem (docs/design.md#parallel-robots): the family of
// a parallel robot (a Gough-Stewart 6-UPS platform: six legs of one linear
// actuator module between a base and a platform), the ranges of its design
// variables (attachment radii and pair separations), the actuator modules the
// legs may be, and the required workspace: a box of platform positions with
// an orientation range, sampled on a grid.
#include <array>
#include <string>
#include <vector>

#include "modyn/math/types.hpp"

namespace modyn::design {

// A design variable's range; lower == upper fixes it.
struct VariableRange {
  double lower = 0.0, upper = 0.0;
  int line = 0;
  bool fixed() const { return lower == upper; }
};

// A leg module: a linear actuator whose length (between its two joint
// centres) goes from min_length to max_length, and its masses.
struct ActuatorModule {
  std::string name;
  double min_length = 0.0, max_length = 0.0;      // m
  double cylinder_mass = 0.0, piston_mass = 0.0;  // kg
  int line = 0;
  double stroke() const { return max_length - min_length; }
};

struct ParallelProblem {
  std::string source;  // file name (for messages)
  std::string family = "stewart";
  int family_line = 0;
  // Design variables. Base joint k of pair i (i = 0, 1, 2; k = 2i, 2i + 1)
  // sits at angle 120 i deg -+ base_separation / 2 on the circle of
  // base_radius in the base's z = 0 plane, platform joint k at 120 i deg -+
  // platform_separation / 2 on the circle of platform_radius in the
  // platform's z = 0 plane; leg k joins them.
  VariableRange base_radius, platform_radius;          // m
  VariableRange base_separation, platform_separation;  // rad (degrees in the file)
  std::vector<ActuatorModule> actuators;
  int actuators_line = 0;
  double platform_mass = 1.0;  // kg, a disc of platform_radius in the model written
  // The required workspace, in the base frame: positions center +- half_extents
  // on a grid of position_samples points per axis (1: the centre only; by
  // default 3 along an axis with a range, 1 without), each
  // with the orientations R = FromXyzRpy(0, rpy) for roll, pitch, yaw in
  // orientation_center +- orientation_half (rad) on orientation_samples
  // points per angle.
  Vector3 center = Vector3::Zero();
  Vector3 half_extents = Vector3::Zero();
  std::array<int, 3> position_samples{{1, 1, 1}};
  Vector3 orientation_center = Vector3::Zero();
  Vector3 orientation_half = Vector3::Zero();
  std::array<int, 3> orientation_samples{{1, 1, 1}};
  int workspace_line = 0;
  // Feasibility: the condition number at every sample below max_condition,
  // and the angle between a leg and the base's (platform's) z axis at most
  // max_joint_angle (rad; 0: not checked).
  double max_condition = 1e3;
  double max_joint_angle = 0.0;
  int limits_line = 0;
  double length_scale = 1.0;  // m, SingularityOptions::length_scale of the condition number
  // The search: grid points per free variable, pattern searches started from
  // the best grid points, their iterations and final step (fraction of a range).
  int grid = 5;
  int starts = 3;
  int iterations = 200;
  double tolerance = 1e-4;

  int sampleCount() const;
};

// Parse a problem file. Throws ParseError ("file:line: what") for malformed
// files: unknown keys or families, non-finite numbers, a range with lower >
// upper, radii or lengths not > 0, separations outside [0, 120) deg, an
// actuator with min >= max, sample counts below 1.
ParallelProblem loadParallelProblem(const std::string& path);
ParallelProblem loadParallelProblemString(const std::string& text,
                                          const std::string& source_name = "<string>");

}  // namespace modyn::design
