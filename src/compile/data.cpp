#include "modyn/compile/data.hpp"

namespace modyn {

Data::Data(const Model& model)
    : liMi(model.nbodies),
      oMi(model.nbodies),
      v(model.nbodies),
      a(model.nbodies),
      oMf(model.frames.size()),
      J(Matrix6X::Zero(6, model.nv)) {}

}  // namespace modyn
