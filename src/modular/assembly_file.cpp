// The assembly-file reader (docs/modular.md#the-assembly-file).
#include "modyn/modular/assembly_file.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>

#include "../io/text_file.hpp"
#include "../io/yaml_values.hpp"

namespace modyn::modular {

int AssemblySpec::linkIndex(const std::string& n) const {
  for (int r = 0; r < rows(); ++r)
    if (links[r].name == n) return r;
  return -1;
}

int AssemblySpec::jointIndex(const std::string& n) const {
  for (int c = 0; c < cols(); ++c)
    if (joints[c].name == n) return c;
  return -1;
}

namespace {

using namespace yamlio;

class AssemblyReader {
 public:
  explicit AssemblyReader(const std::string& source) : r_(source) {}

  AssemblySpec read(const YAML::Node& root) {
    AssemblySpec a;
    a.source = r_.source();
    const Fields top =
        r_.fields(root, "the assembly", {"name", "catalog", "base", "links", "joints", "aim"});
    if (const Field* n = top.find("name")) a.name = r_.identifier(n->value, "assembly 'name'");
    if (const Field* c = top.find("catalog")) {
      a.catalog = r_.text(c->value, "assembly 'catalog'");
      const std::filesystem::path p(a.catalog);
      if (p.is_relative()) a.catalog = (std::filesystem::path(a.source).parent_path() / p).string();
    }
    a.links = instances(r_.require(top, "links", "the assembly"), "links");
    a.joints = instances(r_.require(top, "joints", "the assembly"), "joints");
    for (const auto* list : {&a.links, &a.joints})
      for (const ModuleInstance& m : *list) checkUnique(a, m);
    const YAML::Node& base = r_.require(top, "base", "the assembly");
    a.base = r_.identifier(base, "assembly 'base'");
    a.base_line = lineOf(base);
    if (a.linkIndex(a.base) < 0)
      r_.fail(base, "the base '" + a.base + "' is not one of the link modules (rows); " +
                        suggestion(a.base, names(a.links)) + "rows: " + joinList(names(a.links)));
    readAim(a, r_.require(top, "aim", "the assembly"));
    return a;
  }

 private:
  std::vector<ModuleInstance> instances(const YAML::Node& n, const std::string& key) const {
    const std::string what = "assembly '" + key + "'";
    if (!n.IsSequence() || n.size() == 0)
      r_.fail(n,
              what + " must be a non-empty list of {name: .., module: ..}, got " + describeNode(n));
    std::vector<ModuleInstance> out;
    const bool joints = key == "joints";
    for (auto it = n.begin(); it != n.end(); ++it) {
      const Fields f = joints
                           ? r_.fields(*it, what + " entry", {"name", "module", "mode", "assembly"})
                           : r_.fields(*it, what + " entry", {"name", "module"});
      ModuleInstance m;
      m.line = f.line();
      m.name = r_.identifier(r_.require(f, "name", what + " entry"), what + " entry 'name'");
      m.module = r_.identifier(r_.require(f, "module", what + " entry '" + m.name + "'"),
                               "module of '" + m.name + "'");
      // Closed loops (docs/modular.md#closed-loops): the keys of the model format.
      if (const Field* mode = f.find("mode")) {
        const std::string v = r_.text(mode->value, "joint module '" + m.name + "' 'mode'");
        if (v == "dependent")
          m.mode = JointMode::Dependent;
        else if (v != "driven")
          r_.fail(mode->value, "joint module '" + m.name +
                                   "' 'mode' must be 'driven' or 'dependent', got '" + v + "'");
        m.mode_line = lineOf(mode->value);
      }
      if (const Field* q = f.find("assembly"))
        m.assembly = r_.number(q->value, "joint module '" + m.name + "' 'assembly'");
      out.push_back(m);
    }
    return out;
  }

  void checkUnique(const AssemblySpec& a, const ModuleInstance& m) const {
    // Names are unique over rows and columns: they name the model's frames.
    for (const auto* list : {&a.links, &a.joints})
      for (const ModuleInstance& o : *list) {
        if (&o == &m) return;
        if (o.name == m.name)
          r_.fail(m.line, "duplicate module instance name '" + m.name +
                              "' (first defined at line " + std::to_string(o.line) + ")");
      }
  }

  static std::vector<std::string> names(const std::vector<ModuleInstance>& v) {
    std::vector<std::string> out;
    out.reserve(v.size());
    for (const ModuleInstance& m : v) out.push_back(m.name);
    return out;
  }

