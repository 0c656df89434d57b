// The trajectory CSV writer (see include/modyn/io/trajectory_csv.hpp).
#include "modyn/io/trajectory_csv.hpp"

#include <ostream>
#include <string>

#include "modyn/algorithms/simulation.hpp"

namespace modyn {

TrajectoryCsv::TrajectoryCsv(const Model& model, std::ostream& out) : out_(out) {
  out_ << "t";
  for (const char* prefix : {"q_", "v_", "a_", "tau_"}) {
    for (int i = 1; i < model.nbodies; ++i) {
      if (model.isCoupled(i)) continue;  // no entries of its own in q, v
      const int n = std::string(prefix) == "q_" ? model.nq_joint[i] : model.nv_joint[i];
      for (int k = 0; k < n; ++k) {
        out_ << ',' << prefix << model.joint_names[i];
        if (n > 1) out_ << '_' << k;
      }
    }
  }
  out_ << '\n';
  out_.precision(12);
}

void TrajectoryCsv::write(const Simulator& sim) {
  out_ << sim.time();
  for (const VectorX* x : {&sim.q(), &sim.v(), &sim.a(), &sim.tau()})
    for (Eigen::Index k = 0; k < x->size(); ++k) out_ << ',' << (*x)(k);
  out_ << '\n';
}

}  // namespace modyn
