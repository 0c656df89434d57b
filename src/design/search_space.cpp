// The serial search space of a design task and its enumeration without
// duplicates (docs/design.md#the-search-space).
#include "modyn/design/search_space.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "design/indexed_name.hpp"
#include "modyn/errors.hpp"

namespace modyn::design {

using modular::Catalogue;
using modular::JointModule;
using modular::LinkModule;
using modular::mate;

std::string Candidate::key() const {
  std::ostringstream s;
  for (size_t k = 0; k < joints.size(); ++k) {
    if (k > 0)
      s << ' ' << links[k - 1].module << ':' << links[k - 1].in_port << '>'
        << links[k - 1].out_port;
    s << (k > 0 ? " " : "") << 'j' << joints[k];
  }
  return s.str();
}

bool SearchSpace::admits(const Candidate& c) const {
  if (c.joints.empty() || c.links.size() + 1 != c.joints.size()) return false;
  if (c.dof() > max_dof || (max_modules > 0 && c.modules() > max_modules)) return false;
  for (size_t i = 0; i < joint_modules.size(); ++i) {
    int used = 0;
    for (int j : c.joints) used += j == joint_modules[i] ? 1 : 0;
    if (used > joint_counts[i]) return false;
  }
  for (int j : c.joints) {
    bool known = false;
    for (int m : joint_modules) known = known || m == j;
    if (!known) return false;
  }
  for (const LinkChoice& l : c.links) {
    bool known = false;
    for (const LinkChoice& o : link_options) known = known || o == l;
    if (!known) return false;
  }
  for (size_t i = 0; i < link_modules.size(); ++i) {
    int used = 0;
    for (const LinkChoice& l : c.links) used += l.module == link_modules[i] ? 1 : 0;
    if (used > link_counts[i]) return false;
  }
  return true;
}

std::string SearchSpace::describe(const Candidate& c) const {
  std::ostringstream s;
  s << catalogue->links[static_cast<size_t>(base)].name;
  for (size_t k = 0; k < c.joints.size(); ++k) {
    if (k > 0) {
      const LinkChoice& l = c.links[k - 1];
      s << " - " << catalogue->links[static_cast<size_t>(l.module)].name << '(' << l.in_port << '>'
        << l.out_port << ')';
    }
    s << " - " << catalogue->joints[static_cast<size_t>(c.joints[k])].name;
  }
  s << " - " << catalogue->links[static_cast<size_t>(tool)].name;
  return s.str();
}

SearchSpace makeSearchSpace(const Catalogue& catalogue, const Task& task, int max_modules,
                            int max_dof) {
  SearchSpace s;
  s.catalogue = &catalogue;
  const auto linkIndex = [&](const std::string& name) {
    for (size_t i = 0; i < catalogue.links.size(); ++i)
      if (catalogue.links[i].name == name) return static_cast<int>(i);
    return -1;
  };
  s.base = linkIndex(task.base_module);
  s.tool = linkIndex(task.tool_module);
  if (s.base < 0 || s.tool < 0)
    throw ArgumentError(
        "makeSearchSpace: the task is not checked against the catalogue (checkTask)");
  int joints = 0;
  for (const InventoryItem& it : task.inventory) {
    const int l = linkIndex(it.module);
    if (l >= 0) {
      // A link module in the chain is entered on one port and left on another.
      if (catalogue.links[static_cast<size_t>(l)].ports.size() < 2) continue;
      s.link_modules.push_back(l);
      s.link_counts.push_back(it.count);
      const LinkModule& m = catalogue.links[static_cast<size_t>(l)];
      const int ports = static_cast<int>(m.ports.size());
      for (int i = 1; i <= ports; ++i)
        for (int o = 1; o <= ports; ++o)
          if (i != o) s.link_options.push_back({l, i, o});
      continue;
    }
    for (size_t j = 0; j < catalogue.joints.size(); ++j)
      if (catalogue.joints[j].name == it.module) {
        s.joint_modules.push_back(static_cast<int>(j));
        s.joint_counts.push_back(it.count);
        joints += it.count;
      }
  }
  // A chain of n joints needs n - 1 link modules between them.
  int links = 0;
  for (int n : s.link_counts) links += n;
  s.max_dof = std::min(joints, links + 1);
  const int dof_limit = max_dof > 0 ? max_dof : task.max_dof;
  if (dof_limit > 0) s.max_dof = std::min(s.max_dof, dof_limit);
  s.max_modules = max_modules > 0 ? max_modules : task.max_modules;
  if (s.max_modules > 0) s.max_dof = std::min(s.max_dof, (s.max_modules - 1) / 2);
  return s;
}

namespace {

// Adds a mass, its first moment and its second moment about the world origin.
struct Moments {
  double m = 0;
  Vector3 h = Vector3::Zero();
  Matrix3 K = Matrix3::Zero();
  void add(const Transform& world_T_frame, const MassProperties& mp) {
    const Vector3 c = world_T_frame.R * mp.com + world_T_frame.p;
    m += mp.mass;
    h += mp.mass * c;
    K += world_T_frame.R * mp.inertia * world_T_frame.R.transpose() +
         mp.mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
  }
};

std::int64_t rounded(double v) {
  return std::llround(v * 1e9);
}

void pushTransform(std::vector<std::int64_t>& s, const Transform& T) {
  for (int i = 0; i < 3; ++i) {
    s.push_back(rounded(T.p(i)));
    for (int j = 0; j < 3; ++j) s.push_back(rounded(T.R(i, j)));
  }
}

void pushMoments(std::vector<std::int64_t>& s, const Moments& b) {
  s.push_back(rounded(b.m));
  for (int i = 0; i < 3; ++i) s.push_back(rounded(b.h(i)));
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) s.push_back(rounded(b.K(i, j)));
}

}  // namespace

