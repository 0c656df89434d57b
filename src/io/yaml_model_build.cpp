// The YAML model reader, step 3 (steps 1 and 2 are yaml_model_parse.cpp): the
// description becomes components in a Manipulator (assembly instances as
// Assembly objects owning their parts), connected, and init() is run. ModelErrors
// of connect() and init() become ParseErrors at the line of the entry they
// concern. Reference: docs/model-format.md.
#include <unordered_map>
#include <unordered_set>

#include "modyn/errors.hpp"
#include "modyn/io/yaml_model.hpp"
#include "text_file.hpp"
#include "yaml_model_spec.hpp"

namespace modyn {

namespace {

using namespace yamlio;
using namespace yamlmodel;

// Where new components go: the robot, or an assembly being filled.
struct Owner {
  Manipulator* robot = nullptr;
  Assembly* assembly = nullptr;
  template <class T, class... Args>
  T& make(Args&&... args) {
    if (assembly != nullptr) return assembly->make<T>(std::forward<Args>(args)...);
    return robot->add<T>(std::forward<Args>(args)...);
  }
};

Connector& connectorNamed(Component& c, const std::string& name) {
  for (Connector* k : c.connectors())
    if (k->name() == name) return *k;
  throw ModelError(c.describe() + " has no connector '" + name + "'");  // excluded by the reader
}

class YamlBuilder {
 public:
  YamlBuilder(const Reader& r, const ModelSpec& spec) : r_(r), spec_(spec) {}

  std::unique_ptr<Manipulator> build(const YamlOptions& options) {
    auto robot = std::make_unique<Manipulator>(spec_.name);
    const std::vector<Component*> parts = buildScope(spec_.model, Owner{robot.get(), nullptr});
    connect(*robot, static_cast<Base&>(*parts[spec_.base_index]));
    // Assemblies the model does not use are built once on their own, so that
    // their connections are checked too.
    for (const auto& t : spec_.templates) {
      if (used_.contains(t.get())) continue;
      Manipulator scratch;
      buildTemplate(*t, scratch.add<Assembly>(t->name));
    }
    robot->options().inertia = options.strict_inertia ? InertiaCheck::Reject : InertiaCheck::Warn;
    robot->options().gravity = spec_.gravity;
    try {
      robot->init();
    } catch (const Error& e) {
      r_.fail(lineOf(e), e.what());
    }
    return robot;
  }

 private:
  std::vector<Component*> buildScope(const Scope& scope, Owner owner) {
    std::vector<Component*> parts;
    parts.reserve(scope.components.size());
    for (const ComponentSpec& c : scope.components) {
      Component& made = create(c, owner);
      lines_[made.fullName()] = c.line;
      parts.push_back(&made);
      if (c.instance_of != nullptr) buildTemplate(*c.instance_of, static_cast<Assembly&>(made));
    }
    // `mimic:` names a joint of the same scope (model or assembly).
    for (size_t i = 0; i < scope.components.size(); ++i) {
      const ComponentSpec& c = scope.components[i];
      if (c.mimic_joint.empty()) continue;
      size_t m = 0;
      while (m < scope.components.size() && scope.components[m].name != c.mimic_joint) ++m;
      const bool joint =
          m < scope.components.size() &&
          (scope.components[m].kind == Kind::Revolute ||
           scope.components[m].kind == Kind::Prismatic || scope.components[m].kind == Kind::Screw);
      if (!joint)
        r_.fail(c.mimic_line,
                "component '" + c.name + "' 'mimic': '" + c.mimic_joint +
                    "' is not a revolute, prismatic or screw joint of the same model or assembly");
      static_cast<Joint&>(*parts[i]).couple(static_cast<Joint&>(*parts[m]), c.mimic_multiplier,
                                            c.mimic_offset);
    }
    for (const Connection& k : scope.connections) {
      try {
        connect(connectorNamed(*parts[k.from.component], k.from.connector),
                connectorNamed(*parts[k.to.component], k.to.connector));
      } catch (const ModelError& e) {
        r_.fail(k.line, e.what());
      }
    }
    return parts;
  }

