#pragma once
// Closed-form inverse kinematics as plug-ins.
//
// An AnalyticIk returns every solution of the joints moving one frame of a
// Model (6 for the 6R solvers, 4 for the palletizer), and the one nearest to a
// given configuration. Solvers are found through a registry of factories: each
// factory looks at the model (joint axes at q = 0; for the palletizer also its
// forward kinematics) and either builds a solver or declines, so an assembly
// that knows its own closed form registers a factory and `modyn ik` (and any
// caller of findAnalyticIk) uses it in place of the numerical solver.
//
// Shipped solvers (derived on the product of exponentials of the model's own
// joint axes, with Paden-Kahan-type subproblems; no D-H table, no datasheet):
//  - "ur":     6R arms with joints 2, 3, 4 parallel, joint 1 not parallel to
//              them, and axes 5 and 6 intersecting (Universal Robots type);
//  - "pieper": 6R arms whose axes 4, 5, 6 meet in one point (spherical wrist)
//              and whose axes 1 and 2 intersect (PUMA-type shoulder; arms
//              with an offset between axes 1 and 2, like KUKA KR, are not covered);
//  - "palletizer": closed-loop 4-axis arms whose loops keep the flange level
//              (parallelogram palletizers): the independent joints moving the
//              frame are R1 (vertical), R2, R3 (parallel, horizontal) and R5
//              (vertical), and the frame's position is a 2R function of
//              (R2, R3) turned by R1, identified from the model's forward
//              kinematics and checked at random configurations (docs/ik.md);
//  - "stewart": six prismatic legs, each on the loop of a spherical cut joint
//              to the frame's body, turning about a fixed base point with its
//              tip on its axis (Gough-Stewart platforms): leg lengths from the
//              pose, |T b_k - a_k|, with a_k, b_k read from the model.
// The 6R solvers give up to 8 solutions, the palletizer up to 4, the Stewart
// platform 1. Each
// candidate is checked by forward kinematics on the model (1e-8 m / rad; loops
// closed) before it is returned; angles are reported in (-pi, pi], moved by
// 2 pi into the joint limits when needed, and solutions outside the limits are
// dropped.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "modyn/algorithms/kinematics.hpp"

namespace modyn {

namespace ik {
// Paden-Kahan-type subproblems. Axes are unit vectors through the origin.
// 1: theta with Rot(w, theta) u = v (components normal to w; needs them non-zero).
double subproblem1(const Vector3& w, const Vector3& u, const Vector3& v);
// 2: (theta1, theta2) with Rot(w1, theta1) Rot(w2, theta2) u = v, w1 not parallel
//    to w2. Returns the number of solutions (0, 1 or 2) written to t1, t2.
int subproblem2(const Vector3& w1, const Vector3& w2, const Vector3& u, const Vector3& v,
                double t1[2], double t2[2]);
// 3: theta with |Rot(w, theta) u - d| = delta. Returns 0, 1 or 2 solutions.
int subproblem3(const Vector3& w, const Vector3& u, const Vector3& d, double delta, double t[2]);
// 4: theta with a . Rot(w, theta) b = c. Returns 0, 1 or 2 solutions.
int subproblem4(const Vector3& w, const Vector3& a, const Vector3& b, double c, double t[2]);
}  // namespace ik

class AnalyticIk {
 public:
  virtual ~AnalyticIk() = default;
  virtual const char* name() const = 0;

  const Model& model() const { return model_; }
  int frame() const { return frame_; }
  // Bodies of the unknown joints (6, or 4 for the palletizer), root first.
  const std::vector<int>& chain() const { return bodies_; }
  // Their number.
  int size() const { return static_cast<int>(bodies_.size()); }

  // All solutions (model.nq entries each; joints off the chain are 0), at most
  // 8, distinct, within the joint limits. Returns their number. On closed-loop
  // models a candidate where the loops do not close is dropped.
  int solveAll(const Transform& target, std::vector<VectorX>& solutions);
  // The solution nearest to q_near (2 pi shifts within the limits chosen to be
  // nearest too); joints off the chain keep their q_near values. False (q
  // unchanged) when there is none.
  bool solveNearest(const Transform& target, ConstVectorRef q_near, VectorX& q);

 protected:
  // Checks that the frame is moved by exactly 6 revolute joints; throws
  // ArgumentError naming `solver` otherwise. Fills the zero-configuration axes.
  AnalyticIk(const Model& model, int frame, const char* solver);
  // A solver whose unknowns are the given joints (1 to 6 one-coordinate
  // revolute or prismatic joints in q, root first; for closed-loop models the
  // independent joints that move the frame through the loops). Throws
  // ArgumentError naming `solver` otherwise. Fills the axes of those joints at
  // q = 0 (where the loops do not close there: at the assembly configuration).
  AnalyticIk(const Model& model, int frame, const char* solver, std::vector<int> bodies);
  // Candidate chain angles for the target, before checking: the first size()
  // entries of each array are used.
  virtual void candidates(const Transform& target,
                          std::vector<std::array<double, 6>>& out) const = 0;

  const Model& model_;
  int frame_;
  std::vector<int> bodies_;
  std::array<Vector3, 6> w_;  // axis directions at q = 0, world (first size())
  std::array<Vector3, 6> p_;  // a point on each axis at q = 0, world (first size())
  Transform M_;               // world_T_frame at q = 0
  Data data_;
  std::vector<std::array<double, 6>> cand_;
};

// Factories: build a solver for (model, frame) or return nullptr when the
// geometry is not theirs.
using AnalyticIkFactory = std::function<std::unique_ptr<AnalyticIk>(const Model&, int)>;
// Add a factory (tried before the built-in ones, latest first). Both functions
// are safe to call from several threads at once; a lookup sees the factories
// registered before it started. Throws ArgumentError for an empty factory.
void registerAnalyticIk(const std::string& name, AnalyticIkFactory factory);
// The first registered or built-in solver that accepts the model; nullptr if none.
std::unique_ptr<AnalyticIk> findAnalyticIk(const Model& model, int frame);

// The built-in solvers; throw ArgumentError saying which geometric condition fails.
std::unique_ptr<AnalyticIk> makeUrIk(const Model& model, int frame);
std::unique_ptr<AnalyticIk> makePieperIk(const Model& model, int frame);
std::unique_ptr<AnalyticIk> makePalletizerIk(const Model& model, int frame);
std::unique_ptr<AnalyticIk> makeStewartIk(const Model& model, int frame);

}  // namespace modyn
