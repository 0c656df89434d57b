// Python bindings (pybind11): load or assemble a robot, then run the
// algorithms on numpy arrays. Names follow the C++ API (docs/python.md).
// A Data remembers the model it was made for, so that a Data passed with
// another model is a ValueError instead of out-of-range memory access.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <random>

#include "modyn/modyn.hpp"
#include "modyn/modular/model_builder.hpp"

namespace py = pybind11;
using namespace modyn;

namespace {

// Work space of the algorithms for one model.
struct PyData {
  explicit PyData(const Model& m) : model(&m), data(m) {}
  const Model* model;
  Data data;
};

Data& dataFor(const Model& m, PyData& d) {
  if (d.model != &m)
    throw ArgumentError("the Data was made for model '" + d.model->name + "', not for model '" + m.name +
                        "'; make one with modyn.Data(model)");
  return d.data;
}

int frameIndex(const Model& m, const std::string& frame) { return m.frameId(frame); }

ReferenceFrame referenceFrame(const std::string& name) {
  if (name == "world_aligned") return ReferenceFrame::WorldAligned;
  if (name == "local") return ReferenceFrame::Local;
  if (name == "world") return ReferenceFrame::World;
  throw ArgumentError("unknown reference frame '" + name + "'; expected 'world_aligned', 'local' or 'world'");
}

Matrix4 matrix(const Transform& T) { return T.matrix(); }

}  // namespace

