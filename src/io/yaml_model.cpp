// The YAML model reader. Three steps:
//   1. read: the YAML text becomes a description (Spec) of scopes — the model and
//      each assembly template — with every key, type and value checked and every
//      entry remembering its line;
//   2. resolve: connect lists and exposed ports are checked against the names in
//      their scope, template instantiation is checked for cycles and size;
//   3. build: components are created in a Manipulator (assembly instances as
//      Assembly objects owning their parts), connected, and init() is run.
// Errors of any step, and ModelErrors of connect() and init(), become ParseErrors
// at the line of the entry they concern. Reference: docs/model-format.md.
#include "modyn/io/yaml_model.hpp"

#include <limits>
#include <map>
#include <unordered_map>

#include "modyn/errors.hpp"
#include "text_file.hpp"
#include "yaml_values.hpp"

namespace modyn {

namespace {

using namespace yamlio;

constexpr size_t kMaxComponents = 100000;           // after expanding assemblies
constexpr int kMaxNesting = 32;                      // assemblies within assemblies

enum class Kind { Base, Revolute, Prismatic, Screw, FreeFlyer, Fixed, Link, Body, Rod, Spring, Load, Instance };

struct TypeInfo {
  const char* name;
  Kind kind;
  std::vector<std::string> keys;        // parameters besides name and type
  std::vector<std::string> connectors;  // fixed connectors (links add their ports)
};

const std::vector<TypeInfo>& builtinTypes() {
  static const std::vector<TypeInfo> types{
      {"base", Kind::Base, {"placement"}, {"frame_b"}},
      {"revolute", Kind::Revolute, {"axis", "mode", "limits", "gear", "spring", "mimic"}, {"frame_a", "frame_b"}},
      {"prismatic", Kind::Prismatic, {"axis", "mode", "limits", "gear", "spring", "mimic"}, {"frame_a", "frame_b"}},
      {"screw", Kind::Screw, {"axis", "pitch", "mode", "limits", "gear", "spring", "mimic"}, {"frame_a", "frame_b"}},
      {"free_flyer", Kind::FreeFlyer, {}, {"frame_a", "frame_b"}},
      {"fixed", Kind::Fixed, {"placement"}, {"frame_a", "frame_b"}},
      {"link", Kind::Link, {"placement", "mass", "com", "inertia", "ports"}, {"frame_a", "frame_b"}},
      {"body", Kind::Body, {"mass", "com", "inertia"}, {"frame_a"}},
      {"connecting_rod", Kind::Rod, {"length", "mass"}, {"frame_a1", "frame_a2"}},
      {"spring", Kind::Spring, {"stiffness", "rest_length", "damping"}, {"frame_a1", "frame_a2"}},
      {"external_load", Kind::Load, {"force", "torque", "axes"}, {"frame_a"}},
  };
  return types;
}

const TypeInfo* findBuiltin(const std::string& type) {
  for (const TypeInfo& t : builtinTypes())
    if (type == t.name) return &t;
  return nullptr;
}

std::vector<std::string> withNameAndType(const std::vector<std::string>& keys) {
  std::vector<std::string> all{"name", "type"};
  all.insert(all.end(), keys.begin(), keys.end());
  return all;
}

// ---------------------------------------------------------------------------
// The description read from the file

struct Template;

struct PortSpec {
  std::string name;
  Transform placement;
  int line = 0;
};

struct ComponentSpec {
  std::string name;
  std::string type;
  Kind kind = Kind::Fixed;
  int line = 0;
  Transform placement;
  Vector3 axis = Vector3::UnitZ();
  double pitch = 0.0;
  JointMode mode = JointMode::Driven;
  JointLimits limits;
  Gear gear;                 // joints
  JointSpring joint_spring;  // joints
  std::string mimic_joint;   // joints: `mimic:` master in the same scope ("" none)
  double mimic_multiplier = 1.0, mimic_offset = 0.0;
  int mimic_line = 0;
  MassProperties mass;
  std::vector<PortSpec> ports;
  double rod_length = 0.0;
  double rod_mass = 0.0;
  double stiffness = 0.0, rest_length = 0.0, damping = 0.0;  // spring
  Vector3 force = Vector3::Zero(), torque = Vector3::Zero();  // external_load
  ExternalLoad::Axes load_axes = ExternalLoad::Axes::World;
  Template* instance_of = nullptr;
};

// One end of a connection: component (index in its scope) and connector name.
struct End {
  size_t component = 0;
  std::string connector;
};

struct Connection {
  End from, to;
  int line = 0;
};

struct Exposure {
  std::string port;
  End inner;
  int line = 0;
};

struct Scope {
  std::string what;  // "the model" or "assembly 'arm'"
  std::vector<ComponentSpec> components;
  std::unordered_map<std::string, size_t> index;
  std::vector<Connection> connections;
};

struct Template {
  std::string name;
  int line = 0;
  YAML::Node node;
  Fields fields, expose;
  Scope scope;
  std::vector<Exposure> exposures;
  std::vector<std::string> ports;  // exposed port names, in order
  int state = 0;                   // 0 unvisited, 1 on the DFS stack, 2 done
  int depth = 0;                   // nesting depth of assemblies inside it (1 = none)
  size_t size = 0;                 // components it expands to
  bool used = false;
};

// ---------------------------------------------------------------------------
// Step 1 and 2: reading and resolving

class ModelReader {
 public:
  explicit ModelReader(const Reader& r) : r_(r) {}

