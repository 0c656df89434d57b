// The YAML model writer: a Manipulator's component description as a model
// file that loadYaml reads back to the same model (docs/model-format.md).
// Assembly instances are written as assemblies of their own, one definition
// per instance, so that parts keep their names ("left/yaw") and each instance
// keeps its own parameters (a calibrated instance differs from its twins).
// Connections are written in the scope of the innermost assembly holding both
// ends, in the order a depth-first walk from the base meets them, which is the
// order the reader makes them in: the compiled joint order depends on it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "modyn/errors.hpp"
#include "modyn/io/yaml_model.hpp"

namespace modyn {

// Named as well: in a unity batch with the URDF writer, whose helpers share names.
namespace {
namespace yaml_write {

bool validName(const std::string& s) {
  if (s.empty() || s.size() > 128) return false;
  for (char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

// Shortest text that reads back to the same double; infinities as YAML's.
std::string num(double x) {
  if (std::isnan(x)) throw Error("toYaml: a parameter is NaN");
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  char buf[32];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::string vec(const Vector3& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

std::string placement(const Transform& t) {
  std::string s = "{xyz: " + vec(t.p);
  if (t.R != Matrix3::Identity()) {
    s += ", rotation: [";
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) s += num(t.R(i, j)) + (i == 2 && j == 2 ? "]" : ", ");
  }
  return s + "}";
}

std::string inertia(const Matrix3& I) {
  return "[" + num(I(0, 0)) + ", " + num(I(0, 1)) + ", " + num(I(0, 2)) + ", " + num(I(1, 1)) +
         ", " + num(I(1, 2)) + ", " + num(I(2, 2)) + "]";
}

std::string massKeys(const MassProperties& m) {
  return "mass: " + num(m.mass) + ", com: " + vec(m.com) + ", inertia: " + inertia(m.inertia);
}

std::string limits(const JointLimits& l) {
  return "{lower: " + num(l.lower) + ", upper: " + num(l.upper) + ", velocity: " + num(l.velocity) +
         ", effort: " + num(l.effort) + "}";
}

bool unlimited(const JointLimits& l) {
  const JointLimits none;
  return l.lower == none.lower && l.upper == none.upper && l.velocity == none.velocity &&
         l.effort == none.effort;
}

const char* mode(JointMode m) {
  return m == JointMode::Dependent ? "dependent" : "driven";
}

class YamlWriter {
 public:
  explicit YamlWriter(const Manipulator& robot) : robot_(robot) {}

  std::string write() {
    if (robot_.base() == nullptr) throw Error("toYaml: the robot has no base");
    if (!validName(robot_.name()))
      throw Error("toYaml: the robot's name '" + robot_.name() +
                  "' cannot be written as a model name (1 to 128 of A-Z a-z 0-9 _ -)");
    walk(*robot_.base());
    // Ports that connections reach inside instances are found while writing
    // the scopes, so the scopes are written before the definitions.
    std::string model_scope = scopeText(nullptr, "  ");
    std::ostringstream out;
    out << "# written by modyn (toYaml)\n";
    out << "name: " << robot_.name() << "\n";
    out << "gravity: " << vec(robot_.model().gravity) << "\n";
    if (!instances_.empty()) {
      out << "assemblies:\n";
      // Inner definitions first is not required (order is free), but their
      // ports must be known: write every instance's scope before any expose.
      std::map<const Assembly*, std::string> scopes;
      for (const Assembly* a : instances_) scopes[a] = scopeText(a, "      ");
      for (const Assembly* a : instances_) {
        out << "  " << typeName(*a) << ":\n    components:\n" << scopes[a];
        if (!connections_text_[a].empty()) out << "    connect:\n" << connections_text_[a];
        out << "    expose:\n";
        for (const auto& [port, inner] : exposes_[a])
          out << "      " << port << ": " << inner << "\n";
      }
    }
    out << "components:\n" << model_scope;
    if (!connections_text_[nullptr].empty()) out << "connect:\n" << connections_text_[nullptr];
    return out.str();
  }

 private:
  // Depth-first from the base: every component reached and every connection
  // (B connector, A connector) in the order met.
  void walk(Component& c) {
    if (!visited_.insert(&c).second) return;
    noteScopes(c);
    for (Connector* k : c.connectors()) {
      if (k->side() != ConnectorSide::B) continue;
      for (Connector* peer : k->peers()) {
        connections_.emplace_back(k, peer);
        walk(peer->owner());
      }
    }
    for (Connector* k : c.connectors()) {
      if (k->side() != ConnectorSide::A) continue;
      for (Connector* peer : k->peers()) walk(peer->owner());
    }
  }

  // Records c in its scope, and its enclosing instances in theirs.
  void noteScopes(Component& c) {
    Component* child = &c;
    for (Assembly* a = c.assembly();; a = a->assembly()) {
      auto& list = members_[a];
      if (std::find(list.begin(), list.end(), child) != list.end()) return;
      list.push_back(child);
      if (a == nullptr) return;
      if (std::find(instances_.begin(), instances_.end(), a) == instances_.end())
        instances_.push_back(a);
      child = a;
    }
  }

  std::vector<const Assembly*> chain(const Component& c) const {
    std::vector<const Assembly*> out;
    for (const Assembly* a = c.assembly(); a != nullptr; a = a->assembly())
      out.insert(out.begin(), a);
    return out;
  }

  // The innermost scope (nullptr: the model) that holds both components.
  const Assembly* commonScope(const Component& x, const Component& y) const {
    const auto cx = chain(x), cy = chain(y);
    const Assembly* s = nullptr;
    for (size_t i = 0; i < cx.size() && i < cy.size() && cx[i] == cy[i]; ++i) s = cx[i];
    return s;
  }

  // "part.connector" naming primitive connector k from scope s (an instance
  // port when k lies inside an instance of s, added to it if it has none).
  std::string reference(const Assembly* s, Connector& k) {
    const Component& owner = k.owner();
    if (owner.assembly() == s) return nameOf(owner) + "." + k.name();
    const Assembly* child = owner.assembly();
    while (child->assembly() != s) child = child->assembly();
    return nameOf(*child) + "." + portOf(child, k);
  }

  std::string portOf(const Assembly* a, Connector& k) {
    auto& ports = exposes_[a];
    for (Connector* p : const_cast<Assembly*>(a)->connectors())
      if (p->isForwarded() && &p->resolve() == &k) {
        if (!ports.contains(p->name())) ports[p->name()] = reference(a, k);
        return p->name();
      }
    for (const auto& [name, inner] : ports)
      if (inner == reference(a, k)) return name;
    std::string name;
    do name = "port" + std::to_string(++port_count_);
    while (ports.contains(name));
    ports[name] = reference(a, k);
    return name;
  }

  // Every exposed port of every instance, also those no connection uses.
  void exposeAll(const Assembly* a) {
    for (Connector* p : const_cast<Assembly*>(a)->connectors())
      if (p->isForwarded() && !exposes_[a].contains(p->name()))
        exposes_[a][p->name()] = reference(a, p->resolve());
  }

  const std::string& nameOf(const Component& c) {
    auto it = names_.find(&c);
    if (it != names_.end()) return it->second;
    std::string name = c.name();
    if (name.empty()) {
      // Unnamed components (URDF joint origins) get a name: a frame of their own.
      const auto& taken = taken_[c.assembly()];
      std::string kind = toString(c.kind());
      std::replace(kind.begin(), kind.end(), ' ', '_');
      std::replace(kind.begin(), kind.end(), '-', '_');
      int k = 0;
      do name = "unnamed_" + kind + "_" + std::to_string(++k);
      while (taken.contains(name) || usedName(c.assembly(), name));
    } else if (!validName(name)) {
      throw Error("toYaml: " + c.describe() +
                  ": its name cannot be written in a model file (1 to 128 of A-Z a-z 0-9 _ -)");
    }
    taken_[c.assembly()].insert(name);
    return names_[&c] = name;
  }

  bool usedName(const Assembly* s, const std::string& name) const {
    auto it = members_.find(s);
    if (it == members_.end()) return false;
    for (const Component* c : it->second)
      if (c->name() == name) return true;
    return false;
  }

  std::string typeName(const Assembly& a) const {
    std::string s = a.fullName();
    for (size_t i = 0; (i = s.find('/', i)) != std::string::npos;) s.replace(i, 1, "--");
    return s + "-assembly";
  }

  std::string scopeText(const Assembly* s, const std::string& indent) {
    std::string out;
    for (const Component* c : members_[s]) out += indent + "- " + entry(*c) + "\n";
    for (const auto& [b, a] : connections_) {
      if (commonScope(b->owner(), a->owner()) != s) continue;
      connections_text_[s] +=
          indent.substr(2) + "  - [" + reference(s, *b) + ", " + reference(s, *a) + "]\n";
    }
    if (s != nullptr) exposeAll(s);
    return out;
  }

  std::string entry(const Component& c) {
    std::string e = "{name: " + nameOf(c) + ", type: ";
    switch (c.kind()) {
      case ComponentKind::Base:
        e += "base, placement: " + placement(static_cast<const Base&>(c).placement());
        break;
      case ComponentKind::Joint:
        e += joint(static_cast<const Joint&>(c));
        break;
      case ComponentKind::FreeFlyer:
        e += std::string("free_flyer, mode: ") + mode(static_cast<const FreeFlyerJoint&>(c).mode());
        break;
      case ComponentKind::Spherical:
        e += std::string("spherical, mode: ") + mode(static_cast<const SphericalJoint&>(c).mode());
        break;
      case ComponentKind::Universal: {
        const auto& u = static_cast<const UniversalJoint&>(c);
        e += std::string("universal, mode: ") + mode(u.mode()) + ", axis1: " + vec(u.axis(1)) +
             ", axis2: " + vec(u.axis(2));
        for (int k = 1; k <= 2; ++k) {
          if (!unlimited(u.limits(k)))
            e += ", limits" + std::to_string(k) + ": " + limits(u.limits(k));
          if (u.assembly(k)) e += ", assembly" + std::to_string(k) + ": " + num(*u.assembly(k));
        }
        break;
      }
      case ComponentKind::FixedJoint:
        e += "fixed, placement: " + placement(static_cast<const FixedJoint&>(c).placement());
        break;
      case ComponentKind::Link: {
        const auto& l = static_cast<const Link&>(c);
        e += "link, placement: " + placement(l.placement()) + ", " + massKeys(l.massProperties());
        if (!l.ports().empty()) {
          e += ", ports: {";
          for (size_t i = 0; i < l.ports().size(); ++i) {
            const std::string& port = l.ports()[i].connector->name();
            if (!validName(port))
              throw Error("toYaml: " + c.describe() + ": its port '" + port +
                          "' cannot be written in a model file (1 to 128 of A-Z a-z 0-9 _ -)");
            e += (i > 0 ? ", " : "") + port + ": " + placement(l.ports()[i].placement);
          }
          e += "}";
        }
        break;
      }
      case ComponentKind::Body:
        e += "body, " + massKeys(static_cast<const Body&>(c).massProperties());
        break;
      case ComponentKind::ConnectingRod: {
        const auto& r = static_cast<const ConnectingRod&>(c);
        e += "connecting_rod, length: " + num(r.length()) + ", mass: " + num(r.mass());
        break;
      }
      case ComponentKind::CutJoint: {
        static const char* kinds[] = {"spherical", "rigid", "revolute", "universal"};
        e += std::string("cut_joint, kind: ") +
             kinds[static_cast<int>(static_cast<const CutJoint&>(c).cutKind())];
        break;
      }
      case ComponentKind::ActuatedRod: {
        const auto& r = static_cast<const ActuatedRod&>(c);
        e += std::string("actuated_rod, mode: ") + mode(r.mode());
        if (!unlimited(r.limits())) e += ", limits: " + limits(r.limits());
        if (r.assembly()) e += ", assembly: " + num(*r.assembly());
        if (r.offset() != 0.0) e += ", offset: " + num(r.offset());
        e += ", cylinder: {" + massKeys(r.cylinder()) + "}, piston: {" + massKeys(r.piston()) + "}";
        break;
      }
      case ComponentKind::Spring: {
        const auto& s = static_cast<const Spring&>(c);
        e += "spring, stiffness: " + num(s.stiffness()) + ", rest_length: " + num(s.restLength()) +
             ", damping: " + num(s.damping());
        break;
      }
      case ComponentKind::ExternalLoad: {
        const auto& l = static_cast<const ExternalLoad&>(c);
        e += "external_load, force: " + vec(l.force()) + ", torque: " + vec(l.torque()) +
             ", axes: " + (l.axes() == ExternalLoad::Axes::Local ? "local" : "world");
        break;
      }
      case ComponentKind::Assembly:
        e += typeName(static_cast<const Assembly&>(c));
        break;
    }
    return e + "}";
  }

  std::string joint(const Joint& j) {
    std::string e = toString(j.jointKind());
    e += std::string(", axis: ") + vec(j.axis()) + ", mode: " + mode(j.mode());
    if (j.jointKind() == JointKind::Screw) e += ", pitch: " + num(j.pitch());
    if (!unlimited(j.limits())) e += ", limits: " + limits(j.limits());
    const Gear& g = j.gear();
    if (g.ratio != 1.0 || g.rotor_inertia != 0.0 || g.viscous != 0.0 || g.coulomb != 0.0)
      e += ", gear: {ratio: " + num(g.ratio) + ", rotor_inertia: " + num(g.rotor_inertia) +
           ", viscous: " + num(g.viscous) + ", coulomb: " + num(g.coulomb) + "}";
    const JointSpring& s = j.spring();
    if (s.stiffness != 0.0 || s.rest != 0.0 || s.damping != 0.0)
      e += ", spring: {stiffness: " + num(s.stiffness) + ", rest: " + num(s.rest) +
           ", damping: " + num(s.damping) + "}";
    if (j.coupling().master != nullptr) {
      const Joint& m = *j.coupling().master;
      if (m.assembly() != j.assembly())
        throw Error("toYaml: " + j.describe() + " mimics " + m.describe() +
                    " of another assembly; a model file's mimic names a joint of the same scope");
      e += ", mimic: {joint: " + nameOf(m) + ", multiplier: " + num(j.coupling().ratio) +
           ", offset: " + num(j.coupling().offset) + "}";
    }
    if (j.assembly()) e += ", assembly: " + num(*j.assembly());
    if (j.offset() != 0.0) e += ", offset: " + num(j.offset());
    return e;
  }

  const Manipulator& robot_;
  std::set<const Component*> visited_;
  std::map<const Assembly*, std::vector<const Component*>> members_;
  std::vector<const Assembly*> instances_;
  std::vector<std::pair<Connector*, Connector*>> connections_;
  std::map<const Assembly*, std::string> connections_text_;
  std::map<const Assembly*, std::map<std::string, std::string>> exposes_;
  std::map<const Component*, std::string> names_;
  std::map<const Assembly*, std::set<std::string>> taken_;
  int port_count_ = 0;
};

}  // namespace yaml_write
}  // namespace

std::string toYaml(const Manipulator& robot) {
  return yaml_write::YamlWriter(robot).write();
}

void saveYaml(const Manipulator& robot, const std::string& path) {
  const std::string text = toYaml(robot);
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw Error("saveYaml: cannot write '" + path + "'");
}

}  // namespace modyn
