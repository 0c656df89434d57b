#pragma once
// Rigid parts: the Base, massless FixedJoint offsets, Links and payload Bodies.
#include <memory>

#include "modyn/math/inertia.hpp"
#include "modyn/model/component.hpp"
#include "modyn/model/joints.hpp"

namespace modyn {

// The root of a robot; frame_b is placed in the world by `placement`.
class Base : public Component {
 public:
  explicit Base(std::string name = "base", const Transform& placement = Transform::Identity())
      : Component(ComponentKind::Base, std::move(name)), placement_(placement) {}
  Connector frame_b{this, "frame_b", ConnectorSide::B};
  const Transform& placement() const { return placement_; }
  void setPlacement(const Transform& t) { placement_ = t; }
  std::vector<Connector*> connectors() override { return {&frame_b}; }

 private:
  Transform placement_;
};

// A massless rigid offset: frame_b = frame_a * placement.
class FixedJoint : public Component {
 public:
  explicit FixedJoint(const Transform& placement = Transform::Identity(), std::string name = "")
      : Component(ComponentKind::FixedJoint, std::move(name)), placement_(placement) {}
  Connector frame_a{this, "frame_a", ConnectorSide::A};
  Connector frame_b{this, "frame_b", ConnectorSide::B};
  const Transform& placement() const { return placement_; }
  void setPlacement(const Transform& t) { placement_ = t; }
  std::vector<Connector*> connectors() override { return {&frame_a, &frame_b}; }

 private:
  Transform placement_;
};

// Mass properties given in a component's frame_a: mass, centre of mass, and
// the inertia tensor about the centre of mass in frame_a axes.
struct MassProperties {
  double mass = 0.0;
  Vector3 com = Vector3::Zero();
  Matrix3 inertia = Matrix3::Zero();
};

// A rigid link: frame_b = frame_a * placement, with mass properties (in frame_a)
// and any number of extra B ports, each placed relative to frame_a.
class Link : public Component {
 public:
  explicit Link(const Transform& placement = Transform::Identity(), const MassProperties& mp = {},
                std::string name = "")
      : Component(ComponentKind::Link, std::move(name)), placement_(placement), mass_(mp) {}
  Link(const Transform& placement, double mass, const Vector3& com, const Matrix3& inertia,
       std::string name = "")
      : Link(placement, MassProperties{mass, com, inertia}, std::move(name)) {}

  Connector frame_a{this, "frame_a", ConnectorSide::A};
  Connector frame_b{this, "frame_b", ConnectorSide::B};

  const Transform& placement() const { return placement_; }
  void setPlacement(const Transform& t) { placement_ = t; }
  const MassProperties& massProperties() const { return mass_; }
  void setMassProperties(const MassProperties& mp) { mass_ = mp; }

  // Add a B connector named `name`, placed at frame_a * placement.
  Connector& addPort(const std::string& name, const Transform& placement);
  Connector& port(const std::string& name);
  void setPortPlacement(const std::string& name, const Transform& placement);
  struct Port {
    std::unique_ptr<Connector> connector;
    Transform placement;
  };
  const std::vector<Port>& ports() const { return ports_; }
  std::vector<Connector*> connectors() override;

 private:
  Transform placement_;
  MassProperties mass_;
  std::vector<Port> ports_;
};

// A payload (tool, load): mass properties at its frame_a.
class Body : public Component {
 public:
  explicit Body(const MassProperties& mp = {}, std::string name = "")
      : Component(ComponentKind::Body, std::move(name)), mass_(mp) {}
  Body(double mass, const Vector3& com, const Matrix3& inertia, std::string name = "")
      : Body(MassProperties{mass, com, inertia}, std::move(name)) {}
  Connector frame_a{this, "frame_a", ConnectorSide::A};
  const MassProperties& massProperties() const { return mass_; }
  void setMassProperties(const MassProperties& mp) { mass_ = mp; }
  std::vector<Connector*> connectors() override { return {&frame_a}; }