  void readAim(AssemblySpec& a, const YAML::Node& n) const {
    const int rows = a.rows(), cols = a.cols();
    a.aim_line_first = lineOf(n);
    if (!n.IsSequence() || static_cast<int>(n.size()) != rows)
      r_.fail(n, "'aim' must be a list of " + std::to_string(rows) +
                     " rows, one per link module (" + joinList(names(a.links)) + "), got " +
                     describeNode(n));
    a.aim.setZero(rows, cols);
    a.aim_line.setZero(rows, cols);
    a.aim_turn.setZero(rows, cols);
    int r = 0;
    for (auto row = n.begin(); row != n.end(); ++row, ++r) {
      const std::string what =
          "'aim' row " + std::to_string(r + 1) + " (link module '" + a.links[r].name + "')";
      if (!row->IsSequence() || static_cast<int>(row->size()) != cols)
        r_.fail(*row, what + " must be a list of " + std::to_string(cols) +
                          " port numbers, one per joint module (" + joinList(names(a.joints)) +
                          "), got " + describeNode(*row));
      int c = 0;
      for (auto e = row->begin(); e != row->end(); ++e, ++c) {
        const std::string entry =
            what + " entry " + std::to_string(c + 1) + " (joint module '" + a.joints[c].name + "')";
        // [p, deg]: mounted turned about the port axis (docs/modular.md#turned-modules).
        const bool turned = e->IsSequence();
        if (turned && e->size() != 2)
          r_.fail(*e, entry + ": a turned attachment is [port, degrees], got " + describeNode(*e));
        const YAML::Node port = turned ? (*e)[0] : *e;
        int v = -1;
        // -p: the joint module's output on port p (docs/modular.md#reversed-joint-modules).
        if (!isPlainScalar(port) || !YAML::convert<int>::decode(port, v) ||
            v == std::numeric_limits<int>::min())
          r_.fail(*e, entry +
                          " must be a port number p (or -p: the joint module's output on port "
                          "p, or [p, degrees]: turned about the port axis), or 0 (not attached), "
                          "got " +
                          describeNode(port));
        if (turned) {
          if (v == 0)
            r_.fail(*e,
                    entry + " turns an attachment that is not there (port 0); a turn needs a port");
          double deg = 0.0;
          const YAML::Node turn = (*e)[1];
          if (!isPlainScalar(turn) || !YAML::convert<double>::decode(turn, deg) ||
              !std::isfinite(deg))
            r_.fail(*e, entry + ": the turn must be a finite number of degrees, got " +
                            describeNode(turn));
          a.aim_turn(r, c) = deg * (M_PI / 180.0);
        }
        a.aim(r, c) = v;
        a.aim_line(r, c) = lineOf(*e);
      }
    }
  }

  Reader r_;
};

}  // namespace

AssemblySpec loadAssemblyString(const std::string& text, const std::string& source_name) {
  AssemblySpec a;
  parseYaml(text, source_name,
            [&](const YAML::Node& root) { a = AssemblyReader(source_name).read(root); });
  return a;
}

AssemblySpec loadAssembly(const std::string& path) {
  return loadAssemblyString(io::readTextFile(path), path);
}

namespace {

// Whether `text` may have a key "aim" anywhere: the word aim (possibly quoted)
// followed by a colon. A file without one is no assembly, and a large model
// file need not be parsed a second time to learn that.
bool mayHaveAimKey(const std::string& text) {
  for (size_t at = text.find("aim"); at != std::string::npos; at = text.find("aim", at + 1)) {
    const auto word = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    };
    if (at > 0 && word(text[at - 1])) continue;
    size_t k = at + 3;
    if (k < text.size() && (text[k] == '"' || text[k] == '\'')) ++k;
    while (k < text.size() && (text[k] == ' ' || text[k] == '\t')) ++k;
    if (k < text.size() && text[k] == ':') return true;
  }
  return false;
}

}  // namespace

bool isAssemblyFile(const std::string& path) {
  try {
    const std::string text = io::readTextFile(path);
    if (!mayHaveAimKey(text)) return false;
    const YAML::Node root = YAML::Load(text);
    return root.IsMap() && root["aim"].IsDefined();
  } catch (const std::exception&) {
    return false;  // not YAML, or unreadable: not an assembly file
  }
}

}  // namespace modyn::modular