std::vector<std::int64_t> signature(const SearchSpace& space, const Candidate& c) {
  const Catalogue& cat = *space.catalogue;
  std::vector<std::int64_t> s;
  s.reserve(c.joints.size() * 17 + 20);
  const LinkModule& base = cat.links[static_cast<size_t>(space.base)];
  Transform port = base.ports.front();  // world_T_port at q = 0
  Moments body;                         // the current moving body (nothing for the fixed one)
  for (size_t k = 0; k < c.joints.size(); ++k) {
    const JointModule& j = cat.joints[static_cast<size_t>(c.joints[k])];
    const Transform J = port * mate() * j.input.inverse();
    if (k > 0) body.add(J, j.housing);
    if (k > 0) pushMoments(s, body);
    s.push_back(c.joints[k]);
    const Vector3 w = J.R * j.axis.normalized();
    const Vector3 p = J.p;
    const bool revolute = j.kind == JointKind::Revolute;
    for (int i = 0; i < 3; ++i) s.push_back(rounded(revolute ? w(i) : 0.0));
    const Vector3 v = revolute ? Vector3(p.cross(w)) : w;
    for (int i = 0; i < 3; ++i) s.push_back(rounded(v(i)));
    body = Moments();
    body.add(J, j.rotor);
    port = J * j.output;
    if (k + 1 < c.joints.size()) {
      const LinkChoice& l = c.links[k];
      const LinkModule& lm = cat.links[static_cast<size_t>(l.module)];
      const Transform L = port * mate() * lm.ports[static_cast<size_t>(l.in_port - 1)].inverse();
      body.add(L, lm.mass);
      port = L * lm.ports[static_cast<size_t>(l.out_port - 1)];
    }
  }
  const LinkModule& tool = cat.links[static_cast<size_t>(space.tool)];
  const Transform Tm = port * mate() * tool.ports.front().inverse();
  body.add(Tm, tool.mass);
  pushMoments(s, body);
  pushTransform(s, Tm * tool.tool);
  return s;
}

namespace {

// Sequences of `length` items, item i at most counts[i] times, each use of
// item i in weights[i] ways.
double countBounded(std::vector<int>& counts, const std::vector<double>& weights, int length) {
  if (length == 0) return 1.0;
  double n = 0.0;
  for (size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] == 0 || weights[i] == 0.0) continue;
    --counts[i];
    n += weights[i] * countBounded(counts, weights, length - 1);
    ++counts[i];
  }
  return n;
}

std::vector<double> linkWeights(const SearchSpace& s) {
  std::vector<double> w;
  for (int m : s.link_modules) {
    double n = 0;
    for (const LinkChoice& o : s.link_options) n += o.module == m ? 1.0 : 0.0;
    w.push_back(n);
  }
  return w;
}

class Enumerator {
 public:
  Enumerator(const SearchSpace& s, std::size_t limit) : s_(s), limit_(limit) {}

  Enumeration run() {
    for (int n = 1; n <= s_.max_dof; ++n) {
      c_.joints.assign(static_cast<size_t>(n), 0);
      c_.links.assign(static_cast<size_t>(n - 1), LinkChoice{});
      jc_ = s_.joint_counts;
      lc_ = s_.link_counts;
      joints(0);
    }
    return std::move(out_);
  }

 private:
  void joints(size_t k) {
    if (k == c_.joints.size()) return links(0);
    for (size_t i = 0; i < s_.joint_modules.size(); ++i) {
      if (jc_[i] == 0) continue;
      --jc_[i];
      c_.joints[k] = s_.joint_modules[i];
      joints(k + 1);
      ++jc_[i];
    }
  }

