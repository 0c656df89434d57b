#pragma once
// Singularity analysis of one frame of a compiled Model: the singular values
// of its task Jacobian, manipulability, condition number and the directions
// lost at a singularity; for models with closed loops also the direct
// kinematic (type II) singularities of the constraint Jacobian.
//
// Serial (type I, inverse kinematic): the frame loses a direction of motion.
// The task Jacobian J (rows of the world-aligned frame Jacobian chosen by
// TaskSpace, angular rows times length_scale; columns: the independent
// coordinates that move the frame, with loops folded in through G) is taken
// in an orthonormal basis B of the task directions the frame moves in at all
// (fixed at construction from a few configurations): the singular values of
// B^T J are those of J, and when B^T J is square, det(B^T J) gives the
// serial distance a sign that changes across a singularity.
// Parallel (type II, direct kinematic): with the independent joints locked the
// loops still move, i.e. the constraint rows over the dependent coordinates
// (Data::K_dep) lose rank. The parallel distance is sigma_min / sigma_max of
// K_dep with its rows normalised (rod rows in m and angle rows in rad compare),
// signed by its determinant. There G (and so J) is meaningless: at a type II
// singularity the serial measures are not computed (count 0, singular values
// 0, manipulability 0, condition +inf, serial distance 0).
#include <limits>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "modyn/compile/data.hpp"

namespace modyn {

enum class TaskSpace { Full, Position, Orientation };  // rows of the world-aligned frame Jacobian
// None; Serial (type I); Parallel (type II). A configuration singular in
// both ways (a combined, "type III" singularity) is reported as Parallel: at
// a type II singularity the serial measures, taken through G, are undefined.
enum class SingularityType { None, Serial, Parallel };
const char* toString(TaskSpace s);        // "full", "position", "orientation"
const char* toString(SingularityType t);  // "none", "serial", "parallel"

struct SingularityOptions {
  TaskSpace space = TaskSpace::Full;
  double length_scale = 1.0;  // m: angular rows times this, so Full's measures are in m
  double tolerance = 1e-6;    // a distance under this is singular
};

// The cheap part, no allocation (for sampling a workspace).
struct SingularityMeasures {
  int count = 0;                      // r, the generic rank (0 at a type II singularity)
  Eigen::Matrix<double, 6, 1> sigma;  // first `count`: singular values, descending; rest 0
  double manipulability = 0;          // Yoshikawa: product of the r singular values
  double condition = 0;               // sigma_1 / sigma_r (+inf at a singularity)
  double serial_distance = 0;         // sigma_r / sigma_1, signed by det when square
  double parallel_distance = 1;       // signed sigma_min / sigma_max of row-normalised K_dep;
                                      // 1 without loops
  SingularityMeasures() : sigma(Eigen::Matrix<double, 6, 1>::Zero()) {}
};

struct SingularityReport : SingularityMeasures {
  SingularityType type = SingularityType::None;
  // Task directions the output cannot move in: unit left singular vectors of
  // the singular values under tolerance * sigma_1, world-aligned [v; w] in the
  // scaled task coordinates (angular part times length_scale; Position and
  // Orientation fill their three rows only). Sign arbitrary.
  std::vector<Vector6> lost_directions;
  // Serial: unit rates of the independent joints (nv, model v order) that move
  // nothing, one per lost singular value (a redundant arm's generic
  // self-motions are not listed). Parallel: unit rates of the dependent
  // coordinates (Model::closure_dofs, K_dep's column order) with the
  // independent ones locked. Sign arbitrary.
  std::vector<VectorX> null_motions;
};

// One per thread: owns its Data; the Model is shared read-only.
class SingularityAnalyzer {
 public:
  SingularityAnalyzer(const Model& model, int frame, const SingularityOptions& options = {});
  SingularityAnalyzer(const Model& model, const std::string& frame,
                      const SingularityOptions& options = {});

  // v indices of the independent joints that move the frame.
  const std::vector<int>& columns() const { return columns_; }
  int genericRank() const { return rank_; }
  // Dimension s of the task directions the frame moves in, and whether the
  // serial distance is signed (s == r == columns).
  int taskDimension() const { return static_cast<int>(basis_.cols()); }
  bool signedSerialDistance() const { return signed_; }
  const Model& model() const { return model_; }
  int frame() const { return frame_; }
  const SingularityOptions& options() const { return options_; }

  // false (nothing thrown) when the loops cannot close at q; otherwise fills
  // `out`, and data() holds the kinematics at q (data().oMf[frame] is the
  // frame's pose). Allocates nothing (when the loops close).
  bool measure(ConstVectorRef q, SingularityMeasures& out);
  // Measures, type, lost directions and null motions. Throws ClosureError
  // when the loops cannot close at q.
  SingularityReport analyze(ConstVectorRef q);
  const Data& data() const { return data_; }

 private:
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  // Kinematics, constraint rows and task Jacobian at q; false when the loops do not close.
  bool kinematicsAt(ConstVectorRef q);
  void taskJacobian();  // data_.J -> task_ (m x c)
  void serialMeasures(SingularityMeasures& out);
  void parallelMeasure(SingularityMeasures& out);

  const Model& model_;
  int frame_;
  SingularityOptions options_;
  Data data_;
  std::vector<int> columns_;
  int row0_ = 0, rows_ = 6;  // the rows of the frame Jacobian taken
  int rank_ = 0;
  bool signed_ = false;
  Small basis_;        // B (rows_ x s)
  MatrixX task_;       // J (rows_ x c)
  MatrixX reduced_;    // B^T J (s x c)
  MatrixX reduced_t_;  // (B^T J)^T (c x s), c > 6 only
  Eigen::HouseholderQR<MatrixX> qr_;
  Small small_;  // B^T J (c <= 6) or the R^T of its transpose's QR
  Eigen::JacobiSVD<Small> svd_small_;
  MatrixX k_norm_;  // row-normalised K_dep
  Eigen::JacobiSVD<MatrixX> svd_loops_;
  Eigen::PartialPivLU<MatrixX> lu_loops_;
};

// A singular configuration found by a search.
struct SingularPoint {
  VectorX q;
  SingularityType type = SingularityType::None;
  double distance = 0;   // the serial or the parallel distance there (by type)
  double parameter = 0;  // along the path (grid: its line): segment index + fraction
  int segment = 0;       // path: first configuration of the segment; grid: line number
  SingularityReport report;
};

// Along consecutive configurations: brackets where the serial distance changes
// sign (signed) or has a local minimum under tolerance (unsigned), where the
// parallel distance changes sign, and where the loops stop closing between
// two configurations (the boundary of the actuated domain: type II); each is
// refined to 1e-10 in the segment parameter (q(t) = q_a (+) t (q_b (-) q_a)).
// A configuration under tolerance is reported once. Deterministic.
std::vector<SingularPoint> findSingularitiesAlongPath(SingularityAnalyzer& analyzer,
                                                      const std::vector<VectorX>& path);
// A grid over the q entries `joints` (each of a one-coordinate joint) from
// lower to upper with counts points each (>= 2), the other entries at q0;
// every grid line (along each joint in turn) searched as a path. A grid step
// holding two sign changes of a distance sees neither: the grid must be finer
// than the singular set's features. Points in line order, each once.
std::vector<SingularPoint> findSingularitiesOnGrid(SingularityAnalyzer& analyzer, ConstVectorRef q0,
                                                   const std::vector<int>& joints,
                                                   const VectorX& lower, const VectorX& upper,
                                                   const std::vector<int>& counts);

}  // namespace modyn
