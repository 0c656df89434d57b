#pragma once
// The serial assemblies an inventory can build (docs/design.md#the-search-space):
//   base - j1 - l1 - j2 - l2 - ... - l(n-1) - jn - tool
// joint modules j and link modules l from the inventory, each link module
// entered on one port and left on another, every attachment unturned and
// every joint module's input towards the base. Two candidates are the same
// robot when their signatures agree: the joints' screw axes, types, limits
// and drives and every body's mass, first and second moments in world
// coordinates at q = 0, and the tool pose at q = 0 -- by the product of
// exponentials these fix the forward kinematics and the dynamics at every q,
// so identical modules, a module's port symmetries and the joint offsets they
// move along the chain are pruned, whatever produces them.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "modyn/design/task.hpp"
#include "modyn/modular/assembly_file.hpp"
#include "modyn/modular/catalogue.hpp"

namespace modyn::design {

// A link module in the chain: catalogue link index and the two ports (1-based).
struct LinkChoice {
  int module = 0;
  int in_port = 1, out_port = 2;
  bool operator==(const LinkChoice&) const = default;
};

struct Candidate {
  std::vector<int> joints;        // catalogue joint indices, base first
  std::vector<LinkChoice> links;  // joints.size() - 1 of them, links[k] between joints k and k+1
  bool operator==(const Candidate&) const = default;
  int dof() const { return static_cast<int>(joints.size()); }
  int modules() const { return static_cast<int>(joints.size() + links.size()) + 2; }
  std::string key() const;  // "RD80 CUBE100:1>5 RD60 ..." style, for maps and messages
};

// The inventory as catalogue indices and counts, and the candidates' limits.
struct SearchSpace {
  const modular::Catalogue* catalogue = nullptr;
  int base = -1, tool = -1;        // catalogue link indices
  std::vector<int> joint_modules;  // catalogue joint indices in the inventory
  std::vector<int> joint_counts;   // how many of each
  std::vector<int> link_modules;   // catalogue link indices in the inventory
  std::vector<int> link_counts;
  int max_dof = 0;      // the inventory's joint count, or the task's limit
  int max_modules = 0;  // 0: no limit
  // Every (module, in, out) a link slot can take, modules in inventory order.
  std::vector<LinkChoice> link_options;

  // Whether the candidate is within the inventory and the limits.
  bool admits(const Candidate& c) const;
  // A readable name of a candidate, module names along the chain.
  std::string describe(const Candidate& c) const;
};

// The space of a checked task (checkTask) on its catalogue; the catalogue must
// outlive it. max_modules / max_dof > 0 override the task's limits.
SearchSpace makeSearchSpace(const modular::Catalogue& catalogue, const Task& task,
                            int max_modules = 0, int max_dof = 0);

// The geometric signature of a candidate (see the header comment), rounded so
// that equal robots give equal vectors.
std::vector<std::int64_t> signature(const SearchSpace& space, const Candidate& c);

struct Enumeration {
  std::vector<Candidate> candidates;  // one per distinct robot, in generation order
  std::size_t generated = 0;          // sequences generated before the pruning
};

// Every distinct robot of the space (fewest joints first). Throws
// ArgumentError when more than `max_candidates` sequences would be generated
// (then use the genetic search), with the count.
Enumeration enumerateAssemblies(const SearchSpace& space, std::size_t max_candidates = 2'000'000);
// How many sequences enumerateAssemblies generates (before pruning).
double countSequences(const SearchSpace& space);

// The candidate as an assembly: rows "base", "l1", ..., "tool" (so the tool
// frame of the generated model is "tool"), columns "j1" ... "jn".
modular::AssemblySpec toAssembly(const SearchSpace& space, const Candidate& c,
                                 const std::string& name = "design");
// The assembly as an assembly file (docs/modular.md#the-assembly-file) whose
// 'catalog' is `catalog_path` (omitted when empty).
std::string assemblyYaml(const SearchSpace& space, const Candidate& c, const std::string& name,
                         const std::string& catalog_path);

}  // namespace modyn::design
