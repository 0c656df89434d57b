// Forces in the loop-closing elements. With multipliers F along the
// constraints' directions dir (constraint_rows.hpp: +F dir on end a, -F dir on
// end b), the tree's equations of motion are M a + h = tau_joint + K^T F, K
// the constraint rows dir . (J_a - J_b) over the tree rates. RNEA over the
// tree gives the left side (with the joints' own springs and friction moved
// to it), and the dependent joints are passive (tau_joint = 0 there), so the
// dependent columns give K_dep^T F = tau_tree,dep: one square solve (over
// the kept constraints; a redundant one transmits 0). -F is
// what each constraint transmits to end b: a rod's tension (dir = (p_a -
// p_b) / L), a cut's force components (lin = the world axes) and a rigid
// cut's moment components (ang = the world axes).
#include <string>
#include "closure/loop_closure.hpp"
#include "modyn/algorithms/dynamics.hpp"

#include "modyn/errors.hpp"

namespace modyn {

namespace {

const VectorX& rodForcesFromTree(const Model& model, Data& data) {
  // Poses from the placements RNEA left in data.liMi.
  data.oMi[0] = Transform::Identity();
  for (int i = 1; i < model.nbodies; ++i) data.oMi[i] = data.oMi[model.parent[i]] * data.liMi[i];
  detail::loopConstraintRows(model, data);
  detail::forEachDependentColumn(
      model, [&](Eigen::Index j, int v) { data.tau_dep(j) = data.tau_tree(v); });
  data.lu_loops.compute(data.K_dep.transpose());
  data.force_dep = data.lu_loops.solve(data.tau_dep);
  // A redundant constraint carries nothing: the split between it and the
  // kept ones is statically indeterminate, this is the choice.
  data.constraint_force.setZero();
  detail::forEachKeptRow(model, [&](Eigen::Index i, Eigen::Index row) {
    data.constraint_force(row) = -data.force_dep(i);
  });
  for (size_t k = 0; k < model.loops.size(); ++k) {
    const LoopClosure& l = model.loops[k];
    data.rod_force(static_cast<Eigen::Index>(k)) =
        l.kind == ConstraintKind::Distance ? data.constraint_force(l.row)
                                           : data.constraint_force.segment<3>(l.row).norm();
  }
  return data.rod_force;
}

void needLoops(const Model& model, const char* who) {
  if (model.loops.empty())
    throw ArgumentError(std::string(who) + ": model '" + model.name +
                        "' has no connecting rod or cut joint");
}

}  // namespace

const VectorX& constraintForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                                ConstVectorRef a) {
  needLoops(model, "constraintForces");
  rnea(model, data, q, v, a);
  rodForcesFromTree(model, data);
  return data.constraint_force;
}

const VectorX& constraintForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                                ConstVectorRef a, const BodyForces& fext) {
  needLoops(model, "constraintForces");
  rnea(model, data, q, v, a, fext);
  rodForcesFromTree(model, data);
  return data.constraint_force;
}

const VectorX& rodForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                         ConstVectorRef a) {
  needLoops(model, "rodForces");
  rnea(model, data, q, v, a);
  return rodForcesFromTree(model, data);
}

const VectorX& rodForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                         ConstVectorRef a, const BodyForces& fext) {
  needLoops(model, "rodForces");
  rnea(model, data, q, v, a, fext);
  return rodForcesFromTree(model, data);
}

}  // namespace modyn
