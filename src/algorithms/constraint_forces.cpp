// Forces in the connecting rods. With the rods' forces F along n = (p_a -
// p_b) / L (compression positive: +F n on end a, -F n on end b), the tree's
// equations of motion are M a + h = tau_joint + K^T F, K the rods' constraint
// rows e . (J_a - J_b) / L over the tree rates. RNEA over the tree gives the
// left side (with the joints' own springs and friction moved to it), and the
// dependent joints are passive (tau_joint = 0 there), so the dependent
// columns give K_dep^T F = tau_tree,dep: one square solve.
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
  data.rod_force = data.lu_loops.solve(data.tau_dep);
  data.rod_force *= -1.0;  // tension positive
  return data.rod_force;
}

void needLoops(const Model& model) {
  if (model.loops.empty())
    throw ArgumentError("rodForces: model '" + model.name + "' has no connecting rod");
}

}  // namespace

const VectorX& rodForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                         ConstVectorRef a) {
  needLoops(model);
  rnea(model, data, q, v, a);
  return rodForcesFromTree(model, data);
}

const VectorX& rodForces(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                         ConstVectorRef a, const BodyForces& fext) {
  needLoops(model);
  rnea(model, data, q, v, a, fext);
  return rodForcesFromTree(model, data);
}

}  // namespace modyn
