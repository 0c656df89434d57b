// The YAML model reader, steps 1 and 2 (step 3 is yaml_model_build.cpp):
//   1. read: the YAML document becomes a description (ModelSpec) of scopes —
//      the model and each assembly template — with every key, type and value
//      checked and every entry remembering its line;
//   2. resolve: connect lists and exposed ports are checked against the names in
//      their scope, template instantiation is checked for cycles and size.
// Errors are ParseErrors at the line of the entry. Reference: docs/model-format.md.
#include <algorithm>
#include <map>

#include "yaml_model_spec.hpp"

namespace modyn::yamlmodel {

namespace {

using namespace yamlio;

constexpr size_t kMaxComponents = 100000;  // after expanding assemblies
constexpr int kMaxNesting = 32;            // assemblies within assemblies

struct TypeInfo {
  const char* name;
  Kind kind;
  std::vector<std::string> keys;        // parameters besides name and type
  std::vector<std::string> connectors;  // fixed connectors (links add their ports)
};

const std::vector<TypeInfo>& builtinTypes() {
  static const std::vector<TypeInfo> types{
      {"base", Kind::Base, {"placement"}, {"frame_b"}},
      {"revolute",
       Kind::Revolute,
       {"axis", "mode", "limits", "gear", "spring", "mimic", "assembly", "offset"},
       {"frame_a", "frame_b"}},
      {"prismatic",
       Kind::Prismatic,
       {"axis", "mode", "limits", "gear", "spring", "mimic", "assembly", "offset"},
       {"frame_a", "frame_b"}},
      {"screw",
       Kind::Screw,
       {"axis", "pitch", "mode", "limits", "gear", "spring", "mimic", "assembly", "offset"},
       {"frame_a", "frame_b"}},
      {"spherical", Kind::Spherical, {"mode"}, {"frame_a", "frame_b"}},
      {"universal",
       Kind::Universal,
       {"axis1", "axis2", "mode", "limits1", "limits2", "assembly1", "assembly2"},
       {"frame_a", "frame_b"}},
      {"free_flyer", Kind::FreeFlyer, {"mode"}, {"frame_a", "frame_b"}},
      {"fixed", Kind::Fixed, {"placement"}, {"frame_a", "frame_b"}},
      {"link",
       Kind::Link,
       {"placement", "mass", "com", "inertia", "ports"},
       {"frame_a", "frame_b"}},
      {"body", Kind::Body, {"mass", "com", "inertia"}, {"frame_a"}},
      {"connecting_rod", Kind::Rod, {"length", "mass"}, {"frame_a1", "frame_a2"}},
      {"cut_joint", Kind::Cut, {"kind"}, {"frame_a1", "frame_a2"}},
      {"actuated_rod",
       Kind::ActuatedRod,
       {"mode", "limits", "assembly", "offset", "cylinder", "piston"},
       {"frame_a1", "frame_a2"}},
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

class ModelReader {
 public:
  explicit ModelReader(const Reader& r) : r_(r) {}

  void read(const YAML::Node& root) {
    if (!root.IsDefined() || root.IsNull())
      r_.fail(0, "the file is empty; a model is a mapping with 'components' and 'connect' lists");
    const Fields top =
        r_.fields(root, "the model", {"name", "gravity", "assemblies", "components", "connect"});
    if (const Field* f = top.find("name")) name_ = r_.identifier(f->value, "model 'name'");
    if (const Field* f = top.find("gravity")) gravity_ = r_.vector3(f->value, "'gravity'");

    // Template names first, so that components anywhere can use any of them.
    if (const Field* f = top.find("assemblies")) {
      const Fields defs = r_.fields(f->value, "'assemblies'");
      for (const Field& d : defs.items()) {
        const std::string tname = r_.identifier(d.key_node, "assembly name");
        if (findBuiltin(tname) != nullptr)
          r_.fail(d.key_node,
                  "assembly name '" + tname + "' is a built-in component type; choose another");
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
      r_.fail(lineOf(comps),
              "the model has no component of type 'base'; add one, e.g. {name: base, type: base}");
    if (const Field* f = top.find("connect")) readConnections(f->value, model_);

    // Instantiation: no cycles, bounded depth and size.
    size_t total = model_.components.size();
    for (const ComponentSpec& c : model_.components)
      if (c.instance_of != nullptr) {
        visit(*c.instance_of, c.line, 1);
        total += c.instance_of->size;
      }
    for (const std::string& tname : template_order_)
      visit(*templates_.at(tname), templates_.at(tname)->line, 1);
    if (total > kMaxComponents)
      r_.fail(lineOf(comps), "the model expands to " + std::to_string(total) +
                                 " components; at most " + std::to_string(kMaxComponents) +
                                 " are supported");
  }

  ModelSpec take() {
    ModelSpec spec;
    spec.name = name_;
    spec.gravity = gravity_;
    spec.model = std::move(model_);
    spec.base_index = base_index_;
    for (const std::string& tname : template_order_)
      spec.templates.push_back(std::move(templates_.at(tname)));
    return spec;
  }

 private:
  // Pass 1: components and port names (so that any assembly can use any other).
  void readTemplate(Template& t) {
    const std::string what = "assembly '" + t.name + "'";
    t.scope.what = what;
    t.fields = r_.fields(t.node, what, {"components", "connect", "expose"});
    readComponents(r_.require(t.fields, "components", what), t.scope, true);
    const Field* ex = t.fields.find("expose");
    if (ex == nullptr)
      r_.fail(t.fields.line(),
              what +
                  ": missing required key 'expose' (the ports of the assembly, e.g. "
                  "{frame_a: first.frame_a, frame_b: last.frame_b})");
    t.expose = r_.fields(ex->value, what + " 'expose'");
    for (const Field& p : t.expose.items())
      t.ports.push_back(r_.identifier(p.key_node, what + " port name"));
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
        r_.fail(p.value, what + " port '" + e.port +
                             "' must name a connector as component.connector, got '" + ref + "'");
      e.inner = endpoint(t.scope, p.value, ref.substr(0, dot), ref.substr(dot + 1));
      t.exposures.push_back(e);
    }
    if (const Field* c = t.fields.find("connect")) readConnections(c->value, t.scope);
  }

  void readComponents(const YAML::Node& list, Scope& scope, bool in_template) {
    if (!list.IsSequence() || list.size() == 0)
      r_.fail(list, "'components' of " + scope.what + " must be a non-empty list, got " +
                        describeNode(list));
    for (auto it = list.begin(); it != list.end(); ++it) {
      ComponentSpec c = readComponent(*it, scope, in_template);
      if (scope.index.contains(c.name))
        r_.fail(c.line, "duplicate component name '" + c.name + "' in " + scope.what +
                            " (first defined at line " +
                            std::to_string(scope.components[scope.index[c.name]].line) + ")");
      scope.index[c.name] = scope.components.size();
      scope.components.push_back(std::move(c));
    }
  }

  std::vector<std::string> typeNames() const {
    std::vector<std::string> names;
    for (const TypeInfo& t : builtinTypes()) names.emplace_back(t.name);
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
                               suggestion(c.type, typeNames()) +
                               "valid types: " + joinList(typeNames()));
      r_.checkKeys(f, "component '" + c.name + "' (an instance of assembly '" + c.type + "')",
                   {"name", "type"});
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
    if (const YAML::Node* p = optional("placement"))
      c.placement = r_.placement(*p, what + " 'placement'");
    // Every joint type takes `mode` (the type's keys say which are joints).
    if (const YAML::Node* m = optional("mode")) {
      const std::string mode = r_.text(*m, what + " 'mode'");
      if (mode == "driven")
        c.mode = JointMode::Driven;
      else if (mode == "dependent")
        c.mode = JointMode::Dependent;
      else
        r_.fail(*m, what + " 'mode' must be 'driven' or 'dependent', got '" + mode + "'");
    }
    if (c.kind == Kind::Revolute || c.kind == Kind::Prismatic || c.kind == Kind::Screw) {
      c.axis = r_.axis(r_.require(f, "axis", what), what + " 'axis'");
      if (c.kind == Kind::Screw)
        c.pitch = r_.number(r_.require(f, "pitch", what), what + " 'pitch'");
      if (const YAML::Node* a = optional("assembly"))
        c.assembly = r_.number(*a, what + " 'assembly'");
      if (const YAML::Node* o = optional("offset")) c.offset = r_.number(*o, what + " 'offset'");
      if (const YAML::Node* l = optional("limits")) c.limits = r_.limits(*l, what + " 'limits'");
      if (const YAML::Node* g = optional("gear")) c.gear = r_.gear(*g, what + " 'gear'");
      if (const YAML::Node* mm = optional("mimic")) {
        const std::string mw = what + " 'mimic'";
        const Fields mf = r_.fields(*mm, mw, {"joint", "multiplier", "offset"});
        c.mimic_joint = r_.text(r_.require(mf, "joint", mw), mw + " 'joint'");
        c.mimic_line = lineOf(*mm);
        if (const Field* e = mf.find("multiplier"))
          c.mimic_multiplier = r_.number(e->value, mw + " 'multiplier'");
        if (const Field* e = mf.find("offset"))
          c.mimic_offset = r_.number(e->value, mw + " 'offset'");
      }
      if (const YAML::Node* s = optional("spring")) {
        const std::string sw = what + " 'spring'";
        const Fields sf = r_.fields(*s, sw, {"stiffness", "rest", "damping"});
        if (const Field* e = sf.find("stiffness"))
          c.joint_spring.stiffness = r_.number(e->value, sw + " 'stiffness'");
        if (const Field* e = sf.find("rest"))
          c.joint_spring.rest = r_.number(e->value, sw + " 'rest'");
        if (const Field* e = sf.find("damping"))
          c.joint_spring.damping = r_.number(e->value, sw + " 'damping'");
      }
    }
    if (c.kind == Kind::Universal) {
      c.axis = r_.axis(r_.require(f, "axis1", what), what + " 'axis1'");
      c.axis2 = r_.axis(r_.require(f, "axis2", what), what + " 'axis2'");
      if (const YAML::Node* l = optional("limits1")) c.limits = r_.limits(*l, what + " 'limits1'");
      if (const YAML::Node* l = optional("limits2")) c.limits2 = r_.limits(*l, what + " 'limits2'");
      if (const YAML::Node* a = optional("assembly1"))
        c.assembly = r_.number(*a, what + " 'assembly1'");
      if (const YAML::Node* a = optional("assembly2"))
        c.assembly2 = r_.number(*a, what + " 'assembly2'");
    }
    if (c.kind == Kind::ActuatedRod) {
      if (const YAML::Node* l = optional("limits")) c.limits = r_.limits(*l, what + " 'limits'");
      if (const YAML::Node* o = optional("offset")) c.offset = r_.number(*o, what + " 'offset'");
      if (const YAML::Node* a = optional("assembly")) {
        c.assembly = r_.number(*a, what + " 'assembly'");
        if (!(*c.assembly > 0.0))
          r_.fail(*a, what + " 'assembly' is the rod's length and must be > 0 m");
      }
      for (const char* part : {"cylinder", "piston"})
        if (const YAML::Node* m = optional(part)) {
          const std::string pw = what + " '" + part + "'";
          const Fields pf = r_.fields(*m, pw, {"mass", "com", "inertia"});
          (std::string(part) == "cylinder" ? c.cylinder : c.piston) =
              r_.massProperties(pf, pw, false);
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
          r_.fail(e.key_node,
                  what + ": port name '" + ps.name + "' is reserved for the link's own frames");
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
      if (const YAML::Node* m = optional("mass"))
        c.rod_mass = r_.nonNegative(*m, what + " 'mass'", " kg");
    }
    if (c.kind == Kind::Cut)
      if (const YAML::Node* m = optional("kind")) {
        const std::string kind = r_.text(*m, what + " 'kind'");
        if (kind == "spherical") {
          c.cut_kind = CutJoint::Kind::Spherical;
        } else if (kind == "rigid") {
          c.cut_kind = CutJoint::Kind::Rigid;
        } else if (kind == "revolute") {
          c.cut_kind = CutJoint::Kind::Revolute;
        } else if (kind == "universal") {
          c.cut_kind = CutJoint::Kind::Universal;
        } else {
          const std::string hint =
              suggestion(kind, {"spherical", "rigid", "revolute", "universal"});
          r_.fail(*m,
                  what + " 'kind' must be 'spherical', 'universal', 'revolute' or 'rigid', got '" +
                      kind + "'" + (hint.empty() ? "" : "; " + hint.substr(0, hint.size() - 1)));
        }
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
        if (axes == "world")
          c.load_axes = ExternalLoad::Axes::World;
        else if (axes == "local")
          c.load_axes = ExternalLoad::Axes::Local;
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

  End endpoint(const Scope& scope, const YAML::Node& at, const std::string& comp,
               const std::string& conn) const {
    auto it = scope.index.find(comp);
    if (it == scope.index.end()) {
      std::vector<std::string> names;
      for (const ComponentSpec& c : scope.components) names.push_back(c.name);
      r_.fail(at, "unknown component '" + comp + "' in " + scope.what + "; " +
                      suggestion(comp, names) + "components: " + joinList(names));
    }
    const ComponentSpec& c = scope.components[it->second];
    const std::vector<std::string> names = connectorsOf(c);
    if (std::find(names.begin(), names.end(), conn) == names.end()) {
      const std::string kind =
          c.kind == Kind::Instance ? "assembly '" + c.type + "' instance" : c.type;
      r_.fail(at, kind + " '" + comp + "' has no connector '" + conn + "'; " +
                      suggestion(conn, names) + "its connectors: " + joinList(names));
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
      r_.fail(list, "'connect' of " + scope.what +
                        " must be a list of chains like [a.frame_b, b.frame_a], got " +
                        describeNode(list));
    for (auto it = list.begin(); it != list.end(); ++it) {
      const YAML::Node chain = *it;
      if (!chain.IsSequence() || chain.size() < 2)
        r_.fail(chain,
                "a 'connect' entry must be a list of at least two connectors, e.g. [a.frame_b, "
                "b.frame_a], "
                "got " +
                    describeNode(chain));
      std::vector<std::pair<YAML::Node, std::pair<std::string, std::string>>>
          ends;  // node, (comp, conn)
      for (auto e = chain.begin(); e != chain.end(); ++e) {
        const std::string ref = r_.text(*e, "a 'connect' end");
        const size_t dot = ref.find('.');
        ends.push_back(
            {*e, {ref.substr(0, dot), dot == std::string::npos ? "" : ref.substr(dot + 1)}});
      }
      for (size_t k = 0; k + 1 < ends.size(); ++k) {
        const auto& [from_node, from] = ends[k];
        const auto& [to_node, to] = ends[k + 1];
        Connection c;
        c.line = lineOf(to_node);
        c.from =
            endpoint(scope, from_node, from.first,
                     from.second.empty() ? defaultEnd(scope, from_node, from.first, "frame_b", true)
                                         : from.second);
        const bool last = k + 2 == ends.size();
        const std::string entry = last && !to.second.empty() ? to.second : "frame_a";
        if (!last || to.second.empty())
          (void)defaultEnd(scope, to_node, to.first, "frame_a", false);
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
      const std::string kind =
          c.kind == Kind::Instance ? "assembly '" + c.type + "' instance" : c.type;
      r_.fail(at, std::string("the chain ") + (leaving ? "leaves " : "enters ") + kind + " '" +
                      comp + "' through its default connector " + conn +
                      ", which it does not have; name one of its "
                      "connectors (" +
                      joinList(names) + ") as " + comp + ".<connector>" +
                      (leaving ? "" : " at the end of a chain"));
    }
    return conn;
  }

  // Depth-first over instantiations: cycles, nesting depth and size.
  void visit(Template& t, int line, int depth) {
    if (depth > kMaxNesting)
      r_.fail(line, "assemblies are nested more than " + std::to_string(kMaxNesting) + " deep");
    if (t.state == 1)
      r_.fail(line,
              "assembly '" + t.name + "' contains itself (directly or through other assemblies)");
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
        r_.fail(t.line, "assembly '" + t.name + "' expands to more than " +
                            std::to_string(kMaxComponents) + " components");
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

}  // namespace

ModelSpec readModelSpec(const YAML::Node& root, const Reader& r) {
  ModelReader reader(r);
  reader.read(root);
  return reader.take();
}

}  // namespace modyn::yamlmodel