  void read(const YAML::Node& root) {
    if (!root.IsDefined() || root.IsNull())
      r_.fail(0, "the file is empty; a model is a mapping with 'components' and 'connect' lists");
    const Fields top = r_.fields(root, "the model", {"name", "gravity", "assemblies", "components", "connect"});
    if (const Field* f = top.find("name")) name_ = r_.identifier(f->value, "model 'name'");
    if (const Field* f = top.find("gravity")) gravity_ = r_.vector3(f->value, "'gravity'");

    // Template names first, so that components anywhere can use any of them.
    if (const Field* f = top.find("assemblies")) {
      const Fields defs = r_.fields(f->value, "'assemblies'");
      for (const Field& d : defs.items()) {
        const std::string tname = r_.identifier(d.key_node, "assembly name");
        if (findBuiltin(tname) != nullptr)
          r_.fail(d.key_node, "assembly name '" + tname + "' is a built-in component type; choose another");
        auto t = std::make_unique<Template>();
        t->name = tname;
        t->line = lineOf(d.key_node);
        t->node = d.value;
        templates_.emplace(tname, std::move(t));
        template_order_.push_back(tname);
      }
    }
    for (const std::string& tname : template_order_) readTemplate(*templates_.at(tname));
    for (const std::string& tname : template_order_) resolveTemplate(*templates_.at(tname));

    model_.what = "the model";
    const YAML::Node& comps = r_.require(top, "components", "the model");
    readComponents(comps, model_, false);
    int bases = 0;
    for (const ComponentSpec& c : model_.components) {
      if (c.kind != Kind::Base) continue;
      if (++bases > 1)
        r_.fail(c.line, "component '" + c.name + "' is a second base; a model has exactly one");
      base_index_ = static_cast<size_t>(&c - model_.components.data());
    }
    if (bases == 0)
      r_.fail(lineOf(comps), "the model has no component of type 'base'; add one, e.g. {name: base, type: base}");
    if (const Field* f = top.find("connect")) readConnections(f->value, model_);

    // Instantiation: no cycles, bounded depth and size.
    size_t total = model_.components.size();
    for (const ComponentSpec& c : model_.components)
      if (c.instance_of != nullptr) {
        visit(*c.instance_of, c.line, 1);
        total += c.instance_of->size;
      }
    for (const std::string& tname : template_order_) visit(*templates_.at(tname), templates_.at(tname)->line, 1);
    if (total > kMaxComponents)
      r_.fail(lineOf(comps), "the model expands to " + std::to_string(total) + " components; at most " +
                                 std::to_string(kMaxComponents) + " are supported");
  }

