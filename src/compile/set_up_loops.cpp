// Model::loops from the loop analysis, then, at the initial configuration
// (every joint at 0): the length of rods given without one, and the root of
// each closure equation the model starts on (the one nearest the dependent
// joint's 0), which the algorithms then keep.
#include <cmath>

#include "closure/loop_closure.hpp"
#include "compile/model_joints.hpp"
#include "joint/joint_configuration.hpp"
#include "modyn/compile/data.hpp"
#include "modyn/errors.hpp"
#include "phases.hpp"

namespace modyn::detail {

void setUpLoops(Model& model, const std::vector<PendingRod>& rods,
                const std::vector<PendingLoop>& loops) {
  model.loops.clear();
  model.loop_of.assign(model.nbodies, -1);
  for (const PendingLoop& p : loops) {
    const PendingRod& r = rods[p.rod];
    LoopClosure l;
    l.rod = r.name.empty() ? r.what : r.name;
    l.body_a = r.body_a;
    l.body_b = r.body_b;
    l.point_a = r.point_a;
    l.point_b = r.point_b;
    l.length = r.length;
    l.mass = r.mass;
    if (r.mass > 0.0) {  // the ends' thirds, as point masses on the end bodies
      model.inertia[r.body_a] =
          model.inertia[r.body_a] + Inertia(r.mass / 6.0, r.point_a, Matrix3::Zero());
      model.inertia[r.body_b] =
          model.inertia[r.body_b] + Inertia(r.mass / 6.0, r.point_b, Matrix3::Zero());
    }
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
    model.loop_of[p.joint] = static_cast<int>(model.loops.size());
    model.loops.push_back(std::move(l));
  }
  if (model.loops.empty()) return;

  Data data(model);
  data.q_tree.setZero();
  for (int i = 1; i < model.nbodies; ++i)
    joint::neutral(model.joint_type[i], data.q_tree.data() + model.idx_q[i]);
  for (int i = 1; i < model.nbodies; ++i)
    jointPlacement(model, i, data.q_tree.data() + model.idx_q[i], data.liMi[i]);
  for (LoopClosure& l : model.loops) {
    if (l.length <= 0.0) {
      l.length = loopEndDistance(model, data, l);
      if (!(l.length > 0.0))
        throw ModelError("connecting rod '" + l.rod +
                             "': its ends coincide at the initial configuration, so its length "
                             "cannot be taken from it; "
                             "give the length",
                         ElementKind::Rod, l.rod);
    }
    double other = 0.0;
    double root = 0.0;
    try {
      root = solveLoopJoint(model, data, l, 1, &other);
    } catch (const ClosureError& e) {
      throw ClosureError(std::string(e.what()) + " (at the initial configuration, all joints at 0)",
                         ElementKind::Rod, l.rod);
    }
    const bool revolute = isAngular(model.joint_type[l.joint]);
    const auto distance = [&](double x) {
      return std::abs(revolute ? std::remainder(x, 2.0 * M_PI) : x);
    };
    l.branch = distance(root) <= distance(other) ? 1 : -1;
    setLoopJoint(model, data, l, l.branch > 0 ? root : other);
  }
}

}  // namespace modyn::detail
