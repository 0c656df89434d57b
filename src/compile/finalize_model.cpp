#include "phases.hpp"

namespace modyn::detail {

void finalizeModel(Model& model) {
  model.nbodies = static_cast<int>(model.parent.size());
  model.idx_q.assign(model.nbodies, 0);
  model.idx_v.assign(model.nbodies, 0);
  int nq = 0, nv = 0;
  for (int i = 1; i < model.nbodies; ++i) {
    model.idx_q[i] = nq;
    model.idx_v[i] = nv;
    nq += model.nq_joint[i];
    nv += model.nv_joint[i];
  }
  model.nq = nq;
  model.nv = nv;

  model.support_begin.assign(model.nbodies + 1, 0);
  model.support.clear();
  std::vector<int> chain;
  for (int i = 0; i < model.nbodies; ++i) {
    model.support_begin[i] = static_cast<int>(model.support.size());
    chain.clear();
    for (int b = i; b > 0; b = model.parent[b]) chain.push_back(b);
    model.support.insert(model.support.end(), chain.rbegin(), chain.rend());
  }
  model.support_begin[model.nbodies] = static_cast<int>(model.support.size());
}

}  // namespace modyn::detail
