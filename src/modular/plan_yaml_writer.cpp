// A modular assembly's component plan written as a modyn model file
// (modular::toYaml, docs/modular.md#the-model); loadYaml reads it back. It
// lives with the modular types it writes (io/ is below modular/).
#include <charconv>
#include <cmath>
#include <sstream>

#include "modyn/modular/model_builder.hpp"

namespace modyn::modular {

namespace {

using Type = PlannedComponent::Type;

// Shortest text that reads back to the same double.
std::string num(double x) {
  if (x == 0.0) return "0";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}
std::string vec(const Vector3& v) {
  std::string s = "[";  // appended, not "[" + ...: GCC 12 -Wrestrict false positive
  s += num(v.x());
  s += ", ";
  s += num(v.y());
  s += ", ";
  s += num(v.z());
  return s += "]";
}
std::string placement(const Transform& T) {
  std::string s = "{xyz: " + vec(T.p);
  if (T.R != Matrix3::Identity()) {
    s += ", rotation: [";
    for (int i = 0; i < 9; ++i) s += (i ? ", " : "") + num(T.R(i / 3, i % 3));
    s += "]";
  }
  return s + "}";
}
std::string massKeys(const MassProperties& m) {
  const Matrix3& I = m.inertia;
  return "mass: " + num(m.mass) + ", com: " + vec(m.com) + ", inertia: [" + num(I(0, 0)) + ", " +
         num(I(0, 1)) + ", " + num(I(0, 2)) + ", " + num(I(1, 1)) + ", " + num(I(1, 2)) + ", " +
         num(I(2, 2)) + "]";
}

// The model format's `kind` of a cut joint.
const char* cutKindName(CutJoint::Kind k) {
  switch (k) {
    case CutJoint::Kind::Spherical:
      return "spherical";
    case CutJoint::Kind::Rigid:
      return "rigid";
    case CutJoint::Kind::Revolute:
      return "revolute";
    case CutJoint::Kind::Universal:
      return "universal";
  }
  return "rigid";
}

}  // namespace

std::string toYaml(const ComponentPlan& plan) {
  std::ostringstream out;
  out << "# Generated from a modular assembly (docs/modular.md); a modyn model file.\n";
  out << "name: " << plan.name << "\ncomponents:\n";
  for (const PlannedComponent& pc : plan.components) {
    out << "  - {name: " << pc.name << ", type: ";
    switch (pc.type) {
      case Type::Base:
        out << "base";
        break;
      case Type::Fixed:
        out << "fixed, placement: " << placement(pc.placement);
        break;
      case Type::Link:
        out << "link, placement: " << placement(pc.placement) << ", " << massKeys(pc.mass);
        if (!pc.ports.empty()) {
          out << ",\n     ports: {";
          for (size_t k = 0; k < pc.ports.size(); ++k)
            out << (k ? ", " : "") << pc.ports[k].first << ": " << placement(pc.ports[k].second);
          out << "}";
        }
        break;
      case Type::Revolute:
      case Type::Prismatic: {
        out << (pc.type == Type::Revolute ? "revolute" : "prismatic") << ", axis: " << vec(pc.axis);
        const JointLimits& l = pc.limits;
        out << ",\n     limits: {lower: " << num(l.lower) << ", upper: " << num(l.upper)
            << ", velocity: " << num(l.velocity) << ", effort: " << num(l.effort) << "}";
        const Gear& g = pc.gear;
        out << ",\n     gear: {ratio: " << num(g.ratio)
            << ", rotor_inertia: " << num(g.rotor_inertia) << ", viscous: " << num(g.viscous)
            << ", coulomb: " << num(g.coulomb) << "}";
        if (pc.mode == JointMode::Dependent) out << ", mode: dependent";
        if (pc.assembly) out << ", assembly: " << num(*pc.assembly);
        break;
      }
      case Type::Cut:
        out << "cut_joint, kind: " << cutKindName(pc.cut_kind);
        break;
    }
    out << "}\n";
  }
  out << "connect:\n";
  for (const PlannedConnection& c : plan.connections)
    out << "  - [" << c.from << (c.from_connector == "frame_b" ? "" : "." + c.from_connector)
        << ", " << c.to << (c.to_connector == "frame_a" ? "" : "." + c.to_connector) << "]\n";
  return out.str();
}

}  // namespace modyn::modular
