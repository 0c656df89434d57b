#pragma once
// Loops solved together by Newton's method (ClosureGroup::analytic false): the
// group's loop-closing elements keep their constraints (constraint_rows.hpp),
// which fix its dependent joints' coordinates (any joint kind) given every
// joint solved before (see numeric_closure.cpp).
#include <cstdint>
#include <string>

#include "modyn/compile/data.hpp"

namespace modyn::detail {

// x with three significant digits, for messages.
std::string threeDigits(double x);
// "loop closed by connecting rod 'r' (dependent joint 'j')", for messages.
std::string describeGroup(const Model& m, const ClosureGroup& g);

// data.closure.dq = q - q_ref over the independent joints (from data.q_tree):
// the predictor's step. Once per configuration, before the groups are solved.
void closurePredictorStep(const Model& m, Data& d);

// How a numeric group's solve ended (no exception: the caller may retry).
// Inconsistent: the kept constraints closed but the redundant ones did not (residual).
enum class ClosureStatus : std::uint8_t {
  Ok,
  NoConvergence,
  Singular,
  BranchChanged,
  Inconsistent
};
struct ClosureOutcome {
  ClosureStatus status = ClosureStatus::Ok;
  int group = -1;
  double residual = 0.0;  // m
  int iterations = 0;
};
// The group's dependent entries of data.q_tree, their placements in data.liMi
// and their rows of data.G_tree, from the independent, mimic and earlier
// groups' entries; at most `max_iterations` Newton steps from the predicted
// start. A solution on the other side of a singularity from the assembly
// (ClosureGroup::det_sign) is BranchChanged.
ClosureOutcome solveNumericGroup(const Model& m, Data& d, int group, int max_iterations);
// At the assembly: the group's kept constraints (ClosureGroup::keep), the
// ndofs most independent of its rows at the group's coordinates in
// data.q_tree, over its own and the independent rates (through
// data.G_tree; column-pivoted QR of the normalised rows; all of them when
// there are no more rows than unknowns). Returns the rank of those rows:
// more than ndofs when its loops constrain the independent joints, i.e. they
// have too few dependent coordinates. Allocates (compile time).
int chooseKeptRows(Model& m, Data& d, int group);
// The ClosureError for an outcome that is not Ok, naming the group's rods.
[[noreturn]] void throwClosureFailure(const Model& m, const ClosureOutcome& r);
// The group's dependent entries of data.gamma_tree and of a_tree = G_tree a +
// gamma_tree, given data.v_tree and the placements of the last solve.
void solveNumericGroupAccelerations(const Model& m, Data& d, int group, ConstVectorRef a,
                                    VectorX& a_tree);

}  // namespace modyn::detail
