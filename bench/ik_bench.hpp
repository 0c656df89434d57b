#pragma once
// Shared by the IK benchmark's translation units, in plain types only (no
// Eigen in the interface), so that KDL's code stays in bench/ik_kdl.cpp.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace modyn::ikbench {

// One robot of the study: its moving chain to the tip, in modyn's joint order.
struct IkCase {
  std::string robot;                // "ur5"
  std::string urdf;                 // path
  std::string tip;                  // tip link / frame
  std::vector<std::string> joints;  // chain joints (modyn order)
  std::vector<double> lower, upper; // their limits
};

enum class KdlSolver { NrJl, LmaDefault, LmaUnit };
const char* toString(KdlSolver s);

// A KDL position IK solver with random restarts within a time budget.
class KdlIk {
 public:
  KdlIk(const IkCase& c, KdlSolver solver, double eps, std::uint64_t seed);
  ~KdlIk();
  // target: R row-major (9) then p (3). q0 and q in IkCase::joints order.
  // Returns what KDL reports (the caller checks the answer itself).
  bool solve(const std::array<double, 12>& target, const std::vector<double>& q0, double budget_us,
             std::vector<double>& q);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace modyn::ikbench
