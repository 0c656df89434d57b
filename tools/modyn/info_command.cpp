// modyn info MODEL [--json]  (assembly files: assembly_info.cpp)
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "commands.hpp"

namespace modyn::cli {

namespace {

// Constraints of the element that its group solves (the others are redundant).
int keptConstraints(const Model& m, const LoopClosure& l) {
  const ClosureGroup& g = m.closure_groups[l.group];
  int n = 0;
  for (int r = l.row - g.row; r < l.row - g.row + l.rows; ++r)
    n += g.keep_pos[static_cast<size_t>(r)] >= 0 ? 1 : 0;
  return n;
}

// "spherical cut", "rigid cut", ... (the element's kind without "joint").
std::string elementLabel(const LoopClosure& l) {
  std::string s = toString(l.kind);
  const std::string tail = " joint";
  if (s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0)
    s.resize(s.size() - tail.size());
  return s;
}

using ojson = nlohmann::ordered_json;

std::string bodyName(const Model& m, int b) {
  return b < 0 ? std::string() : m.body_names[static_cast<size_t>(b)];
}

// "[lower, upper]" (a stream, not operator+: GCC 12 warns falsely on "[" + string&&).
std::string interval(double lower, double upper) {
  std::ostringstream s;
  s << std::setprecision(6) << "[" << lower << ", " << upper << "]";
  return s.str();
}

// Infinite limits become null in JSON.
ojson limit(double x) {
  return std::isfinite(x) ? ojson(x) : ojson(nullptr);
}

// The assembled value of a dependent joint: a number for a one-coordinate
// joint, all its entries of q (a free-flyer's [x y z qx qy qz qw]) otherwise.
ojson assembledJson(const Model& m, int joint) {
  if (m.nq_joint[joint] == 1) return m.assembly_q_tree(m.idx_q[joint]);
  ojson a = ojson::array();
  for (int k = 0; k < m.nq_joint[joint]; ++k) a.push_back(m.assembly_q_tree(m.idx_q[joint] + k));
  return a;
}

std::string assembledText(const Model& m, int joint) {
  if (m.nq_joint[joint] == 1) return num(m.assembly_q_tree(m.idx_q[joint]));
  std::ostringstream s;
  s << "[";
  for (int k = 0; k < m.nq_joint[joint]; ++k)
    s << (k > 0 ? ", " : "") << num(m.assembly_q_tree(m.idx_q[joint] + k));
  s << "]";
  return s.str();
}

std::vector<std::vector<int>> childrenOf(const Model& m) {
  std::vector<std::vector<int>> children(static_cast<size_t>(m.nbodies));
  for (int b = 1; b < m.nbodies; ++b) children[static_cast<size_t>(m.parent[b])].push_back(b);
  return children;
}

bool hasDrive(const Model& m, int b) {
  return m.gear_ratio[b] != 1.0 || m.armature[b] != 0.0 || m.damping[b] != 0.0 ||
         m.coulomb[b] != 0.0 || m.stiffness[b] != 0.0;
}
bool hasDrives(const Model& m) {
  for (int b = 1; b < m.nbodies; ++b)
    if (hasDrive(m, b)) return true;
  return false;
}

ojson infoJson(const Model& m) {
  ojson j = ojson::object();
  j["name"] = m.name;
  j["dof"] = m.nv;
  j["nq"] = m.nq;
  j["nv"] = m.nv;
  j["joint_names"] = m.jointNamesInOrder();
  ojson joints = ojson::array();
  for (int b = 1; b < m.nbodies; ++b) {
    const JointLimits& l = m.limits[b];
    joints.push_back({{"name", m.joint_names[b]},
                      {"type", toString(m.joint_type[b])},
                      {"body", m.body_names[b]},
                      {"idx_q", m.idx_q[b]},
                      {"nq", m.nq_joint[b]},
                      {"idx_v", m.idx_v[b]},
                      {"nv", m.nv_joint[b]},
                      {"coupled", m.isCoupled(b)},
                      {"lower", limit(l.lower)},
                      {"upper", limit(l.upper)},
                      {"velocity", limit(l.velocity)},
                      {"effort", limit(l.effort)},
                      {"gear_ratio", m.gear_ratio[b]},
                      {"armature", m.armature[b]},
                      {"damping", m.damping[b]},
                      {"coulomb", m.coulomb[b]},
                      {"stiffness", m.stiffness[b]},
                      {"rest", m.rest[b]}});
  }
  j["joints"] = std::move(joints);
  ojson frames = ojson::array();
  ojson frame_details = ojson::array();
  for (const Frame& f : m.frames) {
    frames.push_back(f.name);
    frame_details.push_back(
        {{"name", f.name}, {"body", bodyName(m, f.body)}, {"kind", toString(f.kind)}});
  }
  j["frames"] = std::move(frames);
  j["frame_details"] = std::move(frame_details);
  ojson bodies = ojson::array();
  for (int b = 0; b < m.nbodies; ++b) {
    const Inertia& I = m.inertia[b];
    ojson body = {{"name", m.body_names[b]},
                  {"parent", b == 0 ? ojson(nullptr) : ojson(bodyName(m, m.parent[b]))},
                  {"joint", b == 0 ? ojson(nullptr) : ojson(m.joint_names[b])},
                  {"joint_type", toString(m.joint_type[b])},
                  {"mass", I.mass},
                  {"com", {I.com.x(), I.com.y(), I.com.z()}}};
    bodies.push_back(std::move(body));
  }
  j["bodies"] = std::move(bodies);
  j["total_mass"] = m.totalMass();
  j["gravity"] = {m.gravity.x(), m.gravity.y(), m.gravity.z()};
  j["mimics"] = ojson::array();
  for (const MimicRecord& r : m.mimics)
    j["mimics"].push_back({{"joint", r.joint},
                           {"mimicked", r.mimicked},
                           {"multiplier", r.multiplier},
                           {"offset", r.offset}});
  j["nq_tree"] = m.nq_tree;
  j["couplings"] = ojson::array();
  for (const JointCoupling& c : m.couplings)
    j["couplings"].push_back({{"joint", m.joint_names[c.body]},
                              {"master", m.joint_names[c.master]},
                              {"ratio", c.ratio},
                              {"offset", c.offset}});
  // Closed loops in solution order.
  j["loops"] = ojson::array();
  for (const LoopClosure& l : m.loops) {
    ojson path = ojson::array();
    for (int b : l.path) path.push_back(m.joint_names[b]);
    const ClosureGroup& g = m.closure_groups[l.group];
    std::string kind = toString(l.kind);
    std::replace(kind.begin(), kind.end(), ' ', '_');
    j["loops"].push_back({{"rod", l.rod},
                          {"kind", kind},
                          {"constraints", l.rows},
                          {"kept_constraints", keptConstraints(m, l)},
                          {"dependent_joint", m.joint_names[l.joint]},
                          {"length", l.length},
                          {"body_a", m.body_names[l.body_a]},
                          {"body_b", m.body_names[l.body_b]},
                          {"joints", std::move(path)},
                          {"group", l.group},
                          {"method", g.analytic ? "analytic" : "numeric"},
                          // The branch: the joint's value where init() closed the loop.
                          {"assembly_value", assembledJson(m, l.joint)}});
  }
  j["warnings"] = m.warnings;
  return j;
}

// The body tree, one line per body, indented by its depth. Deep chains (a
// 10,000-joint one) are printed with an explicit stack, and their indentation
// stops at kMaxIndentDepth levels, where the line says its depth instead.
constexpr int kMaxIndentDepth = 24;

void printTree(const Model& m, const std::vector<std::vector<int>>& children, std::ostream& out) {
  std::vector<std::pair<int, int>> todo{{0, 0}};  // (body, depth)
  while (!todo.empty()) {
    const auto [b, depth] = todo.back();
    todo.pop_back();
    out << std::string(static_cast<size_t>(2 + 2 * std::min(depth, kMaxIndentDepth)), ' ');
    if (depth > kMaxIndentDepth) out << "[depth " << depth << "] ";
    out << m.body_names[b];
    if (b == 0)
      out << "  (world)";
    else
      out << "  <- " << m.joint_names[b] << " (" << toString(m.joint_type[b]) << ")";
    out << "  mass " << num(m.inertia[b].mass) << "\n";
    const auto& kids = children[static_cast<size_t>(b)];
    for (size_t k = kids.size(); k-- > 0;)
      todo.emplace_back(kids[k], depth + 1);  // first child on top
  }
}

void infoText(const Model& m, std::ostream& out) {
  out << "model: " << m.name << "\n";
  out << "dof: " << m.nv << "  (nq " << m.nq << ", nv " << m.nv << ", " << m.njoints()
      << " joints, " << m.nbodies << " bodies including the world)\n";
  out << "total mass: " << num(m.totalMass()) << " kg\n";

  out << "\njoints (model order):\n";
  std::vector<std::vector<std::string>> rows{{"#", "name", "type", "q index", "limits"}};
  for (int b = 1; b < m.nbodies; ++b) {
    const JointLimits& l = m.limits[b];
    const bool limited = std::isfinite(l.lower) || std::isfinite(l.upper);
    rows.push_back({std::to_string(b - 1), m.joint_names[b], toString(m.joint_type[b]),
                    m.isCoupled(b) ? std::string("coupled") : std::to_string(m.idx_q[b]),
                    limited ? interval(l.lower, l.upper) : std::string("none")});
  }
  printTable(rows, out);

  if (hasDrives(m)) {
    out << "\ndrives (joints with a gear, friction or a spring):\n";
    rows = {{"name", "gear ratio", "armature", "damping", "coulomb", "stiffness", "rest"}};
    for (int b = 1; b < m.nbodies; ++b)
      if (hasDrive(m, b))
        rows.push_back({m.joint_names[b], num(m.gear_ratio[b]), num(m.armature[b]),
                        num(m.damping[b]), num(m.coulomb[b]), num(m.stiffness[b]), num(m.rest[b])});
    printTable(rows, out);
  }

  out << "\nbodies:\n";
  rows = {{"name", "parent", "joint", "joint type", "mass [kg]"}};
  for (int b = 0; b < m.nbodies; ++b)
    rows.push_back({m.body_names[b], b == 0 ? "-" : bodyName(m, m.parent[b]),
                    b == 0 ? "-" : m.joint_names[b], toString(m.joint_type[b]),
                    num(m.inertia[b].mass)});
  printTable(rows, out);

  out << "\nframes:\n";
  rows = {{"name", "body", "kind"}};
  for (const Frame& f : m.frames) rows.push_back({f.name, bodyName(m, f.body), toString(f.kind)});
  printTable(rows, out);

  out << "\ntree:\n";
  printTree(m, childrenOf(m), out);

  if (!m.couplings.empty()) {
    out << "\ncoupled joints (no coordinate of their own):\n";
    for (const JointCoupling& c : m.couplings)
      out << "  " << m.joint_names[c.body] << " = " << num(c.ratio) << " * "
          << m.joint_names[c.master] << " + " << num(c.offset) << "\n";
  } else if (!m.mimics.empty()) {
    out << "\nmimic joints (recorded, not coupled):\n";
    for (const MimicRecord& r : m.mimics)
      out << "  " << r.joint << " = " << num(r.multiplier) << " * " << r.mimicked << " + "
          << num(r.offset) << "\n";
  }
  if (!m.loops.empty()) {
    out << "\nclosed loops (solved in this order):\n";
    int k = 1;
    for (const LoopClosure& l : m.loops) {
      std::string joints;
      for (int b : l.path) joints += (joints.empty() ? "" : ", ") + m.joint_names[b];
      const ClosureGroup& g = m.closure_groups[l.group];
      out << "  " << k++ << ". "
          << (l.kind == ConstraintKind::Distance
                  ? "rod " + l.rod + " (" + num(l.length) + " m)"
                  : elementLabel(l) + " " + l.rod +
                        (keptConstraints(m, l) < l.rows
                             ? " (keeps " + std::to_string(keptConstraints(m, l)) + " of its " +
                                   std::to_string(l.rows) +
                                   " constraints, the others are redundant)"
                             : std::string()))
          << " gives " << m.joint_names[l.joint] << " ("
          << (g.analytic      ? std::string("closed form")
              : g.nloops == 1 ? std::string("numeric")
                              : "numeric, with " + std::to_string(g.nloops - 1) + " other loop(s)")
          << "; assembled at " << assembledText(m, l.joint) << "); loop joints: " << joints << "\n";
    }
  }
  out << "\nwarnings:" << (m.warnings.empty() ? " none" : "") << "\n";
  for (const std::string& w : m.warnings) out << "  " << w << "\n";
}

}  // namespace

void runInfo(const InfoOptions& options, std::ostream& out) {
  // A YAML file with an 'aim' key is a modular assembly, not a model.
  if (isAssemblyModel(options.model)) {
    return runAssemblyInfo(options, out);
  }
  if (!options.catalogue_path.empty())
    throw InputError("--catalog is for assembly files; '" + options.model.path +
                     "' is a model file");
  std::unique_ptr<Manipulator> robot = loadForCli(options.model);
  const Model& m = robot->model();
  if (options.json) {
    out << infoJson(m).dump(2) << "\n";
  } else {
    std::ostringstream s;
    infoText(m, s);
    out << s.str();
  }
}

}  // namespace modyn::cli
