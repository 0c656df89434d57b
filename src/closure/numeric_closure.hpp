#pragma once
// Loops solved together by Newton's method (ClosureGroup::analytic false): the
// group's connecting rods keep their lengths, |p_a - p_b| = L, which fixes its
// dependent joints' coordinates (any joint kind) given every joint solved
// before (see numeric_closure.cpp).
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
enum class ClosureStatus : std::uint8_t { Ok, NoConvergence, Singular, BranchChanged };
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
// The ClosureError for an outcome that is not Ok, naming the group's rods.
[[noreturn]] void throwClosureFailure(const Model& m, const ClosureOutcome& r);
// The group's dependent entries of data.gamma_tree and of a_tree = G_tree a +
// gamma_tree, given data.v_tree and the placements of the last solve.
void solveNumericGroupAccelerations(const Model& m, Data& d, int group, ConstVectorRef a,
                                    VectorX& a_tree);

}  // namespace modyn::detail
