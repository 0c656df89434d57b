// The design task reader (docs/design.md#the-task-file).
#include <cmath>

#include "../io/text_file.hpp"
#include "../io/yaml_values.hpp"
#include "modyn/design/task.hpp"

namespace modyn::design {

namespace {

using namespace yamlio;

class TaskReader {
 public:
  explicit TaskReader(const std::string& source) : r_(source) {}

  Task read(const YAML::Node& root) {
    Task t;
    t.source = r_.source();
    const Fields top = r_.fields(root, "the task",
                                 {"base", "tool", "inventory", "poses", "tolerance", "payload",
                                  "paths", "obstacles", "limits", "collision", "ik"});
    readBase(t, r_.require(top, "base", "the task"));
    {
      const YAML::Node& n = r_.require(top, "tool", "the task");
      const Fields f = r_.fields(n, "task 'tool'", {"module"});
      const YAML::Node& m = r_.require(f, "module", "task 'tool'");
      t.tool_module = r_.identifier(m, "task 'tool' 'module'");
      t.tool_line = lineOf(m);
    }
    readInventory(t, r_.require(top, "inventory", "the task"));
    r_.require(top, "poses", "the task");
    readPoses(t, *top.find("poses"));
    if (const Field* f = top.find("tolerance")) {
      const Fields tol = r_.fields(f->value, "task 'tolerance'", {"position", "orientation"});
      if (const Field* p = tol.find("position"))
        t.position_tolerance = positive(p->value, "task 'tolerance' 'position'");
      if (const Field* o = tol.find("orientation"))
        t.orientation_tolerance = positive(o->value, "task 'tolerance' 'orientation'");
    }
    if (const Field* f = top.find("payload")) {
      const Fields p = r_.fields(f->value, "task 'payload'", {"mass", "com"});
      t.payload_mass =
          r_.nonNegative(r_.require(p, "mass", "task 'payload'"), "task 'payload' 'mass'", " kg");
      if (const Field* c = p.find("com"))
        t.payload_com = r_.vector3(c->value, "task 'payload' 'com'");
    }
    if (const Field* f = top.find("paths")) readPaths(t, f->value);
    if (const Field* f = top.find("obstacles")) readObstacles(t, f->value);
    if (const Field* f = top.find("limits")) {
      const Fields l = r_.fields(f->value, "task 'limits'", {"max_modules", "max_dof"});
      if (const Field* m = l.find("max_modules"))
        t.max_modules = atLeast(m->value, 3, "task 'limits' 'max_modules'");
      if (const Field* d = l.find("max_dof"))
        t.max_dof = atLeast(d->value, 1, "task 'limits' 'max_dof'");
    }
    if (const Field* f = top.find("collision")) {
      const Fields c = r_.fields(f->value, "task 'collision'", {"radius", "self"});
      if (const Field* rad = c.find("radius"))
        t.collision_radius = r_.nonNegative(rad->value, "task 'collision' 'radius'", " m");
      if (const Field* s = c.find("self"))
        t.self_collision = boolean(s->value, "task 'collision' 'self'");
    }
    if (const Field* f = top.find("ik")) {
      const Fields k = r_.fields(f->value, "task 'ik'", {"restarts", "seed"});
      if (const Field* rs = k.find("restarts"))
        t.ik_restarts = atLeast(rs->value, 0, "task 'ik' 'restarts'");
      if (const Field* s = k.find("seed"))
        t.seed = static_cast<unsigned long long>(atLeast(s->value, 0, "task 'ik' 'seed'"));
    }
    return t;
  }

 private:
  void readBase(Task& t, const YAML::Node& n) const {
    const Fields f = r_.fields(n, "task 'base'", {"module", "placement"});
    const YAML::Node& m = r_.require(f, "module", "task 'base'");
    t.base_module = r_.identifier(m, "task 'base' 'module'");
    t.base_line = lineOf(m);
    if (const Field* p = f.find("placement"))
      t.base_placement = r_.placement(p->value, "task 'base' 'placement'");
  }

  void readInventory(Task& t, const YAML::Node& n) const {
    t.inventory_line = lineOf(n);
    if (!n.IsMap() || n.size() == 0)
      r_.fail(n,
              "task 'inventory' must be a non-empty mapping from catalogue module to count "
              "({RD80: 2, CUBE100: 1}), got " +
                  describeNode(n));
    const Fields f = r_.fields(n, "task 'inventory'");
    for (const Field& item : f.items()) {
      InventoryItem it;
      it.module = item.key;
      it.count = atLeast(item.value, 1, "task 'inventory' count of '" + item.key + "'");
      it.line = lineOf(item.key_node);
      t.inventory.push_back(it);
    }
  }

  void readPoses(Task& t, const Field& field) const {
    const YAML::Node& n = field.value;
    if (!n.IsSequence() || n.size() == 0)
      r_.fail(n.IsNull() ? lineOf(field.key_node) : lineOf(n),
              "task 'poses' must be a non-empty list of {xyz: [x, y, z], rpy: [r, p, y]} "
              "(rpy or quaternion optional: without, the pose is position only), got " +
                  describeNode(n));
    int k = 0;
    for (auto it = n.begin(); it != n.end(); ++it) {
      ++k;
      const std::string what = "task pose " + std::to_string(k);
      const Fields f = r_.fields(*it, what, {"xyz", "rpy", "quaternion", "rotation"});
      r_.require(f, "xyz", what);
      TaskPose p;
      p.line = f.line();
      p.pose = r_.placement(*it, what);
      p.position_only = !f.has("rpy") && !f.has("quaternion") && !f.has("rotation");
      t.poses.push_back(p);
    }
  }

