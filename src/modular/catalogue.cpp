// The module catalogue reader (docs/modular.md#the-catalogue).
#include "modyn/modular/catalogue.hpp"

#include <cmath>

#include "../io/text_file.hpp"
#include "../io/yaml_values.hpp"
#include "modyn/errors.hpp"

namespace modyn::modular {

Transform mate(double turn) {
  // Rz(turn) Rx(pi); quarter turns (what flanges are made for) exactly.
  double c = std::cos(turn), s = std::sin(turn);
  const double quarters = turn / (M_PI / 2.0);
  if (std::abs(quarters - std::round(quarters)) < 1e-12) {
    const long k = std::lround(quarters) % 4;
    const int kk = static_cast<int>(k < 0 ? k + 4 : k);
    c = kk == 0 ? 1.0 : kk == 2 ? -1.0 : 0.0;
    s = kk == 1 ? 1.0 : kk == 3 ? -1.0 : 0.0;
  }
  Matrix3 R;
  R << c, s, 0, s, -c, 0, 0, 0, -1;
  return Transform::Rotation(R);
}

const char* toString(LinkModuleKind k) {
  switch (k) {
    case LinkModuleKind::Base:
      return "base";
    case LinkModuleKind::Link:
      return "link";
    case LinkModuleKind::EndEffector:
      return "end_effector";
  }
  return "?";
}

const LinkModule* Catalogue::findLink(const std::string& n) const {
  for (const LinkModule& m : links)
    if (m.name == n) return &m;
  return nullptr;
}

const JointModule* Catalogue::findJoint(const std::string& n) const {
  for (const JointModule& m : joints)
    if (m.name == n) return &m;
  return nullptr;
}

std::vector<std::string> Catalogue::moduleNames() const {
  std::vector<std::string> out;
  for (const LinkModule& m : links) out.push_back(m.name);
  for (const JointModule& m : joints) out.push_back(m.name);
  return out;
}

namespace {

using namespace yamlio;

const std::vector<std::string> kTypes{"base", "link", "end_effector", "revolute", "prismatic"};

class CatalogueReader {
 public:
  explicit CatalogueReader(const std::string& source) : r_(source) {}

  Catalogue read(const YAML::Node& root) {
    Catalogue c;
    c.source = r_.source();
    const Fields top = r_.fields(root, "the catalogue", {"name", "modules"});
    c.name = "catalogue";
    if (const Field* n = top.find("name")) c.name = r_.identifier(n->value, "catalogue 'name'");
    const YAML::Node& modules = r_.require(top, "modules", "the catalogue");
    const Fields mods = r_.fields(modules, "catalogue 'modules'");
    if (mods.items().empty())
      r_.fail(modules, "catalogue 'modules' is empty; define at least one module");
    for (const Field& m : mods.items()) {
      const std::string name = r_.identifier(m.key_node, "module name");
      readModule(c, name, m.value);
    }
    return c;
  }

 private:
  void readModule(Catalogue& c, const std::string& name, const YAML::Node& n) {
    const std::string what = "module '" + name + "'";
    const Fields f = r_.fields(n, what);
    const YAML::Node& type_node = r_.require(f, "type", what);
    const std::string type = r_.text(type_node, what + " 'type'");
    if (type == "revolute" || type == "prismatic") {
      r_.checkKeys(f, what,
                   {"type", "axis", "input", "output", "housing", "rotor", "gear", "limits"});
      JointModule j;
      j.name = name;
      j.line = f.line();
      j.kind = type == "revolute" ? JointKind::Revolute : JointKind::Prismatic;
      j.axis = r_.axis(r_.require(f, "axis", what), what + " 'axis'").normalized();
      j.input = r_.placement(r_.require(f, "input", what), what + " 'input'");
      j.output = r_.placement(r_.require(f, "output", what), what + " 'output'");
      if (const Field* h = f.find("housing"))
        j.housing = massProperties(h->value, what + " 'housing'");
      if (const Field* h = f.find("rotor")) j.rotor = massProperties(h->value, what + " 'rotor'");
      if (const Field* g = f.find("gear")) j.gear = r_.gear(g->value, what + " 'gear'");
      if (const Field* l = f.find("limits")) j.limits = r_.limits(l->value, what + " 'limits'");
      c.joints.push_back(j);
      return;
    }
    LinkModule l;
    l.name = name;
    l.line = f.line();
    if (type == "base") {
      l.kind = LinkModuleKind::Base;
    } else if (type == "link") {
      l.kind = LinkModuleKind::Link;
    } else if (type == "end_effector") {
      l.kind = LinkModuleKind::EndEffector;
    } else {
      r_.fail(type_node, what + " has unknown type '" + type + "'; " + suggestion(type, kTypes) +
                             "valid types: " + joinList(kTypes));
    }
    std::vector<std::string> keys{"type", "mass", "com", "inertia", "ports"};
    if (l.kind == LinkModuleKind::EndEffector) keys.emplace_back("tool");
    r_.checkKeys(f, what, keys);
    l.mass = r_.massProperties(f, what, true);
    const YAML::Node& ports = r_.require(f, "ports", what);
    if (!ports.IsSequence() || ports.size() == 0)
      r_.fail(ports,
              what + " 'ports' must be a non-empty list of placements (port 1, port 2, ...), got " +
                  describeNode(ports));
    int k = 1;
    for (auto it = ports.begin(); it != ports.end(); ++it, ++k)
      l.ports.push_back(r_.placement(*it, what + " port " + std::to_string(k)));
    if (l.kind == LinkModuleKind::EndEffector) {
      if (l.ports.size() != 1)
        r_.fail(ports, what + ": an end effector has exactly one port, got " + describeNode(ports));
      l.tool = r_.placement(r_.require(f, "tool", what), what + " 'tool'");
    }
    c.links.push_back(l);
  }

  // Modules have no lenient mode: an inertia no rigid body has is an error.
  MassProperties massProperties(const YAML::Node& n, const std::string& what) const {
    return r_.massProperties(r_.fields(n, what, {"mass", "com", "inertia"}), what, true);
  }

  Reader r_;
};

}  // namespace

Catalogue loadCatalogueString(const std::string& text, const std::string& source_name) {
  Catalogue c;
  parseYaml(text, source_name,
            [&](const YAML::Node& root) { c = CatalogueReader(source_name).read(root); });
  return c;
}

Catalogue loadCatalogue(const std::string& path) {
  return loadCatalogueString(io::readTextFile(path), path);
}

}  // namespace modyn::modular
