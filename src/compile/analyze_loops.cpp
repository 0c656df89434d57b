// Loops closed by connecting rods and cut joints (elements): for each, the
// bodies of its loop (the tree paths from its two ends up to their lowest
// common ancestor); a matching of the elements' constraints (one per rod,
// three to six per cut joint) to the coordinates of the DEPENDENT joints on
// their loops (augmenting paths; constraints left over must prove redundant
// at the assembly); and an order of solution: the strongly
// connected components of "this loop contains a coordinate matched to a
// constraint of that loop" are the blocks solved together, each after the
// blocks it needs. A block of one rod matched to a revolute or prismatic
// joint, with one-coordinate joints only on its loop, is solved in closed
// form; the others numerically.
#include <algorithm>
#include <functional>
#include <string>

#include "closure/constraint_rows.hpp"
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
                  const std::vector<int>& dependent, ClosureMethod method,
                  std::vector<PendingLoop>& loops, std::vector<PendingGroup>& groups) {
  const int nr = static_cast<int>(rods.size());
  std::vector<char> is_dep(model.nbodies, 0);
  for (int b : dependent) is_dep[b] = 1;
  // The dependent coordinates (unknowns of the closures), per dependent joint.
  std::vector<int> first_dof(model.nbodies, -1), dof_body;
  for (int b : dependent) {
    first_dof[b] = static_cast<int>(dof_body.size());
    for (int k = 0; k < nvOf(model.joint_type[b]); ++k) dof_body.push_back(b);
  }
  const int nd = static_cast<int>(dof_body.size());
  // Candidates of each rod: the coordinates of the dependent joints on its loop.
  std::vector<std::vector<int>> paths(nr), candidates(nr);
  std::vector<int> lcas(nr);
  for (int r = 0; r < nr; ++r) {
    const PendingRod& rod = rods[r];
    if (rod.body_a == rod.body_b)
      throw ModelError(rod.what + ": both ends are on the same rigid body '" +
                           model.body_names[rod.body_a] + "'; a " +
                           toString(elementKind(rod.kind)) +
                           " must tie two bodies that move relative to each other",
                       elementKind(rod.kind), rod.name);
    paths[r] = loopPath(model, rod.body_a, rod.body_b, lcas[r]);
    for (int b : paths[r])
      if (is_dep[b])
        for (int k = 0; k < nvOf(model.joint_type[b]); ++k)
          candidates[r].push_back(first_dof[b] + k);
    if (candidates[r].empty())
      throw ModelError(rod.what + " closes a loop with no DEPENDENT joint (its joints: " +
                           names(model, paths[r]) +
                           "); make one of them DEPENDENT, it is solved from the loop",
                       elementKind(rod.kind), rod.name);
  }
  for (int b : dependent) {
    bool on_loop = false;
    for (int r = 0; r < nr; ++r)
      on_loop |= std::find(paths[r].begin(), paths[r].end(), b) != paths[r].end();
    if (!on_loop)
      throw ModelError(
          "joint '" + model.joint_names[b] +
              "' is DEPENDENT but lies on no loop closed by a connecting rod or a cut joint; "
              "dependent joints are solved by loop closures",
          ElementKind::Joint, model.joint_names[b]);
  }
  // The constraints: element of each, and each element's first.
  std::vector<int> row_element, first_row(nr);
  for (int r = 0; r < nr; ++r) {
    first_row[r] = static_cast<int>(row_element.size());
    for (int k = 0; k < rowsOf(rods[r].kind); ++k) row_element.push_back(r);
  }
  const int nrows = static_cast<int>(row_element.size());
  // Bipartite matching constraints -> dependent coordinates (Kuhn's
  // augmenting paths; a constraint's candidates are its element's): first
  // one constraint of each element, then the others. An element left with no
  // coordinate is one too many for its loops' coordinates, a coordinate left
  // without a constraint one too few. An element's unmatched constraints
  // must be redundant (a planar loop closed by a rigid cut keeps three of its
  // six): the assembly shows it, numerically (set_up_loops.cpp).
  const std::string counts =
      nd == nrows
          ? std::string()
          : constraintCounts(nd, names(model, dependent), nrows) +
                "; the loops determine the dependent coordinates when each has a constraint of "
                "its own and the other constraints are redundant";
  std::vector<int> row_of(nd, -1), dof_of(nrows, -1);
  std::vector<char> seen;
  std::function<bool(int)> augment = [&](int row) -> bool {
    for (int c : candidates[row_element[row]]) {
      if (seen[c]) continue;
      seen[c] = 1;
      if (row_of[c] < 0 || augment(row_of[c])) {
        row_of[c] = row;
        dof_of[row] = c;
        return true;
      }
    }
    return false;
  };
  for (int r = 0; r < nr; ++r)
    for (int k = 0; k < rowsOf(rods[r].kind); ++k) {
      seen.assign(nd, 0);
      if (augment(first_row[r] + k)) break;
    }
  for (int row = 0; row < nrows; ++row)
    if (dof_of[row] < 0) {
      seen.assign(nd, 0);
      augment(row);
    }
  // An element none of whose constraints has a coordinate determines nothing.
  for (int r = 0; r < nr; ++r) {
    bool any = false;
    for (int k = 0; k < rowsOf(rods[r].kind); ++k) any = any || dof_of[first_row[r] + k] >= 0;
    if (!any)
      throw ModelError(
          rods[r].what + ": no dependent coordinate is left for its loop (the coordinates of " +
              names(model,
                    [&] {
                      std::vector<int> b;
                      for (int c : candidates[r])
                        if (b.empty() || b.back() != dof_body[c]) b.push_back(dof_body[c]);
                      return b;
                    }()) +
              " are all determined by other loops); every constraint needs a coordinate of its "
              "own" +
              counts,
          elementKind(rods[r].kind), rods[r].name);
  }
  // A coordinate left over is determined by no loop. About its joint, with
  // the elements whose loops it is on.
  for (int c = 0; c < nd; ++c) {
    if (row_of[c] >= 0) continue;
    const int b = dof_body[c];
    std::string through;
    int nthrough = 0;
    for (int r = 0; r < nr; ++r)
      if (std::find(paths[r].begin(), paths[r].end(), b) != paths[r].end()) {
        through += (through.empty() ? "" : ", ") + rods[r].what;
        ++nthrough;
      }
    throw ModelError(
        "joint '" + model.joint_names[b] + "' is DEPENDENT, but no loop is left to determine " +
            (nvOf(model.joint_type[b]) > 1 ? "all its coordinates" : "its coordinate") +
            ": the constraint" + (nthrough > 1 ? "s" : "") + " of the loop" +
            (nthrough > 1 ? "s" : "") + " through it (" + through +
            (nthrough > 1 ? ") already determine other dependent coordinates"
                          : ") already determines another dependent coordinate") +
            counts + "; make a joint driven, or add a connecting rod or a cut joint",
        ElementKind::Joint, model.joint_names[b]);
  }

  // Element r needs element s when r's loop contains a coordinate matched to
  // a constraint of s.
  std::vector<std::vector<int>> needs(nr);
  for (int r = 0; r < nr; ++r)
    for (int c : candidates[r])
      if (row_element[row_of[c]] != r) needs[r].push_back(row_element[row_of[c]]);
  // Tarjan's SCC; components come out in reverse topological order of `needs`
  // edges, i.e. a rod's prerequisites first.
  std::vector<int> index(nr, -1), low(nr, 0), stack;
  std::vector<std::vector<int>> components;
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
    std::sort(component.begin(), component.end());  // the rods in the order written
    components.push_back(std::move(component));
  };
  for (int r = 0; r < nr; ++r)
    if (index[r] < 0) strong(r);

  loops.clear();
  groups.clear();
  for (const std::vector<int>& component : components) {
    PendingGroup g;
    g.first = static_cast<int>(loops.size());
    g.n = static_cast<int>(component.size());
    for (int r : component) {
      PendingLoop l;
      l.rod = r;
      l.joint = -1;
      l.lca = lcas[r];
      l.path = paths[r];
      for (int k = 0; k < rowsOf(rods[r].kind); ++k) {
        if (dof_of[first_row[r] + k] < 0) continue;  // redundant, or so it must prove
        const int b = dof_body[dof_of[first_row[r] + k]];
        if (l.joint < 0) l.joint = b;
        if (std::find(g.bodies.begin(), g.bodies.end(), b) == g.bodies.end()) g.bodies.push_back(b);
      }
      loops.push_back(std::move(l));
    }
    std::sort(g.bodies.begin(), g.bodies.end());
    // Closed form: one rod, one revolute or prismatic joint, one-coordinate
    // joints on the loop (the closed form's rates assume them).
    const PendingLoop& l = loops[g.first];
    const JointType t = model.joint_type[l.joint];
    g.analytic = method == ClosureMethod::Auto && g.n == 1 &&
                 rods[l.rod].kind == ConstraintKind::Distance && (isRevolute(t) || isPrismatic(t));
    for (int b : l.path) g.analytic = g.analytic && nvOf(model.joint_type[b]) == 1;
    groups.push_back(std::move(g));
  }
}

}  // namespace modyn::detail
