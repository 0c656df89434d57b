#pragma once
// The regressor of dynamic identification: tau - tau_known = W(q, v, a) x,
// with x (IdentificationRegressor::names) laid out as
//   10 inertial parameters per moving body (jointTorqueRegressor's order:
//      m, m*cx, m*cy, m*cz, Ixx Ixy Ixz Iyy Iyz Izz about the body origin),
//      without the end masses of connecting rods with mass;
//   the mass of every connecting rod with mass (nominal mass > 0): a rod is
//      mass/6 at each end and 2/3 mass at its middle, so its mass is a
//      parameter of its own (jointTorqueComponentDerivative's column);
//   with friction: per independent one-coordinate joint, viscous fv (tau += fv v)
//      and Coulomb fc (tau += fc sign(v), or tanh(v / s) when smoothed);
//   with rotor inertia: per such joint ia (tau += ia a: Model::armature).
// tau_known is what the parameters do not describe (springs, loads, friction
// not identified, friction of coupled joints): rnea of the nominal model
// minus W x_nominal. Torques are over the independent coordinates (closed
// loops: the regressor folded through the loop constraints).
#include <string>
#include <vector>

#include "modyn/algorithms/regressor.hpp"

namespace modyn {

struct IdentificationLayout {
  bool friction = false;       // viscous and Coulomb per independent joint
  bool rotor_inertia = false;  // ia per independent joint
  // Coulomb friction as fc tanh(v / coulomb_smoothing) when > 0 (rad/s or
  // m/s), else fc sign(v).
  double coulomb_smoothing = 0.0;
};

class IdentificationRegressor {
 public:
  explicit IdentificationRegressor(const Model& model, const IdentificationLayout& layout = {});

  int size() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  const Model& model() const { return model_; }
  const IdentificationLayout& layout() const { return layout_; }
  int bodyParameters() const { return 10 * (model_.nbodies - 1); }
  const std::vector<int>& rods() const { return rods_; }              // Model::loops indices
  const std::vector<int>& frictionJoints() const { return joints_; }  // bodies, v order
  // First column of the rods' masses and of the friction block.
  int rodColumn() const { return bodyParameters(); }
  int frictionColumn() const { return bodyParameters() + static_cast<int>(rods_.size()); }

  // x of the model (its own friction and armature values in those columns).
  VectorX nominal() const { return nominal_; }
  // W(q, v, a): nv x size(), into `out` (resized once).
  void compute(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a, MatrixX& out);
  // tau_known(q, v, a) (nv).
  VectorX knownTorque(ConstVectorRef q, ConstVectorRef v, ConstVectorRef a);
  // A copy of the model with the parameters x: body inertias (plus the rods'
  // end masses), rod masses, Model::damping, coulomb and armature.
  Model apply(const VectorX& x) const;

 private:
  Model model_;   // the nominal model
  Model bodies_;  // the same with massless rods: jointTorqueRegressor accepts it
  Data data_;
  IdentificationLayout layout_;
  std::vector<int> rods_, rod_components_, joints_;
  std::vector<std::string> names_;
  VectorX nominal_;
  MatrixX scratch_;
};

// Parameter combinations a set of regressor rows identifies, from a QR with
// column pivoting of the stacked rows themselves (columns scaled to unit norm
// first, so the rank does not depend on units): W x = W.cols(independent) beta,
// beta = K x.
struct IdentifiableCombinations {
  std::vector<int> independent;    // columns kept, ascending
  MatrixX K;                       // rank x columns
  std::vector<std::string> names;  // "l2.m + 0.25 l3.m - ...", led by the kept column
  int rank() const { return static_cast<int>(independent.size()); }
};
IdentifiableCombinations identifiableCombinations(const MatrixX& W,
                                                  const std::vector<std::string>& names,
                                                  double tolerance = 1e-8);

}  // namespace modyn