  const std::string& name() const { return name_; }
  const Vector3& gravity() const { return gravity_; }
  const Scope& model() const { return model_; }
  size_t baseIndex() const { return base_index_; }
  const std::vector<std::string>& templateOrder() const { return template_order_; }
  Template& templateNamed(const std::string& n) const { return *templates_.at(n); }

 private:
  // Pass 1: components and port names (so that any assembly can use any other).
  void readTemplate(Template& t) {
    const std::string what = "assembly '" + t.name + "'";
    t.scope.what = what;
    t.fields = r_.fields(t.node, what, {"components", "connect", "expose"});
    readComponents(r_.require(t.fields, "components", what), t.scope, true);
    const Field* ex = t.fields.find("expose");
    if (ex == nullptr)
      r_.fail(t.fields.line(), what + ": missing required key 'expose' (the ports of the assembly, e.g. "
                                      "{frame_a: first.frame_a, frame_b: last.frame_b})");
    t.expose = r_.fields(ex->value, what + " 'expose'");
    for (const Field& p : t.expose.items()) t.ports.push_back(r_.identifier(p.key_node, what + " port name"));
  }

  // Pass 2: exposed connectors and connections.
  void resolveTemplate(Template& t) {
    const std::string& what = t.scope.what;
    for (const Field& p : t.expose.items()) {
      Exposure e;
      e.port = p.key;
      e.line = lineOf(p.value);
      const std::string ref = r_.text(p.value, what + " port '" + e.port + "'");
      const size_t dot = ref.find('.');
      if (dot == std::string::npos)
        r_.fail(p.value, what + " port '" + e.port + "' must name a connector as component.connector, got '" +
                             ref + "'");
      e.inner = endpoint(t.scope, p.value, ref.substr(0, dot), ref.substr(dot + 1));
      t.exposures.push_back(e);
    }
    if (const Field* c = t.fields.find("connect")) readConnections(c->value, t.scope);
  }

  void readComponents(const YAML::Node& list, Scope& scope, bool in_template) {
    if (!list.IsSequence() || list.size() == 0)
      r_.fail(list, "'components' of " + scope.what + " must be a non-empty list, got " + describeNode(list));
    for (auto it = list.begin(); it != list.end(); ++it) {
      ComponentSpec c = readComponent(*it, scope, in_template);
      if (scope.index.count(c.name) != 0)
        r_.fail(c.line, "duplicate component name '" + c.name + "' in " + scope.what + " (first defined at line " +
                            std::to_string(scope.components[scope.index[c.name]].line) + ")");
      scope.index[c.name] = scope.components.size();
      scope.components.push_back(std::move(c));
    }
  }

  std::vector<std::string> typeNames() const {
    std::vector<std::string> names;
    for (const TypeInfo& t : builtinTypes()) names.push_back(t.name);
    for (const std::string& t : template_order_) names.push_back(t);
    return names;
  }