 private:
  MassProperties mass_;
};

// A rigid rod with a spherical joint at each end. Both ends are A connectors,
// so the rod ties two branches of the tree together and closes a loop. Its
// length is given, or taken from the initial configuration when <= 0.
class ConnectingRod : public Component {
 public:
  explicit ConnectingRod(double length = 0.0, double mass = 0.0, std::string name = "")
      : Component(ComponentKind::ConnectingRod, std::move(name)), length_(length), mass_(mass) {}
  Connector frame_a1{this, "frame_a1", ConnectorSide::A};
  Connector frame_a2{this, "frame_a2", ConnectorSide::A};
  double length() const { return length_; }
  void setLength(double l) { length_ = l; }
  double mass() const { return mass_; }
  void setMass(double m) { mass_ = m; }
  std::vector<Connector*> connectors() override { return {&frame_a1, &frame_a2}; }

 private:
  double length_;
  double mass_;
};

// A joint that closes a loop: it ties two bodies of different branches of
// the tree (both ends are A connectors, like a connecting rod's), and the
// loop's DEPENDENT joints are solved so that it holds. Spherical: the origins
// of its two frames coincide (three constraints; the bodies turn freely
// about that point). Rigid: the two frames coincide (six; a weld).
// Revolute: the origins coincide and the z axes are one (five; a hinge about
// z). Universal: the origins coincide and frame_a1's x axis stays
// perpendicular to frame_a2's y axis (four; a cross whose arms are those two
// axes). The frames are written so that they coincide on the assembled
// robot. Constraints that the loop's motion cannot violate (a planar loop
// closed by a rigid cut keeps 3 of its 6) are found at init() and checked,
// not solved.
class CutJoint : public Component {
 public:
  enum class Kind : std::uint8_t { Spherical, Rigid, Revolute, Universal };
  explicit CutJoint(Kind kind = Kind::Spherical, std::string name = "")
      : Component(ComponentKind::CutJoint, std::move(name)), cut_kind_(kind) {}
  Connector frame_a1{this, "frame_a1", ConnectorSide::A};
  Connector frame_a2{this, "frame_a2", ConnectorSide::A};
  Kind cutKind() const { return cut_kind_; }
  std::vector<Connector*> connectors() override { return {&frame_a1, &frame_a2}; }

 private:
  Kind cut_kind_;
};

// A linear actuator with a spherical joint at each end (a Stewart platform's
// leg). Both ends are A connectors, as a connecting rod's; its coordinate,
// named after it, is the distance between the two joint centres (the origins
// of frame_a1 and frame_a2), DRIVEN by default (DEPENDENT: a passive leg solved
// by its loop). init() expands it into a DEPENDENT universal joint at frame_a1's
// origin about frame_a1's x and then y axis, so that at zero angles the rod
// points along frame_a1's z axis; a prismatic joint along the rod; and a
// spherical cut joint at frame_a2's origin. Place frame_a1 with z roughly along
// the rod: the universal joint is singular when the rod lies in frame_a1's x-y
// plane. The cylinder (turning with the universal joint) and the piston
// (sliding with the length) may carry mass (massless by default), in rod axes
// (frame_a1's turned by the universal joint, z from frame_a1 towards frame_a2):
// the cylinder's centre of mass measured from the frame_a1 centre, the
// piston's from the frame_a2 centre. Names in the compiled model: the
// universal angles "<name>.u1" and "<name>.u2", the bodies "<name>.cross",
// "<name>.cylinder" and "<name>.piston" (the piston's origin, frame "<name>",
// is the frame_a2 centre), the loop "<name>.cut" (docs/model-format.md).
class ActuatedRod : public Component {
 public:
  explicit ActuatedRod(JointMode mode = DRIVEN, std::string name = "")
      : Component(ComponentKind::ActuatedRod, std::move(name)), mode_(mode) {}
  explicit ActuatedRod(std::string name) : ActuatedRod(DRIVEN, std::move(name)) {}
  Connector frame_a1{this, "frame_a1", ConnectorSide::A};
  Connector frame_a2{this, "frame_a2", ConnectorSide::A};

