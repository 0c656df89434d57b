// Validation of an AIM and its spanning tree (docs/modular.md#validation).
#include "modyn/modular/kinematic_graph.hpp"

#include <algorithm>
#include <cstdlib>
#include <functional>

#include "../io/yaml_values.hpp"
#include "modyn/errors.hpp"

namespace modyn::modular {

namespace {

using yamlio::joinList;
using yamlio::suggestion;

class GraphBuilder {
 public:
  GraphBuilder(const Catalogue& c, const AssemblySpec& a) : c_(c), a_(a) {}

  KinematicGraph build() {
    checkModules();
    checkPorts();
    checkColumns();
    spanningTree();
    checkCycles();
    return g_;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw ParseError(a_.source, line, what);
  }

  std::string row(int r) const {
    return "link module '" + a_.links[r].name + "' (row " + std::to_string(r + 1) + ")";
  }
  std::string col(int c) const {
    return "joint module '" + a_.joints[c].name + "' (column " + std::to_string(c + 1) + ")";
  }
  int entryLine(int r, int c) const {
    const int l = a_.aim_line.size() > 0 ? a_.aim_line(r, c) : 0;
    return l > 0 ? l : a_.aim_line_first;
  }

  void checkModules() {
    std::vector<std::string> link_names, joint_names;
    for (const LinkModule& m : c_.links) link_names.push_back(m.name);
    for (const JointModule& m : c_.joints) joint_names.push_back(m.name);
    const int base = a_.linkIndex(a_.base);
    if (base < 0)
      fail(a_.base_line, "the base '" + a_.base + "' is not one of the link modules (rows)");
    g_.base = base;
    links_.resize(a_.links.size());
    for (int r = 0; r < a_.rows(); ++r) {
      const ModuleInstance& m = a_.links[r];
      const LinkModule* lm = c_.findLink(m.module);
      if (lm == nullptr) {
        if (c_.findJoint(m.module) != nullptr)
          fail(m.line, row(r) + " is of module '" + m.module +
                           "', a joint module; rows are link modules (" + joinList(link_names) +
                           ")");
        fail(m.line, row(r) + " has unknown module '" + m.module + "'; " +
                         suggestion(m.module, link_names) + "link modules of catalogue '" +
                         c_.name + "': " + joinList(link_names));
      }
      links_[r] = lm;
    }
    // The named base first: a base module elsewhere is then the second base.
    if (links_[base]->kind != LinkModuleKind::Base)
      fail(a_.links[base].line, "the base " + row(base) + " is of module '" + links_[base]->name +
                                    "', a " + toString(links_[base]->kind) +
                                    " module; the base row needs a module of type base");
    for (int r = 0; r < a_.rows(); ++r)
      if (r != base && links_[r]->kind == LinkModuleKind::Base)
        fail(a_.links[r].line, row(r) + " is of module '" + links_[r]->name +
                                   "', a base module, but the base is '" + a_.base +
                                   "'; an assembly has one base");
    for (int c = 0; c < a_.cols(); ++c) {
      const ModuleInstance& m = a_.joints[c];
      if (c_.findJoint(m.module) != nullptr) continue;
      if (c_.findLink(m.module) != nullptr)
        fail(m.line, col(c) + " is of module '" + m.module +
                         "', a link module; columns are joint modules (" + joinList(joint_names) +
                         ")");
      fail(m.line, col(c) + " has unknown module '" + m.module + "'; " +
                       suggestion(m.module, joint_names) + "joint modules of catalogue '" +
                       c_.name + "': " + joinList(joint_names));
    }
  }

