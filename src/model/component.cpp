#include "modyn/model/component.hpp"

#include "modyn/errors.hpp"
#include "modyn/model/assembly.hpp"
#include "modyn/model/bodies.hpp"
#include "modyn/model/joints.hpp"

namespace modyn {

namespace {
// The kind of element an error about component kind k is about.
ElementKind elementKind(ComponentKind k) {
  switch (k) {
    case ComponentKind::Base:
      return ElementKind::Base;
    case ComponentKind::Joint:
    case ComponentKind::FreeFlyer:
    case ComponentKind::Spherical:
    case ComponentKind::Universal:
    case ComponentKind::FixedJoint:
      return ElementKind::Joint;
    case ComponentKind::Link:
      return ElementKind::Link;
    case ComponentKind::Body:
      return ElementKind::Body;
    case ComponentKind::ConnectingRod:
      return ElementKind::Rod;
    case ComponentKind::CutJoint:
      return ElementKind::CutJoint;
    case ComponentKind::ActuatedRod:
      return ElementKind::Rod;
    case ComponentKind::Spring:
      return ElementKind::Spring;
    case ComponentKind::ExternalLoad:
      return ElementKind::Load;
    case ComponentKind::Assembly:
      return ElementKind::Assembly;
  }
  return ElementKind::None;
}
}  // namespace

// Defined here, not in errors.cpp: errors.hpp is below the describe layer.
Error::Error(const std::string& what, const Component& c)
    : Error(what, elementKind(c.kind()), c.fullName()) {}

const char* toString(ComponentKind kind) {
  switch (kind) {
    case ComponentKind::Base:
      return "base";
    case ComponentKind::Joint:
      return "joint";
    case ComponentKind::FreeFlyer:
      return "free-flyer joint";
    case ComponentKind::Spherical:
      return "spherical joint";
    case ComponentKind::Universal:
      return "universal joint";
    case ComponentKind::FixedJoint:
      return "fixed joint";
    case ComponentKind::Link:
      return "link";
    case ComponentKind::Body:
      return "body";
    case ComponentKind::ConnectingRod:
      return "connecting rod";
    case ComponentKind::CutJoint:
      return "cut joint";
    case ComponentKind::ActuatedRod:
      return "actuated rod";
    case ComponentKind::Spring:
      return "spring";
    case ComponentKind::ExternalLoad:
      return "external load";
    case ComponentKind::Assembly:
      return "assembly";
  }
  return "component";
}

const char* toString(JointKind kind) {
  switch (kind) {
    case JointKind::Revolute:
      return "revolute";
    case JointKind::Prismatic:
      return "prismatic";
    case JointKind::Screw:
      return "screw";
  }
  return "joint";
}

Vector3 unitAxis(Axis a) {
  switch (a) {
    case Axis::X:
      return Vector3::UnitX();
    case Axis::Y:
      return Vector3::UnitY();
    case Axis::Z:
      return Vector3::UnitZ();
  }
  return Vector3::UnitZ();
}

Component::Component(ComponentKind kind, std::string name) : kind_(kind), name_(std::move(name)) {}

std::string Component::fullName() const {
  const std::string own = name_.empty() ? std::string("(unnamed ") + toString(kind_) + ")" : name_;
  return assembly_ != nullptr && !assembly_->name().empty() ? assembly_->fullName() + "/" + own
                                                            : own;
}

std::string Component::describe() const {
  std::string kind = toString(kind_);
  if (kind_ == ComponentKind::Joint)
    kind = std::string(toString(static_cast<const Joint*>(this)->jointKind())) + " joint";
  return kind + " '" + fullName() + "'";
}

Connector& Link::addPort(const std::string& name, const Transform& placement) {
  for (const auto& p : ports_)
    if (p.connector->name() == name)
      throw ModelError(describe() + ": port '" + name + "' exists already");
  if (name == "frame_a" || name == "frame_b")
    throw ModelError(describe() + ": port name '" + name + "' is reserved");
  ports_.push_back(Port{std::make_unique<Connector>(this, name, ConnectorSide::B), placement});
  return *ports_.back().connector;
}

void Link::setPortPlacement(const std::string& name, const Transform& placement) {
  for (auto& p : ports_)
    if (p.connector->name() == name) {
      p.placement = placement;
      return;
    }
  throw ModelError(describe() + " has no port '" + name + "'");
}

Connector& Link::port(const std::string& name) {
  if (name == "frame_a") return frame_a;
  if (name == "frame_b") return frame_b;
  for (auto& p : ports_)
    if (p.connector->name() == name) return *p.connector;
  throw ModelError(describe() + " has no port '" + name + "'");
}

std::vector<Connector*> Link::connectors() {
  std::vector<Connector*> c{&frame_a, &frame_b};
  for (auto& p : ports_) c.push_back(p.connector.get());
  return c;
}

Component& Assembly::adopt(Component& component) {
  if (component.assembly_ != nullptr && component.assembly_ != this)
    throw ModelError(component.describe() + " is already a part of assembly '" +
                     component.assembly_->fullName() + "'");
  component.assembly_ = this;
  parts_.push_back(&component);
  return component;
}

void Assembly::expose(Connector& port, Connector& inner) {
  if (&port.owner() != this)
    throw ModelError("assembly '" + fullName() + "': '" + port.fullName() + "' is not its port");
  if (port.side() != inner.side())
    throw ModelError("assembly '" + fullName() + "': port '" + port.name() + "' is an " +
                     (port.side() == ConnectorSide::A ? "A" : "B") + " port but '" +
                     inner.fullName() + "' is not");
  port.forward_ = &inner;
}

Connector& Assembly::addPort(const std::string& name, ConnectorSide side) {
  extra_ports_.push_back(std::make_unique<Connector>(this, name, side));
  return *extra_ports_.back();
}

std::vector<Connector*> Assembly::connectors() {
  std::vector<Connector*> c{&frame_a, &frame_b};
  for (auto& p : extra_ports_) c.push_back(p.get());
  return c;
}

}  // namespace modyn
