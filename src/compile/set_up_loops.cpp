// Model::loops and Model::closure_groups from the loop analysis, then, at the
// assembly configuration (every joint at its Joint::setAssembly value, else
// its neutral one): the length of rods given without one, the closure of each
// group in order (analytic: the root nearest the dependent joint's assembly
// value, which the algorithms then keep; numeric: Newton from the dependent
// joints' assembly values), a warning for each group closed at or near a
// singular configuration (its branches meet there, so the branch is a matter
// of rounding), and the closed configuration and its G, the numeric
// closure's first reference.
#include <algorithm>
#include <cmath>
#include <string>

#include "closure/constraint_rows.hpp"
#include "closure/loop_closure.hpp"
#include "closure/numeric_closure.hpp"
#include "compile/model_joints.hpp"
#include "joint/joint_configuration.hpp"
#include "modyn/compile/data.hpp"
#include "modyn/errors.hpp"
#include "phases.hpp"

namespace modyn::detail {

namespace {

// Newton steps allowed at the assembly, where the start may be far from closure.
constexpr int kAssemblyIterations = 200;
// Closer than this (rad or m) the two roots of a closed-form loop, or below
// this the pivot ratio of a numeric group's Jacobian: a warning.
constexpr double kNearSingular = 1e-3;

// "(at the initial configuration, all joints at 0)" or the joints given.
std::string whereAssembled(const Model& model, const std::vector<PendingAssembly>& assembly) {
  if (assembly.empty()) return " (at the initial configuration, all joints at 0)";
  std::string s;
  for (const PendingAssembly& a : assembly)
    s += (s.empty() ? "'" : ", '") + model.joint_names[a.body] + "' " + threeDigits(a.value);
  return " (at the assembly configuration: " + s + ", the other joints at 0)";
}

// "; the model has N dependent coordinate(s) (...) but M loop constraint(s) (...)".
std::string countsNote(const Model& model) {
  std::string joints;
  for (const ClosureGroup& h : model.closure_groups)
    for (int b : h.bodies) joints += (joints.empty() ? "'" : ", '") + model.joint_names[b] + "'";
  return constraintCounts(model.closure_dofs, joints, model.closure_rows) +
         "; a constraint left without a dependent coordinate must be redundant (the loop's "
         "motion cannot violate it, as out of a planar loop's plane)";
}

const char* advice =
    "; give an assembly configuration (Joint::setAssembly, `assembly:` on a joint in YAML) "
    "away from it, with the dependent joints near the branch meant";

// The root nearest the dependent joint's assembly value; warns when the
// other root is within kNearSingular of it.
void chooseBranch(Model& model, Data& data, LoopClosure& l, const std::string& where) {
  double other = 0.0;
  double root = 0.0;
  try {
    root = solveLoopJoint(model, data, l, 1, &other);
  } catch (const ClosureError& e) {
    throw ClosureError(std::string(e.what()) + where, ElementKind::Rod, l.rod);
  }
  const bool revolute = isAngular(model.joint_type[l.joint]);
  const auto distance = [&](double x, double y) {
    return std::abs(revolute ? std::remainder(x - y, 2.0 * M_PI) : x - y);
  };
  const double guess = data.q_tree(model.idx_q[l.joint]);
  l.branch = distance(root, guess) <= distance(other, guess) ? 1 : -1;
  const double gap = distance(root, other);
  if (gap < kNearSingular)
    model.warnings.push_back("loop closed by connecting rod '" + l.rod + "' (dependent joint '" +
                             model.joint_names[l.joint] + "') is at or near a singular " +
                             "configuration where it is closed" + where +
                             ": its two branches meet there (the other root is " +
                             threeDigits(gap) + (revolute ? " rad" : " m") + " away)" + advice);
  setLoopJoint(model, data, l, l.branch > 0 ? root : other);
}

}  // namespace

void setUpLoops(Model& model, const std::vector<PendingRod>& rods,
                const std::vector<PendingLoop>& loops, const std::vector<PendingGroup>& groups,
                const std::vector<PendingAssembly>& assembly) {
  model.loops.clear();
  model.closure_groups.clear();
  model.closure_rows = 0;
  model.closure_dofs = 0;
  model.loop_of.assign(model.nbodies, -1);
  model.group_of.assign(model.nbodies, -1);
  std::vector<int> loop_of_rod(rods.size(), -1);
  for (const PendingGroup& pg : groups) {
    const int gi = static_cast<int>(model.closure_groups.size());
    ClosureGroup g;
    g.analytic = pg.analytic;
    g.first_loop = static_cast<int>(model.loops.size());
    g.nloops = pg.n;
    g.row = model.closure_rows;
    g.dep_row = model.closure_dofs;
    g.bodies = pg.bodies;
    for (int b : g.bodies) {
      g.offset.push_back(g.ndofs);
      g.ndofs += model.nv_joint[b];
      model.group_of[b] = gi;
    }
    model.closure_dofs += g.ndofs;
    for (int k = pg.first; k < pg.first + pg.n; ++k) {
      const PendingLoop& p = loops[k];
      const PendingRod& r = rods[p.rod];
      LoopClosure l;
      l.rod = r.name.empty() ? r.what : r.name;
      l.kind = r.kind;
      l.rows = rowsOf(r.kind);
      l.row = model.closure_rows;
      model.closure_rows += l.rows;
      l.body_a = r.body_a;
      l.body_b = r.body_b;
      l.point_a = r.point_a;
      l.point_b = r.point_b;
      l.rot_a = r.rot_a;
      l.rot_b = r.rot_b;
      l.length = r.length;
      l.mass = r.mass;
      l.node_a = r.node_a;
      l.node_b = r.node_b;
      loop_of_rod[static_cast<size_t>(p.rod)] = static_cast<int>(model.loops.size());
      if (r.mass > 0.0) {  // the ends' thirds, as point masses on the end bodies
        model.inertia[r.body_a] =
            model.inertia[r.body_a] + Inertia(r.mass / 6.0, r.point_a, Matrix3::Zero());
        model.inertia[r.body_b] =
            model.inertia[r.body_b] + Inertia(r.mass / 6.0, r.point_b, Matrix3::Zero());
      }
      l.group = gi;
      l.joint = p.joint;
      l.lca = p.lca;
      l.path = p.path;
      // Below the lca the two ends' paths are disjoint: a path body is on end
      // a's side when it supports body_a.
      for (int b : l.path) {
        int side = -1;
        for (int s = r.body_a; s > 0; s = model.parent[s])
          if (s == b) side = 1;
        l.path_side.push_back(side);
        if (b == p.joint) l.joint_side = side;
      }
      if (g.analytic) model.loop_of[p.joint] = static_cast<int>(model.loops.size());
      model.loops.push_back(std::move(l));
    }
    g.rows = model.closure_rows - g.row;
    // Every row kept until the assembly shows which are redundant.
    for (int r = 0; r < g.ndofs; ++r) g.keep.push_back(r);
    g.keep_pos.assign(static_cast<size_t>(g.rows), -1);
    for (int r = 0; r < g.ndofs; ++r) g.keep_pos[static_cast<size_t>(r)] = r;
    model.closure_groups.push_back(std::move(g));
  }
  // A rod's length parameter was recorded with the rod's index.
  for (ComponentParameter& cp : model.component_parameters)
    if (cp.kind == ComponentParameterKind::Length)
      cp.loop = loop_of_rod[static_cast<size_t>(cp.loop)];
  for (MassComponent& mc : model.mass_components)
    if (mc.loop >= 0) mc.loop = loop_of_rod[static_cast<size_t>(mc.loop)];
  if (model.loops.empty()) return;
  for (size_t gi = 0; gi < model.closure_groups.size(); ++gi) {
    ClosureGroup& g = model.closure_groups[gi];
    for (int k = g.first_loop; k < g.first_loop + g.nloops; ++k)
      for (int b : model.loops[k].path) {
        const int h = model.group_of[b];
        if (h >= 0 && h != static_cast<int>(gi) &&
            std::find(g.needs.begin(), g.needs.end(), h) == g.needs.end())
          g.needs.push_back(h);
      }
  }

  // The assembly configuration before closing: every joint at its assembly
  // value, else neutral (the dependent joints' values are the guesses).
  model.assembly_q_tree = VectorX::Zero(model.nq_tree);
  for (int i = 1; i < model.nbodies; ++i)
    joint::neutral(model.joint_type[i], model.assembly_q_tree.data() + model.idx_q[i]);
  for (const PendingAssembly& a : assembly) model.assembly_q_tree(model.idx_q[a.body]) = a.value;
  for (const JointCoupling& c : model.couplings)
    model.assembly_q_tree(c.q) = c.ratio * model.assembly_q_tree(c.q_master) + c.offset;
  const std::string where = whereAssembled(model, assembly);
  model.assembly_G = MatrixX::Zero(model.nv_tree, model.nv);
  model.assembly_G.topRows(model.nv).setIdentity();
  for (const JointCoupling& c : model.couplings) model.assembly_G(c.v, c.v_master) = c.ratio;

  Data data(model);
  data.q_tree = model.assembly_q_tree;
  for (int i = 1; i < model.nbodies; ++i)
    jointPlacement(model, i, data.q_tree.data() + model.idx_q[i], data.liMi[i]);
  for (LoopClosure& l : model.loops) {
    if (l.kind != ConstraintKind::Distance || l.length > 0.0) continue;
    l.length = loopEndDistance(model, data, l);
    if (!(l.length > 0.0))
      throw ModelError("connecting rod '" + l.rod + "': its ends coincide" + where +
                           ", so its length cannot be taken from there; give the length",
                       ElementKind::Rod, l.rod);
  }
  for (ClosureGroup& g : model.closure_groups)
    for (int k = g.first_loop; k < g.first_loop + g.nloops; ++k)
      g.scale = std::max(g.scale, model.loops[k].length);
  if (data.closure.q_ref.size() > 0) closurePredictorStep(model, data);  // zero: q is q_ref
  for (size_t gi = 0; gi < model.closure_groups.size(); ++gi) {
    const ClosureGroup& g = model.closure_groups[gi];
    if (g.analytic) {
      chooseBranch(model, data, model.loops[g.first_loop], where);
      continue;
    }
    // More constraints than unknowns: the independent ones at the start,
    // then again at the solution (where the algorithms will use them).
    const bool redundant = g.rows > g.ndofs;
    if (redundant) chooseKeptRows(model, data, static_cast<int>(gi));
    ClosureOutcome r = solveNumericGroup(model, data, static_cast<int>(gi), kAssemblyIterations);
    if (redundant && r.status == ClosureStatus::Ok) {
      const int rank = chooseKeptRows(model, data, static_cast<int>(gi));
      if (rank > g.ndofs) {
        const LoopClosure& first = model.loops[g.first_loop];
        const bool several = g.nloops > 1;
        throw ModelError(describeElement(first) + ": the " + describeGroup(model, g) +
                             (several ? " constrain" : " constrains") + " the driven joints: " +
                             std::to_string(rank) + " of " + (several ? "their" : "its") +
                             " constraints are independent, for " + std::to_string(g.ndofs) +
                             " dependent coordinate(s)" + countsNote(model) + where,
                         elementKind(first), first.rod);
      }
      data.closure.q_ref = data.q_tree;  // the closed start
      r = solveNumericGroup(model, data, static_cast<int>(gi), kAssemblyIterations);
    }
    if (r.status != ClosureStatus::Ok) {
      // Newton stopped short: about the element farthest from closing there.
      const LoopClosure* worst = nullptr;
      double worst_miss = -1.0, worst_point = 0.0, worst_turn = 0.0;
      const bool missed =
          r.status == ClosureStatus::NoConvergence || r.status == ClosureStatus::Inconsistent;
      for (int k = 0; missed && k < g.nloops; ++k) {
        const LoopClosure& l = model.loops[g.first_loop + k];
        // Point rows in m, orientation rows in rad: ranked by their sum.
        const int npoint = std::min(l.rows, 3);
        const double point = data.closure.phi.segment(l.row - g.row, npoint).norm();
        const double turn =
            data.closure.phi.segment(l.row - g.row + npoint, l.rows - npoint).norm();
        if (std::isfinite(point + turn) && point + turn > worst_miss) {
          worst = &l;
          worst_miss = point + turn;
          worst_point = point;
          worst_turn = turn;
        }
      }
      std::string stopped;
      if (worst != nullptr) {
        const std::string which =
            g.nloops > 1 ? describeElement(*worst) + " is the farthest from closing: its "
                         : std::string("its ");
        if (worst->kind == ConstraintKind::Distance) {
          const double apart = std::sqrt(
              std::max(0.0, worst->length * worst->length +
                                2.0 * worst->length * data.closure.phi(worst->row - g.row)));
          stopped = "; where it stopped, " + which + "ends are " + threeDigits(apart) +
                    " m apart, its length " + threeDigits(worst->length) + " m";
        } else {
          stopped = "; where it stopped, " + which + "two frames' origins are " +
                    threeDigits(worst_point) + " m apart" +
                    (worst->rows > 3 ? " and their axes " + threeDigits(worst_turn) + " rad off"
                                     : std::string());
        }
      }
      if (missed && g.rows > g.ndofs) stopped += countsNote(model);
      try {
        throwClosureFailure(model, r);
      } catch (const ClosureError& e) {
        throw ClosureError(std::string(e.what()) + stopped + where,
                           worst != nullptr ? elementKind(*worst) : e.kind(),
                           worst != nullptr ? worst->rod : e.component());
      }
    }
    const auto U = data.closure.lu[gi].matrixLU().diagonal().cwiseAbs();
    const double ratio = U.minCoeff() / U.maxCoeff();
    if (ratio < kNearSingular) {
      model.warnings.push_back("the " + describeGroup(model, g) +
                               " are at or near a singular configuration where they are closed" +
                               where + " (pivot ratio of their Jacobian " + threeDigits(ratio) +
                               "): branches meet there" + advice);
    }
  }
  // The closed assembly and its G: solved again as the algorithms will, from
  // the closed configuration; each numeric group's branch is the sign of its
  // Jacobian's determinant there.
  if (data.closure.q_ref.size() > 0) data.closure.q_ref = data.q_tree;
  solveLoopPositions(model, data);
  model.assembly_q_tree = data.q_tree;
  model.assembly_G = data.G_tree;
  for (size_t gi = 0; gi < model.closure_groups.size(); ++gi)
    if (!model.closure_groups[gi].analytic)
      model.closure_groups[gi].det_sign = data.closure.lu[gi].determinant() > 0.0 ? 1 : -1;
}

}  // namespace modyn::detail