  ComponentSpec readComponent(const YAML::Node& n, const Scope& scope, bool in_template) {
    const Fields f = r_.fields(n, "a component of " + scope.what);
    ComponentSpec c;
    c.line = f.line();
    c.name = r_.identifier(r_.require(f, "name", "component of " + scope.what), "component name");
    const YAML::Node& type_node = r_.require(f, "type", "component '" + c.name + "'");
    c.type = r_.text(type_node, "component '" + c.name + "' type");
    const TypeInfo* info = findBuiltin(c.type);
    if (info == nullptr) {
      auto t = templates_.find(c.type);
      if (t == templates_.end())
        r_.fail(type_node, "component '" + c.name + "' has unknown type '" + c.type + "'; " +
                               suggestion(c.type, typeNames()) + "valid types: " + joinList(typeNames()));
      r_.checkKeys(f, "component '" + c.name + "' (an instance of assembly '" + c.type + "')", {"name", "type"});
      c.kind = Kind::Instance;
      c.instance_of = t->second.get();
      return c;
    }
    c.kind = info->kind;
    const std::string what = c.type + " '" + c.name + "'";
    r_.checkKeys(f, what, withNameAndType(info->keys));
    if (c.kind == Kind::Base && in_template)
      r_.fail(c.line, what + ": an assembly cannot contain a base; the base belongs to the model");

    auto optional = [&](const char* key) -> const YAML::Node* {
      const Field* e = f.find(key);
      return e != nullptr ? &e->value : nullptr;
    };
    if (const YAML::Node* p = optional("placement")) c.placement = r_.placement(*p, what + " 'placement'");
    if (c.kind == Kind::Revolute || c.kind == Kind::Prismatic || c.kind == Kind::Screw) {
      c.axis = r_.axis(r_.require(f, "axis", what), what + " 'axis'");
      if (c.kind == Kind::Screw) c.pitch = r_.number(r_.require(f, "pitch", what), what + " 'pitch'");
      if (const YAML::Node* m = optional("mode")) {
        const std::string mode = r_.text(*m, what + " 'mode'");
        if (mode == "driven") c.mode = JointMode::Driven;
        else if (mode == "dependent") c.mode = JointMode::Dependent;
        else r_.fail(*m, what + " 'mode' must be 'driven' or 'dependent', got '" + mode + "'");
      }
      if (const YAML::Node* l = optional("limits")) c.limits = r_.limits(*l, what + " 'limits'");
      if (const YAML::Node* g = optional("gear")) c.gear = r_.gear(*g, what + " 'gear'");
      if (const YAML::Node* mm = optional("mimic")) {
        const std::string mw = what + " 'mimic'";
        const Fields mf = r_.fields(*mm, mw, {"joint", "multiplier", "offset"});
        c.mimic_joint = r_.text(r_.require(mf, "joint", mw), mw + " 'joint'");
        c.mimic_line = lineOf(*mm);
        if (const Field* e = mf.find("multiplier")) c.mimic_multiplier = r_.number(e->value, mw + " 'multiplier'");
        if (const Field* e = mf.find("offset")) c.mimic_offset = r_.number(e->value, mw + " 'offset'");
      }
      if (const YAML::Node* s = optional("spring")) {
        const std::string sw = what + " 'spring'";
        const Fields sf = r_.fields(*s, sw, {"stiffness", "rest", "damping"});
        if (const Field* e = sf.find("stiffness"))
          c.joint_spring.stiffness = r_.number(e->value, sw + " 'stiffness'");
        if (const Field* e = sf.find("rest")) c.joint_spring.rest = r_.number(e->value, sw + " 'rest'");
        if (const Field* e = sf.find("damping")) c.joint_spring.damping = r_.number(e->value, sw + " 'damping'");
      }
    }
    // Whether the inertia is physical is init()'s to check (strict_inertia).
    if (c.kind == Kind::Link || c.kind == Kind::Body) c.mass = r_.massProperties(f, what, false);
    if (const YAML::Node* p = optional("ports")) {
      const Fields ports = r_.fields(*p, what + " 'ports'");
      for (const Field& e : ports.items()) {
        PortSpec ps;
        ps.name = r_.identifier(e.key_node, what + " port name");
        if (ps.name == "frame_a" || ps.name == "frame_b")
          r_.fail(e.key_node, what + ": port name '" + ps.name + "' is reserved for the link's own frames");
        ps.line = lineOf(e.key_node);
        ps.placement = r_.placement(e.value, what + " port '" + ps.name + "'");
        c.ports.push_back(ps);
      }
    }
    if (c.kind == Kind::Rod) {
      if (const YAML::Node* m = optional("length")) {
        c.rod_length = r_.number(*m, what + " 'length'");
        if (c.rod_length < 0.0)
          r_.fail(*m, what + " 'length' must be >= 0 m (0: taken from the initial configuration)");
      }
      if (const YAML::Node* m = optional("mass")) c.rod_mass = r_.nonNegative(*m, what + " 'mass'", " kg");
    }
    if (c.kind == Kind::Spring) {  // signs are init()'s to check, as for the C++ Spring
      c.stiffness = r_.number(r_.require(f, "stiffness", what), what + " 'stiffness'");
      c.rest_length = r_.number(r_.require(f, "rest_length", what), what + " 'rest_length'");
      if (const YAML::Node* m = optional("damping")) c.damping = r_.number(*m, what + " 'damping'");
    }
    if (c.kind == Kind::Load) {
      if (const YAML::Node* m = optional("force")) c.force = r_.vector3(*m, what + " 'force'");
      if (const YAML::Node* m = optional("torque")) c.torque = r_.vector3(*m, what + " 'torque'");
      if (const YAML::Node* m = optional("axes")) {
        const std::string axes = r_.text(*m, what + " 'axes'");
        if (axes == "world") c.load_axes = ExternalLoad::Axes::World;
        else if (axes == "local") c.load_axes = ExternalLoad::Axes::Local;
        else {
          const std::string hint = suggestion(axes, {"world", "local"});
          r_.fail(*m, what + " 'axes' must be 'world' or 'local', got '" + axes + "'" +
                          (hint.empty() ? "" : "; " + hint.substr(0, hint.size() - 1)));
        }
      }
    }
    return c;
  }