  void checkPorts() {
    std::vector<int> user;  // per port of the row: the first column using it
    for (int r = 0; r < a_.rows(); ++r) {
      const int nports = static_cast<int>(links_[r]->ports.size());
      user.assign(static_cast<size_t>(nports) + 1, -1);
      for (int c = 0; c < a_.cols(); ++c) {
        const int p = std::abs(a_.aim(r, c));  // -p: the joint's output on port p
        if (p > nports)
          fail(entryLine(r, c),
               "AIM entry (" + row(r) + ", " + col(c) + ") is port " + std::to_string(p) +
                   ", but module '" + links_[r]->name + "' has " + std::to_string(nports) +
                   (nports == 1 ? " port (1)" : " ports (1 to " + std::to_string(nports) + ")"));
        if (p == 0) continue;
        const int c2 = user[static_cast<size_t>(p)];
        if (c2 >= 0)
          fail(entryLine(r, c), "port " + std::to_string(p) + " of " + row(r) +
                                    " is used twice: by " + col(c2) + " and by " + col(c) +
                                    "; a port takes one joint module");
        user[static_cast<size_t>(p)] = c;
      }
    }
  }

  void checkColumns() {
    const int cols = a_.cols();
    ends_.assign(cols, {});
    for (int c = 0; c < cols; ++c) {
      for (int r = 0; r < a_.rows(); ++r)
        if (a_.aim(r, c) != 0) ends_[c].push_back(r);
      if (ends_[c].size() != 2) {
        std::string attached = "no link module";
        if (!ends_[c].empty()) {
          attached.clear();
          for (int r : ends_[c]) attached += (attached.empty() ? "" : ", ") + row(r);
        }
        fail(a_.joints[c].line,
             col(c) + " is attached to " + std::to_string(ends_[c].size()) +
                 (ends_[c].size() == 1 ? " link module (" : " link modules (") + attached +
                 "); a joint module connects exactly two link modules, so its column "
                 "has exactly two non-zero entries");
      }
      if (a_.aim(ends_[c][0], c) < 0 && a_.aim(ends_[c][1], c) < 0)
        fail(a_.joints[c].line, col(c) + " has its output on both link modules (" +
                                    row(ends_[c][0]) + " and " + row(ends_[c][1]) +
                                    " have negative entries); at most one entry of a column is "
                                    "negative, the link module holding the joint's output");
    }
  }

  // Depth-first from the base. A joint reaching a link already in the tree is
  // a chord: found first from its deeper link (in a depth-first search of an
  // undirected graph the other end is an ancestor, still being visited), it
  // is put in the order where that ancestor, its parent link, reaches it. A
  // link never reached is disconnected.
  void spanningTree() {
    const int rows = a_.rows(), cols = a_.cols();
    g_.parent_link.assign(cols, -1);
    g_.child_link.assign(cols, -1);
    g_.parent_port.assign(cols, 0);
    g_.child_port.assign(cols, 0);
    g_.reversed.assign(cols, false);
    g_.parent_turn.assign(cols, 0.0);
    g_.child_turn.assign(cols, 0.0);
    g_.parent_joint.assign(rows, -1);
    g_.child_joints.assign(rows, {});
    g_.chord.assign(cols, false);
    // The joints on each row's ports, by port number (each port holds one).
    std::vector<std::vector<std::pair<int, int>>> on_ports(static_cast<size_t>(rows));
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c)
        if (a_.aim(r, c) != 0)
          on_ports[static_cast<size_t>(r)].emplace_back(std::abs(a_.aim(r, c)), c);
      std::sort(on_ports[static_cast<size_t>(r)].begin(), on_ports[static_cast<size_t>(r)].end());
    }
    const auto attach = [&](int c, int parent, int child) {
      g_.parent_link[c] = parent;
      g_.child_link[c] = child;
      g_.parent_port[c] = std::abs(a_.aim(parent, c));
      g_.child_port[c] = std::abs(a_.aim(child, c));
      g_.reversed[c] = a_.aim(parent, c) < 0;  // the output on the side of the base
      g_.parent_turn[c] = a_.turn(parent, c);
      g_.child_turn[c] = a_.turn(child, c);
    };
    std::vector<bool> seen(rows, false);
    std::function<void(int)> visit = [&](int r) {
      seen[r] = true;
      g_.link_order.push_back(r);
      for (const auto& [p, c] : on_ports[static_cast<size_t>(r)]) {
        if (c == g_.parent_joint[r]) continue;
        const int other = ends_[c][0] == r ? ends_[c][1] : ends_[c][0];
        if (!g_.chord[c] && seen[other]) {  // closes a cycle; its parent is `other`
          g_.chord[c] = true;
          attach(c, other, r);
          continue;
        }
        g_.child_joints[static_cast<size_t>(r)].push_back(c);
        g_.joint_order.push_back(c);
        if (g_.chord[c]) continue;  // reached from its parent link: its place in the order
        attach(c, r, other);
        g_.parent_joint[other] = c;
        visit(other);
      }
    };
    visit(g_.base);
    for (int r = 0; r < rows; ++r)
      if (!seen[r])
        fail(a_.links[r].line, row(r) + " is not connected to the base '" + a_.base +
                                   "' through joint modules; attach it (AIM entries) or remove it");
    for (const int c : g_.joint_order) {
      if (!g_.chord[c]) continue;
      KinematicCycle k;
      k.chord = c;
      for (int r = g_.child_link[c]; r != g_.parent_link[c];
           r = g_.parent_link[g_.parent_joint[r]]) {
        k.links.push_back(r);
        k.joints.push_back(g_.parent_joint[r]);
      }
      k.links.push_back(g_.parent_link[c]);
      std::reverse(k.links.begin(), k.links.end());
      std::reverse(k.joints.begin(), k.joints.end());
      k.joints.push_back(c);
      g_.cycles.push_back(std::move(k));
    }
  }