  void buildTemplate(const Template& t, Assembly& a) {
    used_.insert(&t);
    const std::vector<Component*> parts = buildScope(t.scope, Owner{nullptr, &a});
    for (const Exposure& e : t.exposures) {
      try {
        Connector& inner = connectorNamed(*parts[e.inner.component], e.inner.connector);
        Connector& port = e.port == "frame_a"   ? a.frame_a
                          : e.port == "frame_b" ? a.frame_b
                                                : a.addPort(e.port, inner.side());
        a.expose(port, inner);
      } catch (const ModelError& ex) {
        r_.fail(e.line, ex.what());
      }
    }
  }

  static Component& create(const ComponentSpec& c, Owner& owner) {
    switch (c.kind) {
      case Kind::Base:
        return owner.make<Base>(c.name, c.placement);
      case Kind::Revolute:
        return joint(owner.make<RevoluteJoint>(c.axis, c.mode, c.name), c);
      case Kind::Prismatic:
        return joint(owner.make<PrismaticJoint>(c.axis, c.mode, c.name), c);
      case Kind::Screw:
        return joint(owner.make<ScrewJoint>(c.axis, c.pitch, c.mode, c.name), c);
      case Kind::Spherical:
        return owner.make<SphericalJoint>(c.mode, c.name);
      case Kind::Universal: {
        auto& u = owner.make<UniversalJoint>(c.axis, c.axis2, c.mode, c.name);
        u.setLimits(1, c.limits).setLimits(2, c.limits2);
        if (c.assembly) u.setAssembly(1, *c.assembly);
        if (c.assembly2) u.setAssembly(2, *c.assembly2);
        return u;
      }
      case Kind::FreeFlyer:
        return owner.make<FreeFlyerJoint>(c.mode, c.name);
      case Kind::Fixed:
        return owner.make<FixedJoint>(c.placement, c.name);
      case Kind::Link: {
        Link& l = owner.make<Link>(c.placement, c.mass, c.name);
        for (const PortSpec& p : c.ports) l.addPort(p.name, p.placement);
        return l;
      }
      case Kind::Body:
        return owner.make<Body>(c.mass, c.name);
      case Kind::Rod:
        return owner.make<ConnectingRod>(c.rod_length, c.rod_mass, c.name);
      case Kind::Cut:
        return owner.make<CutJoint>(c.cut_kind, c.name);
      case Kind::ActuatedRod: {
        auto& r = owner.make<ActuatedRod>(c.mode, c.name);
        r.setLimits(c.limits).setCylinder(c.cylinder).setPiston(c.piston);
        if (c.assembly) r.setAssembly(*c.assembly);
        r.setOffset(c.offset);
        return r;
      }
      case Kind::Spring:
        return owner.make<Spring>(c.stiffness, c.rest_length, c.damping, c.name);
      case Kind::Load:
        return owner.make<ExternalLoad>(c.force, c.torque, c.load_axes, c.name);
      case Kind::Instance:
        return owner.make<Assembly>(c.name);
    }
    throw ModelError("unknown component kind");
  }

  // Limits, gear and spring of a 1-coordinate joint.
  static Joint& joint(Joint& j, const ComponentSpec& c) {
    j.setLimits(c.limits).setGear(c.gear).setSpring(c.joint_spring);
    if (c.assembly) j.setAssembly(*c.assembly);
    j.setOffset(c.offset);
    return j;
  }

  // The line of the component an init() error is about (0 if it is about none).
  // Names a component gives parts of the model ("U.1", "leg.cut") are its name
  // and a suffix after a '.', which file names do not contain.
  int lineOf(const Error& e) const {
    std::string name = e.component();
    for (;;) {
      auto it = lines_.find(name);
      if (it != lines_.end()) return it->second;
      const size_t dot = name.rfind('.');
      const size_t slash = name.rfind('/');
      if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return 0;
      name.resize(dot);
    }
  }

  const Reader& r_;
  const ModelSpec& spec_;
  std::unordered_map<std::string, int> lines_;
  std::unordered_set<const Template*> used_;
};

}  // namespace

std::unique_ptr<Manipulator> loadYamlString(const std::string& text, const YamlOptions& options,
                                            const std::string& source_name) {
  const Reader r(source_name);
  std::unique_ptr<Manipulator> robot;
  parseYaml(text, source_name, [&](const YAML::Node& root) {
    const ModelSpec spec = readModelSpec(root, r);
    robot = YamlBuilder(r, spec).build(options);
  });
  return robot;
}

std::unique_ptr<Manipulator> loadYaml(const std::string& path, const YamlOptions& options) {
  return loadYamlString(io::readTextFile(path), options, path);
}

}  // namespace modyn
