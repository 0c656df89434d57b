// The 4-axis palletizer of models/palletizer.yaml, built in C++
// (examples/palletizer.hpp): move its shoulder and elbow, print how the two
// parallelogram loops solve the dependent joints, that the flange stays level,
// and the torques holding a pose against gravity.
#include <cmath>
#include <cstdio>

#include "palletizer.hpp"

int main() {
  using namespace modyn;
  const auto robot = examples::buildPalletizer();
  const Model& m = robot->model();
  Data d(m);
  std::printf("palletizer: %d independent joints (", m.nq);
  for (const std::string& n : m.jointNamesInOrder()) std::printf(" %s", n.c_str());
  std::printf(" ), %zu loops solved in order:", m.loops.size());
  for (const LoopClosure& l : m.loops) std::printf(" %s -> %s", l.rod.c_str(), m.joint_names[l.joint].c_str());
  std::printf("\n\n   R2     R3  |   R6      R4   | flange x     z   | flange tilt\n");
  const int flange = m.frameId("flange");
  double worst_tilt = 0.0;
  for (int k = 0; k <= 8; ++k) {
    const double s = -0.5 + k / 8.0;
    VectorX q(4);
    q << 0.3, s, -0.8 * s, 0.0;  // R1, R2, R3, R5
    const Transform& T = framePlacement(m, d, q, flange);
    const double tilt = (T.R.col(2) - Vector3::UnitZ()).norm();
    worst_tilt = std::max(worst_tilt, tilt);
    std::printf("%6.3f %6.3f | %6.3f %6.3f | %6.3f %6.3f | %.1e\n", q(1), q(2), d.q_tree(m.idx_q[m.jointId("R6")]),
                d.q_tree(m.idx_q[m.jointId("R4")]), T.p.x(), T.p.z(), tilt);
  }
  VectorX q(4);
  q << 0.0, 0.3, -0.2, 0.0;
  const VectorX g = computeGeneralizedGravity(m, d, q);
  std::printf("\nholding torques at R2 = 0.3, R3 = -0.2 (N m): R1 %.1f  R2 %.1f  R3 %.1f  R5 %.1f\n", g(0), g(1), g(2),
              g(3));
  // The example checks itself: the flange stays level along the motion.
  return worst_tilt < 1e-12 ? 0 : 1;
}