  void links(size_t k) {
    if (k == c_.links.size()) return leaf();
    for (const LinkChoice& o : s_.link_options) {
      size_t i = 0;
      while (s_.link_modules[i] != o.module) ++i;
      if (lc_[i] == 0) continue;
      --lc_[i];
      c_.links[k] = o;
      links(k + 1);
      ++lc_[i];
    }
  }

  void leaf() {
    if (++out_.generated > limit_)
      throw ArgumentError("the inventory builds more than " + std::to_string(limit_) +
                          " assemblies: too many to enumerate; use the genetic search or lower "
                          "max_modules / max_dof");
    if (seen_.insert(signature(s_, c_)).second) out_.candidates.push_back(c_);
  }

  const SearchSpace& s_;
  std::size_t limit_;
  Candidate c_;
  std::vector<int> jc_, lc_;
  std::set<std::vector<std::int64_t>> seen_;
  Enumeration out_;
};

}  // namespace

double countSequences(const SearchSpace& s) {
  std::vector<int> jc = s.joint_counts, lc = s.link_counts;
  const std::vector<double> jw(jc.size(), 1.0), lw = linkWeights(s);
  double total = 0;
  for (int n = 1; n <= s.max_dof; ++n)
    total += countBounded(jc, jw, n) * countBounded(lc, lw, n - 1);
  return total;
}

Enumeration enumerateAssemblies(const SearchSpace& space, std::size_t max_candidates) {
  if (countSequences(space) > static_cast<double>(max_candidates))
    throw ArgumentError("the inventory builds " +
                        std::to_string(static_cast<long long>(countSequences(space))) +
                        " assemblies, more than the " + std::to_string(max_candidates) +
                        " the enumeration takes; use the genetic search (--method genetic) or "
                        "lower max_modules / max_dof");
  return Enumerator(space, max_candidates).run();
}

modular::AssemblySpec toAssembly(const SearchSpace& space, const Candidate& c,
                                 const std::string& name) {
  const Catalogue& cat = *space.catalogue;
  modular::AssemblySpec a;
  a.name = name;
  a.source = name;
  a.base = "base";
  const int n = c.dof();
  const auto instance = [](const std::string& name, const std::string& module) {
    modular::ModuleInstance m;
    m.name = name;
    m.module = module;
    return m;
  };
  a.links.push_back(instance("base", cat.links[static_cast<size_t>(space.base)].name));
  for (int k = 0; k + 1 < n; ++k)
    a.links.push_back(
        instance(indexedName("l", k + 1),
                 cat.links[static_cast<size_t>(c.links[static_cast<size_t>(k)].module)].name));
  a.links.push_back(instance("tool", cat.links[static_cast<size_t>(space.tool)].name));
  for (int k = 0; k < n; ++k)
    a.joints.push_back(
        instance(indexedName("j", k + 1),
                 cat.joints[static_cast<size_t>(c.joints[static_cast<size_t>(k)])].name));
  a.aim.setZero(n + 1, n);
  a.aim_line.setZero(n + 1, n);
  for (int k = 0; k < n; ++k) {
    // Joint k: input on row k (its out port, or the base's port 1), output on row k + 1.
    a.aim(k, k) = k == 0 ? 1 : c.links[static_cast<size_t>(k - 1)].out_port;
    a.aim(k + 1, k) = k + 1 == n ? 1 : c.links[static_cast<size_t>(k)].in_port;
  }
  return a;
}

std::string assemblyYaml(const SearchSpace& space, const Candidate& c, const std::string& name,
                         const std::string& catalog_path) {
  const modular::AssemblySpec a = toAssembly(space, c, name);
  std::ostringstream s;
  s << "# A " << c.dof() << "-dof assembly found by modyn design (docs/design.md):\n# "
    << space.describe(c) << "\nname: " << name << '\n';
  if (!catalog_path.empty()) s << "catalog: " << catalog_path << '\n';
  s << "base: base\n\nlinks:\n";
  for (const auto& l : a.links) s << "  - {name: " << l.name << ", module: " << l.module << "}\n";
  s << "\njoints:\n";
  for (const auto& j : a.joints) s << "  - {name: " << j.name << ", module: " << j.module << "}\n";
  s << "\naim:\n";
  for (int r = 0; r < a.rows(); ++r) {
    s << "  - [";
    for (int k = 0; k < a.cols(); ++k) s << (k > 0 ? ", " : "") << a.aim(r, k);
    s << "]   # " << a.links[static_cast<size_t>(r)].name << '\n';
  }
  return s.str();
}

}  // namespace modyn::design