  JointMode mode() const { return mode_; }
  // Limits of the length (the stroke), as a prismatic joint's.
  const JointLimits& limits() const { return limits_; }
  ActuatedRod& setLimits(const JointLimits& l) {
    limits_ = l;
    return *this;
  }
  // As Joint::setAssembly, for the length.
  const std::optional<double>& assembly() const { return assembly_; }
  ActuatedRod& setAssembly(double length) {
    assembly_ = length;
    return *this;
  }
  // As Joint::setOffset: the length between the joint centres is q + offset.
  double offset() const { return offset_; }
  ActuatedRod& setOffset(double offset) {
    offset_ = offset;
    return *this;
  }
  const MassProperties& cylinder() const { return cylinder_; }
  ActuatedRod& setCylinder(const MassProperties& mp) {
    cylinder_ = mp;
    return *this;
  }
  const MassProperties& piston() const { return piston_; }
  ActuatedRod& setPiston(const MassProperties& mp) {
    piston_ = mp;
    return *this;
  }
  std::vector<Connector*> connectors() override { return {&frame_a1, &frame_a2}; }

 private:
  JointMode mode_;
  JointLimits limits_;
  std::optional<double> assembly_;
  double offset_ = 0.0;
  MassProperties cylinder_, piston_;
};

// A linear spring-damper between the origins of two frames: the force along
// the line between them is stiffness (L - rest_length) + damping dL/dt.
// Both ends are A connectors, attached to B connectors of the tree.
class Spring : public Component {
 public:
  Spring(double stiffness, double rest_length, double damping = 0.0, std::string name = "")
      : Component(ComponentKind::Spring, std::move(name)),
        stiffness_(stiffness),
        rest_length_(rest_length),
        damping_(damping) {}
  Connector frame_a1{this, "frame_a1", ConnectorSide::A};
  Connector frame_a2{this, "frame_a2", ConnectorSide::A};
  double stiffness() const { return stiffness_; }
  double restLength() const { return rest_length_; }
  double damping() const { return damping_; }
  std::vector<Connector*> connectors() override { return {&frame_a1, &frame_a2}; }

 private:
  double stiffness_, rest_length_, damping_;
};

// A constant force (through the frame origin) and torque acting on the frame it
// is attached to, given in world axes (default) or in the frame's own axes.
class ExternalLoad : public Component {
 public:
  enum class Axes { World, Local };
  ExternalLoad(const Vector3& force, const Vector3& torque, Axes axes = Axes::World,
               std::string name = "")
      : Component(ComponentKind::ExternalLoad, std::move(name)),
        force_(force),
        torque_(torque),
        axes_(axes) {}
  Connector frame_a{this, "frame_a", ConnectorSide::A};
  const Vector3& force() const { return force_; }
  const Vector3& torque() const { return torque_; }
  Axes axes() const { return axes_; }
  void setForce(const Vector3& f) { force_ = f; }
  void setTorque(const Vector3& t) { torque_ = t; }
  std::vector<Connector*> connectors() override { return {&frame_a}; }

 private:
  Vector3 force_, torque_;
  Axes axes_;
};

// Convenience names for a pure force and a pure torque.
class ExtForce : public ExternalLoad {
 public:
  explicit ExtForce(const Vector3& force, Axes axes = Axes::World, std::string name = "")
      : ExternalLoad(force, Vector3::Zero(), axes, std::move(name)) {}
};
class ExtTorque : public ExternalLoad {
 public:
  explicit ExtTorque(const Vector3& torque, Axes axes = Axes::World, std::string name = "")
      : ExternalLoad(Vector3::Zero(), torque, axes, std::move(name)) {}
};

}  // namespace modyn