  // The connectors a component of the scope offers.
  std::vector<std::string> connectorsOf(const ComponentSpec& c) const {
    if (c.kind == Kind::Instance) return c.instance_of->ports;
    std::vector<std::string> names = findBuiltin(c.type)->connectors;
    for (const PortSpec& p : c.ports) names.push_back(p.name);
    return names;
  }

  End endpoint(const Scope& scope, const YAML::Node& at, const std::string& comp, const std::string& conn) const {
    auto it = scope.index.find(comp);
    if (it == scope.index.end()) {
      std::vector<std::string> names;
      for (const ComponentSpec& c : scope.components) names.push_back(c.name);
      r_.fail(at, "unknown component '" + comp + "' in " + scope.what + "; " + suggestion(comp, names) +
                      "components: " + joinList(names));
    }
    const ComponentSpec& c = scope.components[it->second];
    const std::vector<std::string> names = connectorsOf(c);
    if (std::find(names.begin(), names.end(), conn) == names.end()) {
      const std::string kind = c.kind == Kind::Instance ? "assembly '" + c.type + "' instance" : c.type;
      r_.fail(at, kind + " '" + comp + "' has no connector '" + conn + "'; " + suggestion(conn, names) +
                      "its connectors: " + joinList(names));
    }
    return End{it->second, conn};
  }

  // A connect entry is a chain [e1, e2, ...]: consecutive ends are joined. An
  // end is "component.connector", or a bare "component" standing for its
  // frame_b where the chain leaves it and its frame_a where the chain enters it.
  // A named connector on the first or a middle end is where the chain leaves
  // it (entering through frame_a); on the last end, where the chain enters it.
  void readConnections(const YAML::Node& list, Scope& scope) {
    if (!list.IsSequence())
      r_.fail(list, "'connect' of " + scope.what + " must be a list of chains like [a.frame_b, b.frame_a], got " +
                        describeNode(list));
    for (auto it = list.begin(); it != list.end(); ++it) {
      const YAML::Node chain = *it;
      if (!chain.IsSequence() || chain.size() < 2)
        r_.fail(chain, "a 'connect' entry must be a list of at least two connectors, e.g. [a.frame_b, b.frame_a], "
                       "got " + describeNode(chain));
      std::vector<std::pair<YAML::Node, std::pair<std::string, std::string>>> ends;  // node, (comp, conn)
      for (auto e = chain.begin(); e != chain.end(); ++e) {
        const std::string ref = r_.text(*e, "a 'connect' end");
        const size_t dot = ref.find('.');
        ends.push_back({*e, {ref.substr(0, dot), dot == std::string::npos ? "" : ref.substr(dot + 1)}});
      }
      for (size_t k = 0; k + 1 < ends.size(); ++k) {
        const auto& [from_node, from] = ends[k];
        const auto& [to_node, to] = ends[k + 1];
        Connection c;
        c.line = lineOf(to_node);
        c.from = endpoint(scope, from_node, from.first, from.second.empty() ? defaultEnd(scope, from_node, from.first, "frame_b", true) : from.second);
        const bool last = k + 2 == ends.size();
        const std::string entry = last && !to.second.empty() ? to.second : "frame_a";
        if (!last || to.second.empty()) (void)defaultEnd(scope, to_node, to.first, "frame_a", false);
        c.to = endpoint(scope, to_node, to.first, entry);
        scope.connections.push_back(c);
      }
    }
  }

