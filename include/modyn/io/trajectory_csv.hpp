#pragma once
// A simulated trajectory as CSV, one row per write().
#include <iosfwd>
#include <string>
#include <vector>

#include "modyn/math/types.hpp"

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

// A trajectory CSV read back (the viewer plays it): times and configurations.
struct TrajectorySamples {
  std::vector<double> t;
  std::vector<VectorX> q;  // model order (nq)
};
// Reads a file written by TrajectoryCsv for `model`: it needs the column t and
// every q_ column of the model; v_, a_ and tau_ columns of its joints are
// allowed and skipped. Throws ParseError ("file:line: ...") for an unknown or
// missing column, a row of the wrong length or a number that is not finite.
TrajectorySamples readTrajectoryCsv(const Model& model, const std::string& path);

}  // namespace modyn
