#pragma once
// A simulated trajectory as CSV, one row per write().
#include <iosfwd>

namespace modyn {

struct Model;
class Simulator;

// Writes "t,q_<joint>...,v_<joint>...,a_<joint>...,tau_<joint>..." rows.
class TrajectoryCsv {
 public:
  TrajectoryCsv(const Model& model, std::ostream& out);
  void write(const Simulator& sim);

 private:
  std::ostream& out_;
};

}  // namespace modyn