  void readPaths(Task& t, const YAML::Node& n) const {
    if (!n.IsSequence())
      r_.fail(n,
              "task 'paths' must be a list of {from: k, to: l, type: joint|cartesian, "
              "samples: n, duration: s}, got " +
                  describeNode(n));
    const int poses = static_cast<int>(t.poses.size());
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string what = "task path";
      const Fields f = r_.fields(*it, what, {"from", "to", "type", "samples", "duration"});
      TaskPath p;
      p.line = f.line();
      for (int* end : {&p.from, &p.to}) {
        const char* key = end == &p.from ? "from" : "to";
        const YAML::Node& v = r_.require(f, key, what);
        const int k = r_.integer(v, what + " '" + key + "'");
        if (k < 1 || k > poses)
          r_.fail(v, what + " '" + key + "' must name a pose, 1 to " + std::to_string(poses) +
                         ", got " + std::to_string(k));
        *end = k - 1;
      }
      if (const Field* ty = f.find("type")) {
        const std::string s = r_.text(ty->value, what + " 'type'");
        if (s == "cartesian")
          p.kind = TaskPath::Kind::Cartesian;
        else if (s != "joint")
          r_.fail(ty->value, what + " 'type' must be 'joint' or 'cartesian', got '" + s + "'");
      }
      if (const Field* s = f.find("samples")) p.samples = atLeast(s->value, 1, what + " 'samples'");
      if (const Field* d = f.find("duration"))
        p.duration = r_.nonNegative(d->value, what + " 'duration'", " s");
      t.paths.push_back(p);
    }
  }

  void readObstacles(Task& t, const YAML::Node& n) const {
    if (!n.IsSequence())
      r_.fail(n,
              "task 'obstacles' must be a list of boxes {center: [x, y, z], size: [a, b, c], "
              "rpy: [r, p, y]}, got " +
                  describeNode(n));
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string what = "task obstacle";
      const Fields f = r_.fields(*it, what, {"center", "size", "rpy"});
      ObstacleBox b;
      b.line = f.line();
      b.center = r_.vector3(r_.require(f, "center", what), what + " 'center'");
      const YAML::Node& s = r_.require(f, "size", what);
      b.size = r_.vector3(s, what + " 'size'");
      if (!(b.size.minCoeff() > 0.0)) r_.fail(s, what + " 'size' must be three lengths > 0");
      if (const Field* rpy = f.find("rpy"))
        b.R = Transform::FromXyzRpy(Vector3::Zero(), r_.vector3(rpy->value, what + " 'rpy'")).R;
      t.obstacles.push_back(b);
    }
  }

  double positive(const YAML::Node& n, const std::string& what) const {
    const double v = r_.number(n, what);
    if (!(v > 0.0)) r_.fail(n, what + " must be > 0, got " + describeNode(n));
    return v;
  }

  int atLeast(const YAML::Node& n, int low, const std::string& what) const {
    const int v = r_.integer(n, what);
    if (v < low)
      r_.fail(n, what + " must be at least " + std::to_string(low) + ", got " + std::to_string(v));
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& what) const {
    bool b = false;
    if (!isPlainScalar(n) || !YAML::convert<bool>::decode(n, b))
      r_.fail(n, what + " must be true or false, got " + describeNode(n));
    return b;
  }

  Reader r_;
};

}  // namespace

Task loadTaskString(const std::string& text, const std::string& source_name) {
  Task t;
  parseYaml(text, source_name,
            [&](const YAML::Node& root) { t = TaskReader(source_name).read(root); });
  return t;
}

Task loadTask(const std::string& path) {
  return loadTaskString(io::readTextFile(path), path);
}

void checkTask(const Task& task, const modular::Catalogue& catalogue) {
  using modular::LinkModuleKind;
  const auto fail = [&](int line, const std::string& what) {
    throw ParseError(task.source, line, what);
  };
  const std::string names = yamlio::joinList(catalogue.moduleNames());
  const modular::LinkModule* base = catalogue.findLink(task.base_module);
  if (base == nullptr || base->kind != LinkModuleKind::Base)
    fail(task.base_line, "the base '" + task.base_module + "' is not a base module of catalogue '" +
                             catalogue.name + "' (" + catalogue.source + ")");
  const modular::LinkModule* tool = catalogue.findLink(task.tool_module);
  if (tool == nullptr || tool->kind != LinkModuleKind::EndEffector)
    fail(task.tool_line, "the tool '" + task.tool_module +
                             "' is not an end-effector module of catalogue '" + catalogue.name +
                             "' (" + catalogue.source + ")");
  bool joints = false;
  for (const InventoryItem& it : task.inventory) {
    const modular::LinkModule* l = catalogue.findLink(it.module);
    if (l == nullptr && catalogue.findJoint(it.module) == nullptr)
      fail(it.line, "the inventory names '" + it.module + "', which is not in catalogue '" +
                        catalogue.name + "' (" + catalogue.source + "); " +
                        yamlio::suggestion(it.module, catalogue.moduleNames()) +
                        "modules: " + names);
    if (l != nullptr && l->kind != LinkModuleKind::Link)
      fail(it.line, "the inventory names '" + it.module + "', a " + modular::toString(l->kind) +
                        " module; the base and the tool are given by 'base' and 'tool'");
    joints = joints || l == nullptr;
  }
  if (!joints)
    fail(task.inventory_line, "the inventory has no joint module: no assembly of it can move");
}

}  // namespace modyn::design
