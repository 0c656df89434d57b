#pragma once
// A design task (docs/design.md#the-task-file): the tool poses a modular robot
// must reach, the modules it may be built from (an inventory of catalogue
// modules), an optional payload, paths between poses, box obstacles and
// limits on the size of the robot.
#include <string>
#include <vector>

#include "modyn/math/transform.hpp"
#include "modyn/modular/catalogue.hpp"

namespace modyn::design {

// One tool pose, in world coordinates (the base module's frame is the world
// unless the base has a placement).
struct TaskPose {
  Transform pose;
  bool position_only = false;  // no orientation given: only the tool point's position counts
  int line = 0;
};

// A path between two poses, checked at `samples` interior points.
struct TaskPath {
  enum class Kind { Joint, Cartesian };
  Kind kind = Kind::Joint;
  int from = 0, to = 0;   // 0-based pose indices
  int samples = 10;       // points checked, the end poses excluded
  double duration = 0.0;  // s; > 0: the path's constant-speed velocities enter the torques
  int line = 0;
};

// An obstacle box: centre and rotation in world coordinates, full edge lengths.
struct ObstacleBox {
  Vector3 center = Vector3::Zero();
  Vector3 size = Vector3::Zero();
  Matrix3 R = Matrix3::Identity();
  int line = 0;
};

struct InventoryItem {
  std::string module;
  int count = 0;
  int line = 0;
};

struct Task {
  std::string source;  // file name (for messages)
  std::string base_module, tool_module;
  int base_line = 0, tool_line = 0;
  Transform base_placement;  // world_T_base module frame
  std::vector<InventoryItem> inventory;
  int inventory_line = 0;
  std::vector<TaskPose> poses;
  double position_tolerance = 1e-4;       // m
  double orientation_tolerance = 1e-3;    // rad
  double payload_mass = 0.0;              // kg, at payload_com
  Vector3 payload_com = Vector3::Zero();  // in the tool frame
  std::vector<TaskPath> paths;
  std::vector<ObstacleBox> obstacles;
  int max_modules = 0;             // all modules, base and tool included; 0: no limit
  int max_dof = 0;                 // joint modules; 0: as many as the inventory has
  double collision_radius = 0.03;  // m, radius of every module's capsules
  bool self_collision = true;
  int ik_restarts = 20;  // random restarts per pose (a count, not a time: results repeat)
  unsigned long long seed = 1;
};

// Parse a task file. Throws ParseError ("file:line: what") for malformed
// files: unknown keys, non-finite numbers (a NaN pose), an empty inventory,
// counts below 1, paths naming poses that are not there.
Task loadTask(const std::string& path);
Task loadTaskString(const std::string& text, const std::string& source_name = "<string>");

// Check the task against a catalogue: the base, tool and inventory modules
// exist and are of the right kind. Throws ParseError at the task's line.
void checkTask(const Task& task, const modular::Catalogue& catalogue);

}  // namespace modyn::design