PYBIND11_MODULE(modyn, m) {
  m.doc() = "modyn: kinematics and dynamics of serial, tree, closed-loop and modular robots";
  m.attr("__version__") = MODYN_VERSION_STRING;

  // Exceptions: modyn.Error and its kinds; bad arguments are also ValueErrors.
  static py::exception<Error> error(m, "Error");
  static py::exception<ParseError> parse_error(m, "ParseError", error.ptr());
  static py::exception<ModelError> model_error(m, "ModelError", error.ptr());
  static py::exception<ClosureError> closure_error(m, "ClosureError", error.ptr());
  static py::object argument_error = [&] {
    py::object t = py::reinterpret_steal<py::object>(PyErr_NewException(
        "modyn.ArgumentError", py::make_tuple(error, py::handle(PyExc_ValueError)).ptr(), nullptr));
    m.attr("ArgumentError") = t;
    return t;
  }();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParseError& e) {
      parse_error(e.what());
    } catch (const ModelError& e) {
      model_error(e.what());
    } catch (const ClosureError& e) {
      closure_error(e.what());
    } catch (const ArgumentError& e) {
      PyErr_SetString(argument_error.ptr(), e.what());
    } catch (const Error& e) {
      error(e.what());
    }
  });

  py::class_<Model>(m, "Model", "A compiled robot model (read-only here)")
      .def_property_readonly("name", [](const Model& x) { return x.name; })
      .def_property_readonly("nq", [](const Model& x) { return x.nq; }, "size of q (independent coordinates)")
      .def_property_readonly("nv", [](const Model& x) { return x.nv; }, "size of v (degrees of freedom)")
      .def_property_readonly("joint_names", &Model::jointNamesInOrder, "independent joints, in q order")
      .def_property_readonly("frame_names",
                             [](const Model& x) {
                               std::vector<std::string> n;
                               for (const Frame& f : x.frames) n.push_back(f.name);
                               return n;
                             })
      .def_property_readonly("gravity", [](const Model& x) { return Vector3(x.gravity); })
      .def_property_readonly("total_mass", &Model::totalMass)
      .def_property_readonly("warnings", [](const Model& x) { return x.warnings; })
      .def_property_readonly("loop_count", [](const Model& x) { return static_cast<int>(x.loops.size()); })
      .def("frame_id", &frameIndex, py::arg("name"))
      .def("__repr__", [](const Model& x) {
        return "<modyn.Model '" + x.name + "': nq " + std::to_string(x.nq) + ", nv " + std::to_string(x.nv) + ">";
      });

  py::class_<Manipulator>(m, "Robot", "A robot description and its compiled model")
      .def_property_readonly("model", &Manipulator::model, py::return_value_policy::reference_internal);

  py::class_<PyData>(m, "Data", "Work space of the algorithms for one model")
      .def(py::init<const Model&>(), py::arg("model"), py::keep_alive<1, 2>());

  m.def(
      "load",
      [](const std::string& path, bool floating_base, bool strict_inertia) {
        return loadModel(path, LoadOptions{.strict_inertia = strict_inertia, .floating_base = floating_base});
      },
      py::arg("path"), py::arg("floating_base") = false, py::arg("strict_inertia") = false,
      "Load a URDF (.urdf) or modyn YAML (.yaml) model");
  m.def(
      "assemble",
      [](const std::string& catalogue, const std::string& assembly) {
        return modular::assemble(modular::loadCatalogue(catalogue), modular::loadAssembly(assembly));
      },
      py::arg("catalogue"), py::arg("assembly"), "Generate a modular robot from a catalogue and an AIM assembly file");
  m.def("to_urdf", &toUrdf, py::arg("model"), "The model as URDF text");

  m.def("neutral_configuration", &neutralConfiguration, py::arg("model"));
  m.def(
      "random_configuration",
      [](const Model& model, unsigned long long seed) {
        std::mt19937_64 rng(seed);
        return randomConfiguration(model, rng);
      },
      py::arg("model"), py::arg("seed") = 0);

  // Kinematics.
  m.def(
      "frame_placement",
      [](const Model& model, PyData& d, const VectorX& q, const std::string& frame) {
        return matrix(framePlacement(model, dataFor(model, d), q, frameIndex(model, frame)));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"), "world_T_frame as a 4x4 matrix");
  m.def(
      "frame_placements",
      [](const Model& model, PyData& d, const VectorX& q) {
        Data& data = dataFor(model, d);
        forwardKinematics(model, data, q);
        updateFramePlacements(model, data);
        py::dict out;
        for (size_t f = 0; f < model.frames.size(); ++f) out[py::str(model.frames[f].name)] = matrix(data.oMf[f]);
        return out;
      },
      py::arg("model"), py::arg("data"), py::arg("q"), "every frame's world_T_frame, by name");
  m.def(
      "frame_jacobian",
      [](const Model& model, PyData& d, const VectorX& q, const std::string& frame, const std::string& reference) {
        return MatrixX(computeFrameJacobian(model, dataFor(model, d), q, frameIndex(model, frame),
                                            referenceFrame(reference)));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"), py::arg("reference") = "world_aligned",
      "6 x nv Jacobian [v; w] of the frame's origin: 'world_aligned' (default), 'local' or 'world'");

  // Dynamics.
  m.def(
      "rnea",
      [](const Model& model, PyData& d, const VectorX& q, const VectorX& v, const VectorX& a) {
        return VectorX(rnea(model, dataFor(model, d), q, v, a));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), "inverse dynamics tau");
  m.def(
      "crba",
      [](const Model& model, PyData& d, const VectorX& q) { return MatrixX(crba(model, dataFor(model, d), q)); },
      py::arg("model"), py::arg("data"), py::arg("q"), "joint-space inertia matrix M(q)");
  m.def(
      "aba",
      [](const Model& model, PyData& d, const VectorX& q, const VectorX& v, const VectorX& tau) {
        return VectorX(aba(model, dataFor(model, d), q, v, tau));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("tau"), "forward dynamics qdd");
  m.def(
      "gravity_torques",
      [](const Model& model, PyData& d, const VectorX& q) {
        return VectorX(computeGeneralizedGravity(model, dataFor(model, d), q));
      },
      py::arg("model"), py::arg("data"), py::arg("q"));
  m.def(
      "nonlinear_effects",
      [](const Model& model, PyData& d, const VectorX& q, const VectorX& v) {
        return VectorX(nonLinearEffects(model, dataFor(model, d), q, v));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), "C(q, v) v + g(q) (and the drives' terms)");
  m.def(
      "kinetic_energy",
      [](const Model& model, PyData& d, const VectorX& q, const VectorX& v) {
        return kineticEnergy(model, dataFor(model, d), q, v);
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"));
  m.def(
      "potential_energy",
      [](const Model& model, PyData& d, const VectorX& q) { return potentialEnergy(model, dataFor(model, d), q); },
      py::arg("model"), py::arg("data"), py::arg("q"));
  m.def(
      "joint_torque_regressor",
      [](const Model& model, PyData& d, const VectorX& q, const VectorX& v, const VectorX& a) {
        return MatrixX(jointTorqueRegressor(model, dataFor(model, d), q, v, a));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), "Y with tau = Y pi");
  m.def("inertial_parameters", &inertialParameters, py::arg("model"), "pi: 10 per body");
}
