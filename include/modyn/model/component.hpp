#pragma once
// The base class of everything a robot is assembled from. Components are made
// for people: they carry names, parameters and connectors, are validated by
// init(), and are never visited by the algorithms (those run on the flat Model).
#include <string>
#include <vector>

#include "modyn/model/connector.hpp"

namespace modyn {

class Assembly;

enum class ComponentKind {
  Base,           // the root: world frame of the robot
  Joint,          // revolute, prismatic or screw joint (one coordinate)
  FreeFlyer,      // six-coordinate joint of a floating base
  Spherical,      // three-coordinate ball joint (unit quaternion)
  Universal,      // two-coordinate universal (Cardan) joint: two revolute axes
  FixedJoint,     // a massless rigid offset
  Link,           // a rigid body between its A and B frames, with ports
  Body,           // a payload: mass properties at its A frame
  ConnectingRod,  // rigid rod with a spherical joint at each end (closes loops)
  CutJoint,       // a joint between two branches of the tree (closes loops)
  ActuatedRod,    // linear actuator with a spherical joint at each end (closes loops)
  Spring,         // linear spring-damper between two frames (a force element)
  ExternalLoad,   // constant external force or torque at a frame
  Assembly        // a component made of components
};

const char* toString(ComponentKind kind);

class Component {
 public:
  Component(ComponentKind kind, std::string name);
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  ComponentKind kind() const { return kind_; }
  const std::string& name() const { return name_; }
  void setName(std::string name) { name_ = std::move(name); }
  // Name qualified by the enclosing assemblies, "arm/wrist/r5".
  std::string fullName() const;
  // "link 'l3'" style description for messages.
  std::string describe() const;
  Assembly* assembly() const { return assembly_; }

  // Every connector of this component, A connectors first.
  virtual std::vector<Connector*> connectors() = 0;

 private:
  friend class Assembly;
  ComponentKind kind_;
  std::string name_;
  Assembly* assembly_ = nullptr;
};

}  // namespace modyn
