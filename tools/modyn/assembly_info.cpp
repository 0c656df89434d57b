// modyn info ASSEMBLY.yaml [--catalog FILE] [--json]: the AIM, the kinematic
// graph and the local POE parameters of a modular assembly (docs/cli.md).
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "modyn/modular/closed_form_dynamics.hpp"
#include "modyn/modular/poe.hpp"

namespace modyn::cli {

namespace {

using ojson = nlohmann::ordered_json;
using namespace modular;

std::string numNoNoise(double x) {
  if (std::abs(x) < 5e-13) x = 0.0;  // print rounding noise of pi rotations as 0
  std::ostringstream s;
  s << std::setprecision(6) << x;
  return s.str();
}
std::string vec(const Vector3& v) {
  std::ostringstream s;
  s << "[" << numNoNoise(v.x()) << ", " << numNoNoise(v.y()) << ", " << numNoNoise(v.z()) << "]";
  return s.str();
}
ojson jmatrix(const Transform& T) {
  ojson a = ojson::array();
  const Matrix4 M = T.matrix();
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) a.push_back(M(i, k));
  return a;
}

// An AIM entry as written in the file: p, -p, or [p, degrees] when turned.
std::string aimEntry(const AssemblySpec& a, int r, int c) {
  const double t = a.turn(r, c);
  if (t == 0.0) return std::to_string(a.aim(r, c));
  std::ostringstream s;  // (not "[" + ...: GCC 12 warns falsely about that)
  s << "[" << a.aim(r, c) << ", " << numNoNoise(t * (180.0 / M_PI)) << "]";
  return s.str();
}

const char* jointType(const Catalogue& c, const ModuleInstance& j) {
  return c.findJoint(j.module)->kind == JointKind::Prismatic ? "prismatic" : "revolute";
}

const char* modeName(const ModuleInstance& j) {
  return j.mode == JointMode::Dependent ? "dependent" : "driven";
}

// The cut of a chord (model_builder.hpp): its name and its two frames.
std::string cutName(const ModularInput& in, int chord) {
  return in.assembly.joints[static_cast<size_t>(chord)].name + "_cut";
}
std::pair<std::string, std::string> cutFrames(const ModularInput& in, int chord) {
  const size_t c = static_cast<size_t>(chord);
  const std::string& jn = in.assembly.joints[c].name;
  return {jn + (in.graph.reversed[c] ? "_housing" : "_output") + ".cut",
          in.assembly.links[static_cast<size_t>(in.graph.child_link[c])].name + ".p" +
              std::to_string(in.graph.child_port[c])};
}
// "a -j- b -k- a"
std::string cycleText(const ModularInput& in, const KinematicCycle& k) {
  std::string s = in.assembly.links[static_cast<size_t>(k.links[0])].name;
  for (size_t i = 0; i < k.joints.size(); ++i)
    s += " -" + in.assembly.joints[static_cast<size_t>(k.joints[i])].name + "- " +
         in.assembly.links[static_cast<size_t>(k.links[(i + 1) % k.links.size()])].name;
  return s;
}

ojson cyclesJson(const ModularInput& in) {
  ojson cycles = ojson::array();
  for (const KinematicCycle& k : in.graph.cycles) {
    ojson links = ojson::array(), joints = ojson::array(), dependent = ojson::array();
    for (int r : k.links) links.push_back(in.assembly.links[static_cast<size_t>(r)].name);
    for (int c : k.joints) {
      const ModuleInstance& j = in.assembly.joints[static_cast<size_t>(c)];
      joints.push_back(j.name);
      if (j.mode == JointMode::Dependent) dependent.push_back(j.name);
    }
    const auto [a1, a2] = cutFrames(in, k.chord);
    cycles.push_back({{"links", std::move(links)},
                      {"joints", std::move(joints)},
                      {"chord", in.assembly.joints[static_cast<size_t>(k.chord)].name},
                      {"dependent", std::move(dependent)},
                      {"cut",
                       {{"name", cutName(in, k.chord)},
                        {"kind", "rigid"},
                        {"frame_a1", a1},
                        {"frame_a2", a2}}}});
  }
  return cycles;
}

ojson assemblyJson(const ModularInput& in, const Model& m, const PoeModel* poe) {
  const AssemblySpec& a = in.assembly;
  const KinematicGraph& g = in.graph;
  ojson j = ojson::object();
  j["assembly"] = a.name;
  j["catalogue"] = in.catalogue.name;
  j["catalogue_file"] = in.catalogue_path;
  j["base"] = a.base;
  j["dof"] = m.nv;
  j["total_mass"] = m.totalMass();
  ojson links = ojson::array(), joints = ojson::array();
  for (const ModuleInstance& l : a.links) {
    const LinkModule& lm = *in.catalogue.findLink(l.module);
    links.push_back({{"name", l.name},
                     {"module", l.module},
                     {"type", toString(lm.kind)},
                     {"ports", lm.ports.size()}});
  }
  for (const ModuleInstance& jm : a.joints)
    joints.push_back({{"name", jm.name},
                      {"module", jm.module},
                      {"type", jointType(in.catalogue, jm)},
                      {"mode", modeName(jm)}});
  j["links"] = std::move(links);
  j["joints"] = std::move(joints);
  ojson aim = ojson::array();
  for (int r = 0; r < a.rows(); ++r) {
    ojson row = ojson::array();
    for (int c = 0; c < a.cols(); ++c) row.push_back(a.aim(r, c));
    aim.push_back(std::move(row));
  }
  j["aim"] = std::move(aim);
  // Turns of the attachments about their port axes, degrees (0: not turned).
  ojson turns = ojson::array();
  for (int r = 0; r < a.rows(); ++r) {
    ojson row = ojson::array();
    for (int c = 0; c < a.cols(); ++c) row.push_back(a.turn(r, c) * (180.0 / M_PI));
    turns.push_back(std::move(row));
  }
  j["aim_turns_deg"] = std::move(turns);
  ojson edges = ojson::array();
  for (int c : g.joint_order) {
    const size_t k = static_cast<size_t>(c);
    if (g.chord[k]) continue;  // in "cycles"
    edges.push_back({{"joint", a.joints[k].name},
                     {"parent", a.links[static_cast<size_t>(g.parent_link[k])].name},
                     {"parent_port", g.parent_port[k]},
                     {"child", a.links[static_cast<size_t>(g.child_link[k])].name},
                     {"child_port", g.child_port[k]},
                     {"reversed", static_cast<bool>(g.reversed[k])}});
  }
  // The accessibility matrix and the POE parameters are for trees (null otherwise).
  ojson access = poe != nullptr ? ojson::array() : ojson(nullptr);
  const Eigen::MatrixXi A = poe != nullptr ? accessibilityMatrix(*poe) : Eigen::MatrixXi();
  for (int r = 0; r < A.rows(); ++r) {
    ojson row = ojson::array();
    for (int c = 0; c < A.cols(); ++c) row.push_back(A(r, c));
    access.push_back(std::move(row));
  }
  j["graph"] = {{"edges", std::move(edges)},
                {"joint_order", m.jointNamesInOrder()},
                {"accessibility", std::move(access)},
                {"cycles", cyclesJson(in)}};
  if (poe == nullptr) {
    j["poe"] = nullptr;
    return j;
  }
  ojson p = ojson::array();
  for (const PoeJoint& pj : poe->joints)
    p.push_back(
        {{"joint", pj.name},
         {"type", pj.prismatic ? "prismatic" : "revolute"},
         {"parent",
          pj.parent < 0 ? ojson(nullptr) : ojson(poe->joints[static_cast<size_t>(pj.parent)].name)},
         {"link_frame", pj.link_frame},
         {"T0", jmatrix(pj.T0)},
         {"twist",
          {pj.twist.v.x(), pj.twist.v.y(), pj.twist.v.z(), pj.twist.w.x(), pj.twist.w.y(),
           pj.twist.w.z()}}});
  j["poe"] = {{"base", jmatrix(poe->base)}, {"joints", std::move(p)}};
  return j;
}

void printSubtree(const ModularInput& in, int row, int depth, std::ostream& out) {
  const AssemblySpec& a = in.assembly;
  const KinematicGraph& g = in.graph;
  for (int c : g.joint_order) {
    const size_t k = static_cast<size_t>(c);
    if (g.parent_link[k] != row) continue;
    const ModuleInstance& child = a.links[static_cast<size_t>(g.child_link[k])];
    out << std::string(static_cast<size_t>(4 + 2 * depth), ' ') << "port " << g.parent_port[k]
        << " -> " << a.joints[k].name << " (" << a.joints[k].module << ", "
        << jointType(in.catalogue, a.joints[k]) << (g.reversed[k] ? ", reversed" : "")
        << (a.joints[k].mode == JointMode::Dependent ? ", dependent" : "") << ") -> port "
        << g.child_port[k] << " of " << child.name << " (" << child.module << ")";
    if (g.chord[k]) {  // closes a cycle: no subtree
      out << ": closes a cycle, cut '" << cutName(in, c) << "'\n";
      continue;
    }
    out << "\n";
    printSubtree(in, g.child_link[k], depth + 1, out);
  }
}

void cyclesText(const ModularInput& in, std::ostream& out) {
  out << "\ncycles (closed loops; each is cut rigidly at its chord, the joint module that closes "
         "it, where the chord's\n"
         "output meets the link module's port; the dependent joints are solved from the loop):\n";
  std::vector<std::vector<std::string>> rows{{"#", "cycle", "cut", "cut frames", "dependent"}};
  int n = 0;
  for (const KinematicCycle& k : in.graph.cycles) {
    std::string dependent;
    for (int c : k.joints) {
      const ModuleInstance& j = in.assembly.joints[static_cast<size_t>(c)];
      if (j.mode == JointMode::Dependent) dependent += (dependent.empty() ? "" : ", ") + j.name;
    }
    const auto [a1, a2] = cutFrames(in, k.chord);
    rows.push_back({std::to_string(++n), cycleText(in, k), cutName(in, k.chord) + " (rigid)",
                    a1 + " = " + a2, dependent});
  }
  printTable(rows, out);
}

void assemblyText(const ModularInput& in, const Model& m, const PoeModel* poe, std::ostream& out) {
  const AssemblySpec& a = in.assembly;
  out << "assembly: " << a.name << "  (catalogue '" << in.catalogue.name << "', "
      << in.catalogue_path << ")\n";
  out << "dof: " << m.nv << "  (" << a.rows() << " link modules, " << a.cols()
      << " joint modules, base '" << a.base << "')\n";
  out << "total mass: " << numNoNoise(m.totalMass()) << " kg\n";

  out << "\nlink modules (AIM rows):\n";
  std::vector<std::vector<std::string>> rows{{"#", "name", "module", "type", "ports"}};
  for (int r = 0; r < a.rows(); ++r) {
    const LinkModule& lm = *in.catalogue.findLink(a.links[static_cast<size_t>(r)].module);
    rows.push_back({std::to_string(r + 1), a.links[static_cast<size_t>(r)].name, lm.name,
                    toString(lm.kind), std::to_string(lm.ports.size())});
  }
  printTable(rows, out);
  out << "\njoint modules (AIM columns):\n";
  // The mode column where the assembly has closed loops (trees print as before).
  const bool loops = !in.graph.isTree();
  rows = {{"#", "name", "module", "type"}};
  if (loops) rows[0].emplace_back("mode");
  for (int c = 0; c < a.cols(); ++c) {
    const ModuleInstance& j = a.joints[static_cast<size_t>(c)];
    rows.push_back({std::to_string(c + 1), j.name, j.module, jointType(in.catalogue, j)});
    if (loops) rows.back().emplace_back(modeName(j));
  }
  printTable(rows, out);

  out << "\nAIM (entry: the port of the row's module the column's joint module is attached to, 0: "
         "none):\n";
  std::vector<std::string> header{""};
  for (const ModuleInstance& j : a.joints) header.push_back(j.name);
  rows = {header};
  for (int r = 0; r < a.rows(); ++r) {
    std::vector<std::string> row{a.links[static_cast<size_t>(r)].name};
    for (int c = 0; c < a.cols(); ++c) row.push_back(aimEntry(a, r, c));
    rows.push_back(row);
  }
  printTable(rows, out);

  out << "\nkinematic graph (spanning tree from the base, joints in q order):\n";
  out << "  " << a.base << " (" << a.links[static_cast<size_t>(in.graph.base)].module << ")\n";
  printSubtree(in, in.graph.base, 0, out);
  if (poe == nullptr) {
    cyclesText(in, out);
    out << "\n(the accessibility matrix and the local POE parameters are for trees; the loops "
           "of the model: modyn assemble, then modyn info on the model)\n";
    return;
  }

  out << "\naccessibility matrix (row i: the joints on the path from the base to the link that "
         "joint i moves):\n";
  std::vector<std::string> names{""};
  for (const PoeJoint& pj : poe->joints) names.push_back(pj.name);
  rows = {names};
  const Eigen::MatrixXi A = accessibilityMatrix(*poe);
  for (int r = 0; r < A.rows(); ++r) {
    std::vector<std::string> row{poe->joints[static_cast<size_t>(r)].name};
    for (int c = 0; c < A.cols(); ++c) row.push_back(std::to_string(A(r, c)));
    rows.push_back(row);
  }
  printTable(rows, out);

  out << "\nlocal POE parameters (T_{p,i}(q) = T_{p,i}(0) exp(s_i q_i); link frame i is the module "
         "frame of the\n"
         "link joint i carries, the frame '<link>_mount' of the model; s_i = [v; w] in link frame "
         "i):\n";
  rows = {{"joint", "parent", "link frame", "T(0) xyz", "T(0) rpy", "twist v", "twist w"}};
  for (const PoeJoint& pj : poe->joints)
    rows.push_back({pj.name,
                    pj.parent < 0 ? a.base : poe->joints[static_cast<size_t>(pj.parent)].name,
                    pj.link_frame, vec(pj.T0.p), vec(rpyFromRotation(pj.T0.R)), vec(pj.twist.v),
                    vec(pj.twist.w)});
  printTable(rows, out);
}

}  // namespace

void runAssemblyInfo(const InfoOptions& options, std::ostream& out) {
  const ModularInput in = loadModularInput(options.model.path, options.catalogue_path);
  const std::unique_ptr<Manipulator> robot = buildManipulator(in.plan);
  std::optional<PoeModel> poe;
  if (in.graph.isTree()) poe = poeFromAssembly(in.catalogue, in.assembly, in.graph);
  const PoeModel* tree = poe ? &*poe : nullptr;
  if (options.json) {
    out << assemblyJson(in, robot->model(), tree).dump(2) << "\n";
  } else {
    std::ostringstream s;
    assemblyText(in, robot->model(), tree, s);
    out << s.str();
  }
}

}  // namespace modyn::cli
