#pragma once
// The order in which a states file lists joints, and the maps between it and
// the model's joint order. q entries and v entries are permuted joint by joint
// (a joint with several coordinates keeps them together and in order).
#include <string>
#include <vector>

#include "modyn/compile/model.hpp"

namespace modyn::cli {

class JointOrder {
 public:
  // The model's own order.
  explicit JointOrder(const Model& model);
  // The order of `names`, which must name every joint of the model that has
  // coordinates, each once. Throws InputError (prefixed by `source`) for
  // unknown, repeated or missing names.
  JointOrder(const Model& model, const std::vector<std::string>& names, const std::string& source);

  const std::vector<std::string>& names() const { return names_; }
  int nq() const { return static_cast<int>(q_model_.size()); }
  int nv() const { return static_cast<int>(v_model_.size()); }

  // File order -> model order.
  VectorX qToModel(const VectorX& q) const;
  VectorX vToModel(const VectorX& v) const;  // also for accelerations, torques
  // Model order -> file order.
  VectorX vFromModel(const VectorX& v) const;               // e.g. tau, qdd
  MatrixX columnsFromModel(const MatrixX& m) const;         // e.g. a Jacobian
  MatrixX rowsAndColumnsFromModel(const MatrixX& m) const;  // e.g. a mass matrix

 private:
  void addJoint(const Model& model, int body);
  std::vector<std::string> names_;
  std::vector<int> q_model_;  // model index of each q entry in file order (nq)
  std::vector<int> v_model_;  // model index of each v entry in file order (nv)
};

}  // namespace modyn::cli
