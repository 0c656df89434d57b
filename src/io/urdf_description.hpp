#pragma once
// Internal to the URDF reader: what a URDF file says, checked and with line
// numbers — read by urdf_parse.cpp (XML -> description), built into components
// by urdf_build.cpp (description -> Manipulator). See include/modyn/io/urdf.hpp
// for the mapping and docs/urdf.md for the rules.
#include <string>
#include <unordered_map>
#include <vector>

#include "modyn/manipulator.hpp"

namespace modyn::urdf {

enum class UrdfJointType { Revolute, Continuous, Prismatic, Fixed, Floating };

struct UrdfLink {
  std::string name;
  int line = 0;
  MassProperties mass;
};

struct UrdfMimic {
  std::string joint;
  double multiplier = 1.0;
  double offset = 0.0;
  int line = 0;
};

struct UrdfJoint {
  std::string name;
  int line = 0;
  UrdfJointType type = UrdfJointType::Fixed;
  std::string parent, child;
  Transform origin;
  Vector3 axis = Vector3::UnitX();
  JointLimits limits;
  bool has_mimic = false;
  UrdfMimic mimic;
  // <dynamics damping friction>, <modyn:spring>, and the <transmission> on it.
  Gear gear;
  JointSpring spring;
  int transmission_line = 0;  // 0: no transmission drives the joint
};

const char* typeName(UrdfJointType t);
inline bool isMoving(UrdfJointType t) {
  return t == UrdfJointType::Revolute || t == UrdfJointType::Continuous ||
         t == UrdfJointType::Prismatic;
}

struct UrdfDescription {
  std::string source;  // the file name, for messages
  std::string robot_name;
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;  // transmissions applied: their gear is on the joint
  std::vector<std::string> warnings;
  std::unordered_map<std::string, size_t> link_index;
  std::unordered_map<std::string, size_t> joint_index;
  // The tree: its root link, and below each link its child joints in the byte
  // order of their names (compile()'s depth-first order).
  size_t root = 0;
  std::vector<std::vector<int>> children;

  // The line of the link or joint `name` (0 if there is none).
  int lineOf(const std::string& name) const;
};

// Parse and check `xml` (a tree, at most 300 joints deep); throws
// ParseError ("source:line: what").
UrdfDescription parseUrdf(const std::string& xml, const std::string& source);

}  // namespace modyn::urdf