  // The default connector of a bare end; a clear error if the component has none.
  std::string defaultEnd(const Scope& scope, const YAML::Node& at, const std::string& comp,
                         const std::string& conn, bool leaving) const {
    auto it = scope.index.find(comp);
    if (it == scope.index.end()) return conn;  // endpoint() reports it
    const ComponentSpec& c = scope.components[it->second];
    const std::vector<std::string> names = connectorsOf(c);
    if (std::find(names.begin(), names.end(), conn) == names.end()) {
      const std::string kind = c.kind == Kind::Instance ? "assembly '" + c.type + "' instance" : c.type;
      r_.fail(at, std::string("the chain ") + (leaving ? "leaves " : "enters ") + kind + " '" + comp +
                      "' through its default connector " + conn + ", which it does not have; name one of its "
                      "connectors (" + joinList(names) + ") as " + comp + ".<connector>" +
                      (leaving ? "" : " at the end of a chain"));
    }
    return conn;
  }

  // Depth-first over instantiations: cycles, nesting depth and size.
  void visit(Template& t, int line, int depth) {
    if (depth > kMaxNesting)
      r_.fail(line, "assemblies are nested more than " + std::to_string(kMaxNesting) + " deep");
    if (t.state == 1)
      r_.fail(line, "assembly '" + t.name + "' contains itself (directly or through other assemblies)");
    if (t.state == 0) {
      t.state = 1;
      size_t size = 0;
      int inner_depth = 1;
      for (const ComponentSpec& c : t.scope.components) {
        size = std::min(size + 1, kMaxComponents + 1);
        if (c.instance_of == nullptr) continue;
        visit(*c.instance_of, c.line, depth + 1);
        size = std::min(size + c.instance_of->size, kMaxComponents + 1);
        inner_depth = std::max(inner_depth, c.instance_of->depth + 1);
      }
      t.size = size;
      t.depth = inner_depth;
      t.state = 2;
      if (t.size > kMaxComponents)
        r_.fail(t.line, "assembly '" + t.name + "' expands to more than " + std::to_string(kMaxComponents) +
                            " components");
    }
    if (depth + t.depth - 1 > kMaxNesting)
      r_.fail(line, "assemblies are nested more than " + std::to_string(kMaxNesting) + " deep");
  }

  const Reader& r_;
  std::string name_ = "robot";
  Vector3 gravity_{0.0, 0.0, -9.81};
  Scope model_;
  size_t base_index_ = 0;
  std::map<std::string, std::unique_ptr<Template>> templates_;
  std::vector<std::string> template_order_;
};

// ---------------------------------------------------------------------------
// Step 3: building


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

class Builder {
 public:
  Builder(const Reader& r, const ModelReader& spec) : r_(r), spec_(spec) {}

