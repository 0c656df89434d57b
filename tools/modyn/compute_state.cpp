#include "compute_state.hpp"

#include "cli_common.hpp"
#include "modyn/algorithms/dynamics.hpp"
#include "modyn/algorithms/jacobian.hpp"
#include "modyn/algorithms/kinematics.hpp"

namespace modyn::cli {

nlohmann::ordered_json rowMajor(const MatrixX& m) {
  if (!m.allFinite()) throw InputError("internal: a result is not finite");
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) a.push_back(m(r, c));
  return a;
}

nlohmann::ordered_json computeState(const ComputeContext& ctx, Data& data, const State& state) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  // Kinematics: world_T_frame and the world-aligned frame Jacobian at its origin.
  forwardKinematics(ctx.model, data, state.q);
  const Transform& pose = updateFramePlacement(ctx.model, data, ctx.frame);
  out["pose"] = rowMajor(pose.matrix());
  const Matrix6X& J = frameJacobian(ctx.model, data, ctx.frame, ReferenceFrame::WorldAligned);
  out["jacobian"] = rowMajor(ctx.order.columnsFromModel(J));
  // Dynamics: inverse dynamics with the model's gravity and force elements, the
  // joint-space inertia matrix, and forward dynamics of that torque (ABA).
  const VectorX tau = rnea(ctx.model, data, state.q, state.v, state.a);
  out["tau"] = rowMajor(ctx.order.vFromModel(tau).transpose());
  out["mass_matrix"] = rowMajor(ctx.order.rowsAndColumnsFromModel(crba(ctx.model, data, state.q)));
  out["qdd"] = rowMajor(ctx.order.vFromModel(aba(ctx.model, data, state.q, state.v, tau)).transpose());
  return out;
}

}  // namespace modyn::cli
