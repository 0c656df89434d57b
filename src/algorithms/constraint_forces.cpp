// Forces in the connecting rods. With the rods' forces F along n = (p_a -
// p_b) / L (compression positive: +F n on end a, -F n on end b), the tree's
// equations of motion are M a + h = tau_joint + K^T F, K the rods' constraint
// rows e . (J_a - J_b) / L over the tree rates. RNEA over the tree gives the
// left side (with the joints' own springs and friction moved to it), and the
// dependent joints are passive (tau_joint = 0 there), so the dependent
// columns give K_dep^T F = tau_tree,dep: one square solve.
#include "closure/loop_geometry.hpp"
#include "modyn/algorithms/dynamics.hpp"
#include "modyn/errors.hpp"

namespace modyn {

namespace {

const VectorX& rodForcesFromTree(const Model& model, Data& data) {
  // Poses from the placements RNEA left in data.liMi.
  data.oMi[0] = Transform::Identity();
  for (int i = 1; i < model.nbodies; ++i) data.oMi[i] = data.oMi[model.parent[i]] * data.liMi[i];
  for (size_t k = 0; k < model.loops.size(); ++k) {
    const LoopClosure& l = model.loops[k];
    const Vector3 pa = data.oMi[l.body_a].act(l.point_a), pb = data.oMi[l.body_b].act(l.point_b);
    const Vector3 n = (pa - pb) / l.length;
    auto row = data.K_loops.row(static_cast<Eigen::Index>(k));
    row.setZero();
    for (size_t p = 0; p < l.path.size(); ++p) {
      const int b = l.path[p];
      const bool on_a = l.path_side[p] > 0;
      for (int c = 0; c < model.nv_joint[b]; ++c) {
        const double s = n.dot(detail::pointJacobianColumn(model, data, b, c, on_a ? pa : pb));
        row(model.idx_v[b] + c) = on_a ? s : -s;
      }
    }
  }
  // The dependent columns, group by group (as many as rods).
  Eigen::Index j = 0;
  for (const ClosureGroup& g : model.closure_groups)
    for (int b : g.bodies)
      for (int c = 0; c < model.nv_joint[b]; ++c, ++j) {
        data.K_dep.col(j) = data.K_loops.col(model.idx_v[b] + c);
        data.tau_dep(j) = data.tau_tree(model.idx_v[b] + c);
      }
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