  std::unique_ptr<Manipulator> build(const YamlOptions& options) {
    auto robot = std::make_unique<Manipulator>(spec_.name());
    const std::vector<Component*> parts = buildScope(spec_.model(), Owner{robot.get(), nullptr});
    connect(*robot, static_cast<Base&>(*parts[spec_.baseIndex()]));
    // Assemblies the model does not use are built once on their own, so that
    // their connections are checked too.
    for (const std::string& tname : spec_.templateOrder()) {
      Template& t = spec_.templateNamed(tname);
      if (t.used) continue;
      Manipulator scratch;
      buildTemplate(t, scratch.add<Assembly>(t.name));
    }
    robot->options().inertia = options.strict_inertia ? InertiaCheck::Reject : InertiaCheck::Warn;
    robot->options().gravity = spec_.gravity();
    try {
      robot->init();
    } catch (const Error& e) {
      r_.fail(lineOfMessage(e.what()), e.what());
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
      const bool joint = m < scope.components.size() && (scope.components[m].kind == Kind::Revolute ||
                                                         scope.components[m].kind == Kind::Prismatic ||
                                                         scope.components[m].kind == Kind::Screw);
      if (!joint)
        r_.fail(c.mimic_line, "component '" + c.name + "' 'mimic': '" + c.mimic_joint +
                                  "' is not a revolute, prismatic or screw joint of the same model or assembly");
      static_cast<Joint&>(*parts[i]).couple(static_cast<Joint&>(*parts[m]), c.mimic_multiplier, c.mimic_offset);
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

  void buildTemplate(Template& t, Assembly& a) {
    t.used = true;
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
      case Kind::Base: return owner.make<Base>(c.name, c.placement);
      case Kind::Revolute: return joint(owner.make<RevoluteJoint>(c.axis, c.mode, c.name), c);
      case Kind::Prismatic: return joint(owner.make<PrismaticJoint>(c.axis, c.mode, c.name), c);
      case Kind::Screw: return joint(owner.make<ScrewJoint>(c.axis, c.pitch, c.mode, c.name), c);
      case Kind::FreeFlyer: return owner.make<FreeFlyerJoint>(c.name);
      case Kind::Fixed: return owner.make<FixedJoint>(c.placement, c.name);
      case Kind::Link: {
        Link& l = owner.make<Link>(c.placement, c.mass, c.name);
        for (const PortSpec& p : c.ports) l.addPort(p.name, p.placement);
        return l;
      }
      case Kind::Body: return owner.make<Body>(c.mass, c.name);
      case Kind::Rod: return owner.make<ConnectingRod>(c.rod_length, c.rod_mass, c.name);
      case Kind::Spring: return owner.make<Spring>(c.stiffness, c.rest_length, c.damping, c.name);
      case Kind::Load: return owner.make<ExternalLoad>(c.force, c.torque, c.load_axes, c.name);
      case Kind::Instance: return owner.make<Assembly>(c.name);
    }
    throw ModelError("unknown component kind");
  }

  // Limits, gear and spring of a 1-coordinate joint.
  static Joint& joint(Joint& j, const ComponentSpec& c) {
    return j.setLimits(c.limits).setGear(c.gear).setSpring(c.joint_spring);
  }

  // The line of the first component named in quotes in an init() message.
  int lineOfMessage(const std::string& msg) const {
    for (size_t open = msg.find('\''); open != std::string::npos; open = msg.find('\'', open + 1)) {
      const size_t close = msg.find('\'', open + 1);
      if (close == std::string::npos) break;
      std::string token = msg.substr(open + 1, close - open - 1);
      for (int attempt = 0; attempt < 2; ++attempt) {
        auto it = lines_.find(token);
        if (it != lines_.end()) return it->second;
        const size_t dot = token.rfind('.');  // "component.connector"
        if (dot == std::string::npos) break;
        token.resize(dot);
      }
      open = close;
    }
    return 0;
  }

  const Reader& r_;
  const ModelReader& spec_;
  std::unordered_map<std::string, int> lines_;
};

}  // namespace

std::unique_ptr<Manipulator> loadYamlString(const std::string& text, const YamlOptions& options,
                                            const std::string& source_name) {
  const Reader r(source_name);
  std::unique_ptr<Manipulator> robot;
  parseYaml(text, source_name, [&](const YAML::Node& root) {
    ModelReader spec(r);
    spec.read(root);
    robot = Builder(r, spec).build(options);
  });
  return robot;
}

std::unique_ptr<Manipulator> loadYaml(const std::string& path, const YamlOptions& options) {
  return loadYamlString(io::readTextFile(path), options, path);
}

}  // namespace modyn
