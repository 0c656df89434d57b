// From a validated AIM to components, a Manipulator and a YAML model
// (docs/modular.md#the-model).
#include "modyn/modular/model_builder.hpp"

#include <algorithm>
#include <map>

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
    plan_.source = a_.source;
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
    pc.line = line;
    const auto [it, fresh] = lines_.emplace(pc.name, line);
    if (!fresh)
      throw ParseError(
          a_.source, line,
          "the model generated from the assembly needs a component named '" + pc.name +
              "', which the module instance at line " + std::to_string(it->second) +
              " also names; rename one of them ('world' and the suffixes _mount, _housing, "
              "_output" +
              std::string(g_.isTree() ? "" : ", _cut") + " are used by the generated components)");
    plan_.components.push_back(std::move(pc));
  }
  void connect(const std::string& from, const std::string& connector, const std::string& to,
               const std::string& to_connector = "frame_a") {
    plan_.connections.push_back({from, connector, to, to_connector});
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
      if (g_.chord[static_cast<size_t>(c)]) {
        addCut(c);
        continue;
      }
      const int child = g_.child_link[c];
      const LinkModule& cm = *c_.findLink(a_.links[child].module);
      PlannedComponent mount;
      mount.type = Type::Fixed;
      mount.name = a_.links[child].name + "_mount";
      mount.placement =
          mate(g_.child_turn[c]) * cm.ports[static_cast<size_t>(g_.child_port[c] - 1)].inverse();
      add(mount, a_.links[child].line);
      addLink(child);
      connect(connectJointModule(c), "frame_b", mount.name);
      connect(mount.name, "frame_b", a_.links[child].name);
      visit(child);
    }
  }

  // Joint module c's chain from its mount: base side first, housing then
  // output, or output then housing when reversed. Returns the last link's name.
  std::string connectJointModule(int c) {
    const std::string& jn = a_.joints[c].name;
    const std::string first = jn + (g_.reversed[c] ? "_output" : "_housing");
    std::string second = jn + (g_.reversed[c] ? "_housing" : "_output");
    connect(jn + "_mount", "frame_b", first);
    connect(first, "frame_b", jn);
    connect(jn, "frame_b", second);
    return second;
  }

  // A chord's module hangs from its parent link as a tree joint's does; the
  // rigid cut "j_cut" ties its last link, at the mated port ("cut", where the
  // child link's port is once the loop is closed), to the child link's port.
  void addCut(int c) {
    const std::string& jn = a_.joints[c].name;
    const std::string second = connectJointModule(c);
    PlannedComponent cut;
    cut.type = Type::Cut;
    cut.name = jn + "_cut";
    add(cut, a_.joints[c].line);
    connect(second, "cut", cut.name, "frame_a1");
    connect(a_.links[g_.child_link[c]].name, portName(g_.child_port[c]), cut.name, "frame_a2");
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
    joint.mode = a_.joints[c].mode;
    joint.assembly = a_.joints[c].assembly;
    PlannedComponent output;
    output.type = Type::Link;
    output.name = n + "_output";
    output.mass = m.rotor;
    if (!reversed) output.placement = m.output;
    if (g_.chord[static_cast<size_t>(c)]) {  // the port the cut ties to the child link
      PlannedComponent& last = reversed ? housing : output;
      last.ports.emplace_back("cut", last.placement * mate(g_.child_turn[c]));
    }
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

}  // namespace

ComponentPlan planComponents(const Catalogue& catalogue, const AssemblySpec& assembly,
                             const KinematicGraph& graph) {
  return Planner(catalogue, assembly, graph).plan();
}

namespace {

std::unique_ptr<Manipulator> build(const ComponentPlan& plan) {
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
      case Type::Prismatic: {
        Joint& j = pc.type == Type::Revolute
                       ? static_cast<Joint&>(robot->add<RevoluteJoint>(pc.axis, pc.mode, pc.name))
                       : robot->add<PrismaticJoint>(pc.axis, pc.mode, pc.name);
        j.setLimits(pc.limits).setGear(pc.gear);
        if (pc.assembly) j.setAssembly(*pc.assembly);
        made = &j;
        break;
      }
      case Type::Cut:
        made = &robot->add<CutJoint>(pc.cut_kind, pc.name);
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
    connect(connector(c.from, c.from_connector), connector(c.to, c.to_connector));
  robot->init();
  return robot;
}

}  // namespace

std::unique_ptr<Manipulator> buildManipulator(const ComponentPlan& plan) {
  const bool loops = std::any_of(plan.components.begin(), plan.components.end(),
                                 [](const PlannedComponent& pc) { return pc.type == Type::Cut; });
  if (!loops) return build(plan);
  try {
    return build(plan);
  } catch (const ModelError& e) {
    // The loop analysis names a joint or a cut: the module instance's line.
    for (const PlannedComponent& pc : plan.components)
      if (pc.name == e.component() && pc.line > 0) throw ParseError(plan.source, pc.line, e.what());
    throw;
  }
}

std::unique_ptr<Manipulator> assemble(const Catalogue& catalogue, const AssemblySpec& assembly) {
  return buildManipulator(
      planComponents(catalogue, assembly, buildKinematicGraph(catalogue, assembly)));
}

}  // namespace modyn::modular
