#include "modyn/errors.hpp"
#include "phases.hpp"

namespace modyn::detail {

void resolveCouplings(const Model& model, const std::vector<PendingCoupling>& pending,
                      std::vector<int>& follow, std::vector<double>& ratio,
                      std::vector<double>& offset);

void finalizeModel(Model& model, const std::vector<PendingCoupling>& pending,
                   const std::vector<int>& dependent) {
  model.nbodies = static_cast<int>(model.parent.size());
  std::vector<int> follow;
  std::vector<double> ratio, offset;
  resolveCouplings(model, pending, follow, ratio, offset);
  std::vector<char> solved(model.nbodies, 0);  // loop-dependent joints
  for (int b : dependent) solved[b] = 1;
  for (int b = 1; b < model.nbodies; ++b)
    if (follow[b] >= 0 && solved[follow[b]])
      throw ModelError(
          "joint '" + model.joint_names[b] + "' is coupled to joint '" +
              model.joint_names[follow[b]] +
              "', which is DEPENDENT (solved by its loop); couple it to an independent joint",
          ElementKind::Joint, model.joint_names[b]);

  // Independent joints first, in body (depth-first) order: they are q. The
  // coupled joints' entries follow them in the tree coordinates.
  model.idx_q.assign(model.nbodies, 0);
  model.idx_v.assign(model.nbodies, 0);
  int nq = 0, nv = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 1; i < model.nbodies; ++i) {
      if ((follow[i] >= 0 || solved[i]) != (pass == 1)) continue;
      model.idx_q[i] = nq;
      model.idx_v[i] = nv;
      nq += model.nq_joint[i];
      nv += model.nv_joint[i];
    }
    if (pass == 0) {
      model.nq = nq;
      model.nv = nv;
    }
  }
  model.nq_tree = nq;
  model.nv_tree = nv;
  model.couplings.clear();
  for (int i = 1; i < model.nbodies; ++i) {
    if (follow[i] < 0) continue;
    const int m = follow[i];
    model.couplings.push_back({i, m, model.idx_q[i], model.idx_v[i], model.idx_q[m], model.idx_v[m],
                               ratio[i], offset[i]});
  }

  // Parents come before their children, so one pass gives every depth.
  model.depth.assign(model.nbodies, 0);
  for (int i = 1; i < model.nbodies; ++i) model.depth[i] = model.depth[model.parent[i]] + 1;
}

}  // namespace modyn::detail
