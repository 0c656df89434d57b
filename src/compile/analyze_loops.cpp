// Loops closed by connecting rods: for each rod, the bodies of its loop (the
// tree paths from its two ends up to their lowest common ancestor); a matching
// of rods to the DEPENDENT joints on their loops (augmenting paths); and an
// order of solution such that every loop is solved after the loops whose
// dependent joints it contains (strongly connected components: a component of
// more than one rod is a coupled system, outside the analytic class).
#include <algorithm>
#include <functional>
#include <string>

#include "modyn/errors.hpp"
#include "phases.hpp"

namespace modyn::detail {

namespace {

std::vector<int> loopPath(const Model& m, int a, int b, int& lca) {
  std::vector<int> up_a, up_b;
  for (int x = a; x > 0; x = m.parent[x]) up_a.push_back(x);
  for (int x = b; x > 0; x = m.parent[x]) up_b.push_back(x);
  // Strip the common part (from the root).
  lca = 0;
  while (!up_a.empty() && !up_b.empty() && up_a.back() == up_b.back()) {
    lca = up_a.back();
    up_a.pop_back();
    up_b.pop_back();
  }
  std::vector<int> path = up_a;
  path.insert(path.end(), up_b.begin(), up_b.end());
  return path;
}

std::string names(const Model& m, const std::vector<int>& bodies) {
  std::string s;
  for (int b : bodies) s += (s.empty() ? "'" : ", '") + m.joint_names[b] + "'";
  return s.empty() ? "none" : s;
}

}  // namespace

void analyzeLoops(const Model& model, const std::vector<PendingRod>& rods,
                  const std::vector<int>& dependent, std::vector<PendingLoop>& loops) {
  const int nr = static_cast<int>(rods.size());
  std::vector<char> is_dep(model.nbodies, 0);
  for (int b : dependent) is_dep[b] = 1;
  // Candidates of each rod: the dependent joints on its loop.
  std::vector<std::vector<int>> paths(nr), candidates(nr);
  std::vector<int> lcas(nr);
  for (int r = 0; r < nr; ++r) {
    const PendingRod& rod = rods[r];
    if (rod.body_a == rod.body_b)
      throw ModelError(
          rod.what + ": both ends are on the same rigid body '" + model.body_names[rod.body_a] +
              "'; a connecting rod must tie two bodies that move relative to each other",
          ElementKind::Rod, rod.name);
    paths[r] = loopPath(model, rod.body_a, rod.body_b, lcas[r]);
    for (int b : paths[r])
      if (is_dep[b]) candidates[r].push_back(b);
    if (candidates[r].empty())
      throw ModelError(rod.what + " closes a loop with no DEPENDENT joint (its joints: " +
                           names(model, paths[r]) +
                           "); make one of them DEPENDENT, it is solved from the loop",
                       ElementKind::Rod, rod.name);
  }
  for (int b : dependent) {
    bool on_loop = false;
    for (int r = 0; r < nr; ++r)
      on_loop |= std::find(paths[r].begin(), paths[r].end(), b) != paths[r].end();
    if (!on_loop)
      throw ModelError(
          "joint '" + model.joint_names[b] +
              "' is DEPENDENT but lies on no loop closed by a connecting rod; dependent joints are "
              "solved by loop closures",
          ElementKind::Joint, model.joint_names[b]);
  }
  if (static_cast<int>(dependent.size()) != nr)
    throw ModelError(
        "the model has " + std::to_string(dependent.size()) + " DEPENDENT joint(s) (" +
            names(model, dependent) + ") but " + std::to_string(nr) +
            " connecting rod(s); each rod closes one loop and solves exactly one dependent joint",
        dependent.empty() ? ElementKind::Rod : ElementKind::Joint,
        dependent.empty() ? rods.front().name : model.joint_names[dependent.front()]);

  // Bipartite matching rods -> dependent joints (Kuhn's augmenting paths).
  std::vector<int> rod_of(model.nbodies, -1), joint_of(nr, -1);
  std::vector<char> seen;
  std::function<bool(int)> augment = [&](int r) -> bool {
    for (int b : candidates[r]) {
      if (seen[b]) continue;
      seen[b] = 1;
      if (rod_of[b] < 0 || augment(rod_of[b])) {
        rod_of[b] = r;
        joint_of[r] = b;
        return true;
      }
    }
    return false;
  };
  for (int r = 0; r < nr; ++r) {
    seen.assign(model.nbodies, 0);
    if (!augment(r))
      throw ModelError(
          rods[r].what + ": no dependent joint is left for its loop (candidates " +
              names(model, candidates[r]) +
              " are all needed by other loops); every loop needs a dependent joint of its own",
          ElementKind::Rod, rods[r].name);
  }

  // Rod r depends on rod s when r's loop contains the joint s solves.
  std::vector<std::vector<int>> needs(nr);
  for (int r = 0; r < nr; ++r)
    for (int b : paths[r])
      if (is_dep[b] && rod_of[b] != r) needs[r].push_back(rod_of[b]);
  // Tarjan's SCC; components come out in reverse topological order of `needs`
  // edges, i.e. a rod's prerequisites first.
  std::vector<int> index(nr, -1), low(nr, 0), stack, order;
  std::vector<char> on_stack(nr, 0);
  int counter = 0;
  std::function<void(int)> strong = [&](int r) {
    index[r] = low[r] = counter++;
    stack.push_back(r);
    on_stack[r] = 1;
    for (int s : needs[r]) {
      if (index[s] < 0) {
        strong(s);
        low[r] = std::min(low[r], low[s]);
      } else if (on_stack[s]) {
        low[r] = std::min(low[r], index[s]);
      }
    }
    if (low[r] != index[r]) return;
    std::vector<int> component;
    int s = -1;
    do {
      s = stack.back();
      stack.pop_back();
      on_stack[s] = 0;
      component.push_back(s);
    } while (s != r);
    if (component.size() > 1) {
      std::string list;
      for (int c : component)
        list += (list.empty() ? "" : ", ") + rods[c].what + " (solving '" +
                model.joint_names[joint_of[c]] + "')";
      throw ModelError("loops " + list +
                           " are coupled: each contains a dependent joint another one solves, so "
                           "they must be solved "
                           "simultaneously, which is outside the analytically solvable class (one "
                           "loop, one joint at "
                           "a time)",
                       ElementKind::Rod, rods[component.front()].name);
    }
    order.push_back(r);
  };
  for (int r = 0; r < nr; ++r)
    if (index[r] < 0) strong(r);

  loops.clear();
  for (int r : order) {
    PendingLoop l;
    l.rod = r;
    l.joint = joint_of[r];
    l.lca = lcas[r];
    l.path = paths[r];
    loops.push_back(std::move(l));
  }
}

}  // namespace modyn::detail
