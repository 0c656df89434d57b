#pragma once
// What the binding files of the Python module share (docs/python.md): the
// Data wrapper that remembers its model, the model generations that make a
// Data, a solver or a simulator made before a robot's re-init an error
// instead of a read past its arrays, and 4x4 matrix conversions.
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <unordered_map>

#include "modyn/compile/data.hpp"
#include "modyn/compile/model.hpp"
#include "modyn/errors.hpp"

namespace modyn::python {

namespace py = pybind11;

// How many times Python re-initialised the robot owning this model (its
// Model keeps its address across init()). Objects made for a model keep the
// generation they were made at.
inline std::uint64_t& modelGeneration(const Model& m) {
  static std::unordered_map<const Model*, std::uint64_t> generations;
  return generations[&m];
}

// A model and the generation of it an object was made for.
struct ModelStamp {
  explicit ModelStamp(const Model& m) : model(&m), generation(modelGeneration(m)) {}
  const Model* model;
  std::uint64_t generation;
  // Throws ArgumentError unless `m` is the model, at the same generation.
  void check(const Model& m, const char* what) const {
    if (model != &m)
      throw ArgumentError(std::string("the ") + what + " was made for model '" + model->name +
                          "', not for model '" + m.name + "'");
    if (generation != modelGeneration(m))
      throw ArgumentError(std::string("the ") + what + " was made for model '" + m.name +
                          "' before the robot was re-initialised; make a new one");
  }
};

// Work space of the algorithms for one model.
struct PyData {
  explicit PyData(const Model& m) : stamp(m), data(m) {}
  ModelStamp stamp;
  Data data;
};

inline Data& dataFor(const Model& m, PyData& d) {
  d.stamp.check(m, "Data");
  return d.data;
}

inline Matrix4 matrix(const Transform& T) {
  return T.matrix();
}
// A 4x4 homogeneous matrix as a Transform; anything else is an ArgumentError.
Transform transform(const Eigen::MatrixXd& T, const char* what);

// The binding files, each adding its part of the module.
void bindBuilding(py::module_& m);    // bind_building.cpp: robots from components
void bindSimulation(py::module_& m);  // bind_simulation.cpp: Simulator, controllers
void bindAnalyticIk(py::module_& m);  // bind_analytic_ik.cpp: closed-form IK
void bindBatch(py::module_& m);       // bind_batch.cpp: many states on threads

}  // namespace modyn::python