  // "a -j- b -k- c -l- a".
  std::string cycleText(const KinematicCycle& k) const {
    std::string s = a_.links[k.links[0]].name;
    for (size_t i = 0; i < k.joints.size(); ++i)
      s += " -" + a_.joints[k.joints[i]].name + "- " +
           a_.links[k.links[(i + 1) % k.links.size()]].name;
    return s;
  }

  // A cycle becomes a closed loop solved for its dependent joint modules
  // (docs/modular.md#closed-loops): it needs at least one, and a dependent
  // joint module off every cycle has no loop to solve it. Whether the counts
  // match the cut's constraints is the model's loop analysis to say.
  void checkCycles() {
    std::vector<bool> on_cycle(static_cast<size_t>(a_.cols()), false);
    for (const KinematicCycle& k : g_.cycles) {
      bool dependent = false;
      for (const int c : k.joints) {
        on_cycle[static_cast<size_t>(c)] = true;
        dependent |= a_.joints[c].mode == JointMode::Dependent;
      }
      if (!dependent)
        fail(a_.joints[k.chord].line,
             "the assembly has a cycle: " + cycleText(k) +
                 ", and none of its joint modules is dependent; a closed loop is solved for its "
                 "dependent joints: give the joint modules of the loop that are not actuated "
                 "'mode: dependent' in 'joints' (the loop is cut rigidly at " +
                 col(k.chord) +
                 "; it needs as many dependent coordinates as the cut has independent "
                 "constraints: 6 for a spatial loop, 3 for a planar one)");
    }
    for (int c = 0; c < a_.cols(); ++c)
      if (a_.joints[c].mode == JointMode::Dependent && !on_cycle[static_cast<size_t>(c)]) {
        const int line = a_.joints[c].mode_line > 0 ? a_.joints[c].mode_line : a_.joints[c].line;
        fail(line, col(c) + " is dependent, but it lies on no cycle of the assembly" +
                       (g_.cycles.empty() ? std::string(" (the assembly is a tree)") : "") +
                       "; only the joint modules of closed loops are solved from their loops, "
                       "make it driven (remove 'mode: dependent')");
      }
  }

  const Catalogue& c_;
  const AssemblySpec& a_;
  KinematicGraph g_;
  std::vector<const LinkModule*> links_;
  std::vector<std::vector<int>> ends_;
};

}  // namespace

KinematicGraph buildKinematicGraph(const Catalogue& catalogue, const AssemblySpec& assembly) {
  return GraphBuilder(catalogue, assembly).build();
}

}  // namespace modyn::modular
