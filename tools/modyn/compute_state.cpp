#include "compute_state.hpp"

#include "modyn/errors.hpp"

#include <cmath>

#include "cli_common.hpp"
#include "modyn/algorithms/dynamics.hpp"
#include "modyn/algorithms/jacobian.hpp"
#include "modyn/algorithms/kinematics.hpp"

namespace modyn::cli {

nlohmann::ordered_json rowMajor(const MatrixX& m) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) a.push_back(m(r, c));
  return a;
}

namespace {
// JSON has no NaN or infinity: a non-finite output is reported, naming it.
void requireFinite(const MatrixX& m, const char* key) {
  if (!m.allFinite())
    throw NonFiniteResult(std::string("the result '") + key +
                          "' is not finite (are q, v and a of a size this model can handle?)");
}
void put(nlohmann::ordered_json& out, const char* key, const MatrixX& m) {
  requireFinite(m, key);
  out[key] = rowMajor(m);
}
}  // namespace

nlohmann::ordered_json computeState(const ComputeContext& ctx, Data& data, const State& state) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  // Kinematics: world_T_frame and the world-aligned frame Jacobian at its origin.
  forwardKinematics(ctx.model, data, state.q);
  const Transform& pose = updateFramePlacement(ctx.model, data, ctx.frame);
  put(out, "pose", pose.matrix());
  const Matrix6X& J = frameJacobian(ctx.model, data, ctx.frame, ReferenceFrame::WorldAligned);
  put(out, "jacobian", ctx.order.columnsFromModel(J));
  // Dynamics: inverse dynamics with the model's gravity and force elements, the
  // joint-space inertia matrix, and forward dynamics of that torque (ABA).
  const VectorX tau = rnea(ctx.model, data, state.q, state.v, state.a);
  put(out, "tau", ctx.order.vFromModel(tau).transpose());
  put(out, "mass_matrix", ctx.order.rowsAndColumnsFromModel(crba(ctx.model, data, state.q)));
  put(out, "qdd", ctx.order.vFromModel(aba(ctx.model, data, state.q, state.v, tau)).transpose());
  // Closed loops, by element name: each connecting rod's axial force in this
  // motion (tension positive), each cut joint's force on its frame_a2 end
  // (world axes), then its moments along its turn rows (0 for redundant rows).
  if (!ctx.model.loops.empty()) {
    const VectorX& F = constraintForces(ctx.model, data, state.q, state.v, state.a);
    nlohmann::ordered_json forces = nlohmann::ordered_json::object();
    for (const LoopClosure& l : ctx.model.loops) {
      const auto f = F.segment(l.row, l.rows);
      if (!f.allFinite()) throw Error("the force of '" + l.rod + "' is not finite");
      if (l.rows == 1) {
        forces[l.rod] = f(0);
      } else {
        nlohmann::ordered_json list = nlohmann::ordered_json::array();
        for (Eigen::Index i = 0; i < f.size(); ++i) list.push_back(f(i));
        forces[l.rod] = std::move(list);
      }
    }
    out["constraint_forces"] = std::move(forces);
  }
  return out;
}

}  // namespace modyn::cli
