// From a validated AIM to components, a Manipulator and a YAML model
// (docs/modular.md#the-model).
#include "modyn/modular/model_builder.hpp"

#include <charconv>
#include <map>
#include <sstream>

#include "modyn/errors.hpp"

namespace modyn::modular {

namespace {

using Type = PlannedComponent::Type;

std::string portName(int k) {
  std::string s = "p";
  return s += std::to_string(k);
}

class Planner {
 public:
  Planner(const Catalogue& c, const AssemblySpec& a, const KinematicGraph& g)
      : c_(c), a_(a), g_(g) {}

  ComponentPlan plan() {
    plan_.name = a_.name;
    PlannedComponent world;
    world.type = Type::Base;
    world.name = "world";
    add(world, a_.base_line);
    addLink(g_.base);
    connect("world", "frame_b", a_.links[g_.base].name);
    visit(g_.base);
    return plan_;
  }

 private:
  void add(PlannedComponent pc, int line) {
    const auto [it, fresh] = lines_.emplace(pc.name, line);
    if (!fresh)
      throw ParseError(
          a_.source, line,
          "the model generated from the assembly needs a component named '" + pc.name +
              "', which the module instance at line " + std::to_string(it->second) +
              " also names; rename one of them ('world' and the suffixes _mount, _housing, "
              "_output are used by the generated components)");
    plan_.components.push_back(std::move(pc));
  }
  void connect(const std::string& from, const std::string& connector, const std::string& to) {
    plan_.connections.push_back({from, connector, to});
  }

  void addLink(int r) {
    const LinkModule& m = *c_.findLink(a_.links[r].module);
    PlannedComponent l;
    l.type = Type::Link;
    l.name = a_.links[r].name;
    l.mass = m.mass;
    l.placement = m.tool;
    for (size_t k = 0; k < m.ports.size(); ++k)
      l.ports.emplace_back(portName(static_cast<int>(k) + 1), m.ports[k]);
    add(l, a_.links[r].line);
  }

  // The joint modules on the ports of link r, in increasing port number, each
  // followed by its child link and that link's subtree (depth-first, as init()
  // numbers the joints).
  void visit(int r) {
    for (const int c : g_.child_joints[static_cast<size_t>(r)]) {
      addJoint(c);
      connect(a_.links[r].name, portName(g_.parent_port[c]), a_.joints[c].name + "_mount");
      const int child = g_.child_link[c];
      const LinkModule& cm = *c_.findLink(a_.links[child].module);
      PlannedComponent mount;
      mount.type = Type::Fixed;
      mount.name = a_.links[child].name + "_mount";
      mount.placement =
          mate(g_.child_turn[c]) * cm.ports[static_cast<size_t>(g_.child_port[c] - 1)].inverse();
      add(mount, a_.links[child].line);
      addLink(child);
      // Base side first: housing then output, or output then housing when reversed.
      const std::string& jn = a_.joints[c].name;
      const std::string first = jn + (g_.reversed[c] ? "_output" : "_housing");
      const std::string second = jn + (g_.reversed[c] ? "_housing" : "_output");
      connect(jn + "_mount", "frame_b", first);
      connect(first, "frame_b", jn);
      connect(jn, "frame_b", second);
      connect(second, "frame_b", mount.name);
      connect(mount.name, "frame_b", a_.links[child].name);
      visit(child);
    }
  }

  // Normal: mated port -> input port -> module frame (housing) -> joint ->
  // output port (rotor). Reversed: mated port -> output port -> module frame
  // (rotor) -> joint turning the other way -> input port (housing).
  void addJoint(int c) {
    const JointModule& m = *c_.findJoint(a_.joints[c].module);
    const bool reversed = g_.reversed[static_cast<size_t>(c)];
    const std::string& n = a_.joints[c].name;
    const int line = a_.joints[c].line;
    PlannedComponent mount;
    mount.type = Type::Fixed;
    mount.name = n + "_mount";
    // to the module frame
    mount.placement = mate(g_.parent_turn[c]) * (reversed ? m.output : m.input).inverse();
    add(mount, line);
    PlannedComponent housing;
    housing.type = Type::Link;
    housing.name = n + "_housing";
    housing.mass = m.housing;
    if (reversed) housing.placement = m.input;
    PlannedComponent joint;
    joint.type = m.kind == JointKind::Prismatic ? Type::Prismatic : Type::Revolute;
    joint.name = n;
    joint.axis = reversed ? Vector3(-m.axis) : m.axis;  // q stays the module's own coordinate
    joint.limits = m.limits;
    joint.gear = m.gear;
    PlannedComponent output;
    output.type = Type::Link;
    output.name = n + "_output";
    output.mass = m.rotor;
    if (!reversed) output.placement = m.output;
    add(reversed ? output : housing, line);
    add(joint, line);
    add(reversed ? housing : output, line);
  }

  const Catalogue& c_;
  const AssemblySpec& a_;
  const KinematicGraph& g_;
  ComponentPlan plan_;
  std::map<std::string, int> lines_;
};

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

}  // namespace

ComponentPlan planComponents(const Catalogue& catalogue, const AssemblySpec& assembly,
                             const KinematicGraph& graph) {
  return Planner(catalogue, assembly, graph).plan();
}

std::unique_ptr<Manipulator> buildManipulator(const ComponentPlan& plan) {
  auto robot = std::make_unique<Manipulator>(plan.name);
  std::map<std::string, Component*> byName;
  for (const PlannedComponent& pc : plan.components) {
    Component* made = nullptr;
    switch (pc.type) {
      case Type::Base: {
        Base& b = robot->add<Base>(pc.name);
        connect(*robot, b);
        made = &b;
        break;
      }
      case Type::Fixed:
        made = &robot->add<FixedJoint>(pc.placement, pc.name);
        break;
      case Type::Link: {
        Link& l = robot->add<Link>(pc.placement, pc.mass, pc.name);
        for (const auto& [name, T] : pc.ports) l.addPort(name, T);
        made = &l;
        break;
      }
      case Type::Revolute:
        made = &robot->add<RevoluteJoint>(pc.axis, DRIVEN, pc.name)
                    .setLimits(pc.limits)
                    .setGear(pc.gear);
        break;
      case Type::Prismatic:
        made = &robot->add<PrismaticJoint>(pc.axis, DRIVEN, pc.name)
                    .setLimits(pc.limits)
                    .setGear(pc.gear);
        break;
    }
    byName[pc.name] = made;
  }
  const auto connector = [&](const std::string& comp, const std::string& name) -> Connector& {
    for (Connector* k : byName.at(comp)->connectors())
      if (k->name() == name) return *k;
    throw ModelError("modular: component '" + comp + "' has no connector '" + name + "'");
  };
  for (const PlannedConnection& c : plan.connections)
    connect(connector(c.from, c.from_connector), connector(c.to, "frame_a"));
  robot->init();
  return robot;
}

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
        break;
      }
    }
    out << "}\n";
  }
  out << "connect:\n";
  for (const PlannedConnection& c : plan.connections)
    out << "  - [" << c.from << (c.from_connector == "frame_b" ? "" : "." + c.from_connector)
        << ", " << c.to << "]\n";
  return out.str();
}

std::unique_ptr<Manipulator> assemble(const Catalogue& catalogue, const AssemblySpec& assembly) {
  return buildManipulator(
      planComponents(catalogue, assembly, buildKinematicGraph(catalogue, assembly)));
}

}  // namespace modyn::modular
