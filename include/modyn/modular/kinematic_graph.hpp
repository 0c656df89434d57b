#pragma once
// The kinematic graph of an assembly (vertices: link modules, edges: joint
// modules) and its spanning tree rooted at the base, with the checks that make
// an AIM a valid tree-structured robot.
#include <string>
#include <vector>

#include "modyn/modular/assembly_file.hpp"
#include "modyn/modular/catalogue.hpp"

namespace modyn::modular {

// An independent cycle of the kinematic graph: the tree path from the chord's
// parent link (nearer the base) down to its child link, closed by the chord.
struct KinematicCycle {
  int chord = -1;           // joint column that closes it (not in the spanning tree)
  std::vector<int> links;   // link rows around it, from the chord's parent link
  std::vector<int> joints;  // joint columns around it: links[k] -joints[k]- links[k+1]
                            // (the last is the chord, back to links[0])
};

struct KinematicGraph {
  int base = 0;  // row of the base
  // Per joint column: the link nearer the base (its input side), the other
  // link (output side), and the ports (1-based) of each they are attached to.
  // For a chord the parent link is the one nearer the base in the tree.
  std::vector<int> parent_link, child_link, parent_port, child_port;
  // Per joint column: the turns (rad) of its two attachments about their port axes.
  std::vector<double> parent_turn, child_turn;
  // Per joint column: mounted the other way round, its output on the parent
  // link and its input (housing) on the child (a negative entry in the parent's row).
  std::vector<bool> reversed;
  // Per link row: the joint column towards the base (-1 for the base), and
  // the joint columns whose parent link it is (tree joints and chords), in
  // increasing port number.
  std::vector<int> parent_joint;
  std::vector<std::vector<int>> child_joints;
  // Joint columns depth-first from the base, ports visited in increasing
  // number (chords where their parent link reaches them): the order of the
  // joints in the generated model.
  std::vector<int> joint_order;
  // Link rows in the same depth-first order, base first.
  std::vector<int> link_order;
  // Per joint column: whether it closes a cycle (a chord of the spanning tree).
  std::vector<bool> chord;
  // One independent cycle per chord, in joint_order. Empty for a tree.
  std::vector<KinematicCycle> cycles;
  bool isTree() const { return cycles.empty(); }
};

// Check the assembly against the catalogue and build its graph. Throws
// ParseError at the line of the offending row, column or entry for: unknown
// modules, a joint module in a row or a link module in a column, a base row
// that is not a base module (or a base module elsewhere), a port the module
// does not have, a port used twice, a joint attached to other than two links
// or with its output on both, a link module not connected to the base, a
// cycle none of whose joint modules is dependent, a dependent joint module on
// no cycle.
KinematicGraph buildKinematicGraph(const Catalogue& catalogue, const AssemblySpec& assembly);

}  // namespace modyn::modular
