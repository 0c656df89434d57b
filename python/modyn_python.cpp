// Python bindings (pybind11): load or assemble a robot, then run the
// algorithms on numpy arrays. Names follow the C++ API (docs/python.md).
// A Data remembers the model it was made for, so that a Data passed with
// another model is a ValueError instead of out-of-range memory access.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <random>
#include <tuple>

#include <Eigen/Geometry>
#include "modyn/calibration/excitation_trajectory.hpp"
#include "modyn/calibration/filtered_differentiation.hpp"

#include "bindings.hpp"
#include "modyn/calibration/measurement_selection.hpp"
#include "modyn/calibration/simulated_experiment.hpp"
#include "modyn/design/design.hpp"
#include "modyn/design/parallel_design.hpp"
#include "modyn/ik/numerical_ik.hpp"
#include "modyn/io/viewer.hpp"
#include "modyn/modular/model_builder.hpp"
#include "modyn/modyn.hpp"

namespace py = pybind11;
using namespace modyn;
using namespace modyn::python;

namespace {

ReferenceFrame referenceFrame(const std::string& name) {
  if (name == "world_aligned") return ReferenceFrame::WorldAligned;
  if (name == "local") return ReferenceFrame::Local;
  if (name == "world") return ReferenceFrame::World;
  throw ArgumentError("unknown reference frame '" + name +
                      "'; expected 'world_aligned', 'local' or 'world'");
}

// The solver and the model it keeps a reference to.
struct PyIk {
  PyIk(const Model& m, const std::string& frame, const IkOptions& o) : stamp(m), ik(m, frame, o) {
    result.q.resize(m.nq);
  }
  ModelStamp stamp;
  NumericalIk ik;
  IkResult result;
};

// Dynamic identification: samples as rows of N x nq / N x nv matrices.
std::vector<TorqueSample> torqueSamples(const Model& m, const Eigen::MatrixXd& q,
                                        const Eigen::MatrixXd& v, const Eigen::MatrixXd& a,
                                        const Eigen::MatrixXd& tau) {
  const Eigen::Index n = q.rows();
  if (q.cols() != m.nq || v.cols() != m.nv || a.cols() != m.nv || tau.cols() != m.nv ||
      v.rows() != n || a.rows() != n || tau.rows() != n)
    throw ArgumentError("identify_dynamics: q, v, a, tau must be N x " + std::to_string(m.nq) +
                        ", N x " + std::to_string(m.nv) + " (three times) with the same N");
  std::vector<TorqueSample> s(static_cast<size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k)
    s[static_cast<size_t>(k)] = {q.row(k).transpose(), v.row(k).transpose(), a.row(k).transpose(),
                                 tau.row(k).transpose()};
  return s;
}

// Measurements from numpy rows: Q (n x nq), positions (n x 3), quaternions
// (n x 4, x y z w) or none (position only: identity rotations).
std::vector<PoseMeasurement> measurements(const Eigen::MatrixXd& Q, const Eigen::MatrixXd& P,
                                          const std::optional<Eigen::MatrixXd>& quaternions,
                                          const char* what) {
  if (P.rows() != Q.rows() || P.cols() != 3)
    throw ArgumentError(std::string(what) + ": positions must be " + std::to_string(Q.rows()) +
                        " x 3 (one row per row of Q), got " + std::to_string(P.rows()) + " x " +
                        std::to_string(P.cols()));
  if (quaternions && (quaternions->rows() != Q.rows() || quaternions->cols() != 4))
    throw ArgumentError(std::string(what) + ": quaternions must be " + std::to_string(Q.rows()) +
                        " x 4 (x, y, z, w), got " + std::to_string(quaternions->rows()) + " x " +
                        std::to_string(quaternions->cols()));
  std::vector<PoseMeasurement> out;
  out.reserve(static_cast<size_t>(Q.rows()));
  for (Eigen::Index k = 0; k < Q.rows(); ++k) {
    PoseMeasurement m{Q.row(k).transpose(), Transform::Identity(), {}};
    m.pose.p = P.row(k).transpose();
    if (quaternions) {
      const auto& qr = *quaternions;
      const Eigen::Quaterniond quat(qr(k, 3), qr(k, 0), qr(k, 1), qr(k, 2));
      if (!(std::abs(quat.norm() - 1.0) <= 1e-6))
        throw ArgumentError(std::string(what) + ": quaternion of row " + std::to_string(k) +
                            " is not of unit norm (to 1e-6)");
      m.pose.R = quat.normalized().toRotationMatrix();
    }
    out.push_back(m);
  }
  return out;
}

// Measurements as numpy arrays {prefix}q, {prefix}positions, {prefix}quaternions.
void putMeasurements(py::dict& out, const std::string& prefix,
                     const std::vector<PoseMeasurement>& ms, int nq) {
  Eigen::MatrixXd Q(static_cast<Eigen::Index>(ms.size()), nq), P(Q.rows(), 3), W(Q.rows(), 4);
  for (size_t k = 0; k < ms.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    Q.row(i) = ms[k].q.transpose();
    P.row(i) = ms[k].pose.p.transpose();
    const Eigen::Quaterniond quat(ms[k].pose.R);
    W.row(i) << quat.x(), quat.y(), quat.z(), quat.w();
  }
  out[(prefix + "q").c_str()] = Q;
  out[(prefix + "positions").c_str()] = P;
  out[(prefix + "quaternions").c_str()] = W;
}

std::vector<VectorX> rowsOf(const Eigen::MatrixXd& Q) {
  std::vector<VectorX> out;
  for (Eigen::Index k = 0; k < Q.rows(); ++k) out.emplace_back(Q.row(k).transpose());
  return out;
}

}  // namespace

namespace modyn::python {

Transform transform(const Eigen::MatrixXd& T, const char* what) {
  if (T.rows() != 4 || T.cols() != 4)
    throw ArgumentError(std::string(what) + " must be a 4x4 homogeneous matrix, got " +
                        std::to_string(T.rows()) + "x" + std::to_string(T.cols()));
  const Matrix3 R = T.topLeftCorner<3, 3>();
  const double err = (R * R.transpose() - Matrix3::Identity()).cwiseAbs().maxCoeff();
  const bool last_row = T(3, 0) == 0.0 && T(3, 1) == 0.0 && T(3, 2) == 0.0 && T(3, 3) == 1.0;
  if (!T.allFinite() || !(err <= 1e-9) || !(R.determinant() > 0.0) || !last_row)
    throw ArgumentError(
        std::string(what) +
        " is not a rigid transform (its rotation must be orthonormal with determinant +1 "
        "to 1e-9, its last row 0 0 0 1)");
  return Transform(R, T.topRightCorner<3, 1>());
}

}  // namespace modyn::python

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

  // Robots from components (bind_building.cpp); Robot is the type load() returns.
  bindBuilding(m);
  bindSimulation(m);
  bindAnalyticIk(m);
  bindBatch(m);

  py::class_<Model>(m, "Model", "A compiled robot model (read-only here)")
      .def_property_readonly("name", [](const Model& x) { return x.name; })
      .def_property_readonly(
          "nq", [](const Model& x) { return x.nq; }, "size of q (independent coordinates)")
      .def_property_readonly(
          "nv", [](const Model& x) { return x.nv; }, "size of v (degrees of freedom)")
      .def_property_readonly("joint_names", &Model::jointNamesInOrder,
                             "independent joints, in q order")
      .def_property_readonly("frame_names",
                             [](const Model& x) {
                               std::vector<std::string> n;
                               for (const Frame& f : x.frames) n.push_back(f.name);
                               return n;
                             })
      .def_property_readonly("gravity", [](const Model& x) { return Vector3(x.gravity); })
      .def_property_readonly("total_mass", &Model::totalMass)
      .def_property_readonly("warnings", [](const Model& x) { return x.warnings; })
      .def_property_readonly("loop_count",
                             [](const Model& x) { return static_cast<int>(x.loops.size()); })
      .def_property_readonly(
          "component_parameter_names", [](const Model& x) { return x.component_parameter_names; },
          "columns of frame_component_parameter_jacobian ('l1.x', 'r1.axis1', 'rod.length', ...)")
      .def_property_readonly(
          "mass_components",
          [](const Model& x) {
            std::vector<std::string> n;
            for (const MassComponent& c : x.mass_components) n.push_back(c.component);
            return n;
          },
          "named links and bodies (joint_torque_component_derivative)")
      .def("frame_id", &Model::frameId, py::arg("name"))
      .def("__repr__", [](const Model& x) {
        return "<modyn.Model '" + x.name + "': nq " + std::to_string(x.nq) + ", nv " +
               std::to_string(x.nv) + ">";
      });

  py::class_<PyData>(m, "Data", "Work space of the algorithms for one model")
      .def(py::init<const Model&>(), py::arg("model"), py::keep_alive<1, 2>());

  m.def(
      "load",
      [](const std::string& path, bool floating_base, bool strict_inertia) {
        // loadModel names a directory as such (src/io/load.cpp).
        return loadModel(
            path, LoadOptions{.strict_inertia = strict_inertia, .floating_base = floating_base});
      },
      py::arg("path"), py::arg("floating_base") = false, py::arg("strict_inertia") = false,
      "Load a URDF (.urdf) or modyn YAML (.yaml) model");
  m.def(
      "assemble",
      [](const std::string& catalogue, const std::string& assembly) {
        return modular::assemble(modular::loadCatalogue(catalogue),
                                 modular::loadAssembly(assembly));
      },
      py::arg("catalogue"), py::arg("assembly"),
      "Generate a modular robot from a catalogue and an AIM assembly file");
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
      [](const Model& model, PyData& d, ConstVectorRef q, const std::string& frame) {
        return matrix(framePlacement(model, dataFor(model, d), q, model.frameId(frame)));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"),
      "world_T_frame as a 4x4 matrix");
  m.def(
      "frame_placements",
      [](const Model& model, PyData& d, ConstVectorRef q) {
        Data& data = dataFor(model, d);
        forwardKinematics(model, data, q);
        updateFramePlacements(model, data);
        py::dict out;
        for (size_t f = 0; f < model.frames.size(); ++f)
          out[py::str(model.frames[f].name)] = matrix(data.oMf[f]);
        return out;
      },
      py::arg("model"), py::arg("data"), py::arg("q"), "every frame's world_T_frame, by name");
  m.def(
      "frame_jacobian",
      [](const Model& model, PyData& d, ConstVectorRef q, const std::string& frame,
         const std::string& reference) {
        return MatrixX(computeFrameJacobian(model, dataFor(model, d), q, model.frameId(frame),
                                            referenceFrame(reference)));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"),
      py::arg("reference") = "world_aligned",
      "6 x nv Jacobian [v; w] of the frame's origin: 'world_aligned' (default), 'local' or "
      "'world'");

  // Dynamics.
  m.def(
      "rnea",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v, ConstVectorRef a) {
        return VectorX(rnea(model, dataFor(model, d), q, v, a));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"),
      "inverse dynamics tau");
  m.def(
      "rod_forces",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v, ConstVectorRef a) {
        return VectorX(rodForces(model, dataFor(model, d), q, v, a));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"),
      "per element (model loops order): a connecting rod's axial force, N, tension positive; a "
      "cut joint's force magnitude");
  m.def(
      "constraint_forces",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v, ConstVectorRef a) {
        return VectorX(constraintForces(model, dataFor(model, d), q, v, a));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"),
      "per constraint: a rod's tension; a spherical cut's force on its frame_a2 end (world, 3 "
      "entries), N");
  m.def(
      "crba",
      [](const Model& model, PyData& d, ConstVectorRef q) {
        return MatrixX(crba(model, dataFor(model, d), q));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), "joint-space inertia matrix M(q)");
  m.def(
      "aba",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau) {
        return VectorX(aba(model, dataFor(model, d), q, v, tau));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("tau"),
      "forward dynamics qdd");
  m.def(
      "rnea_derivatives",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v, ConstVectorRef a) {
        Data& data = dataFor(model, d);
        computeRneaDerivatives(model, data, q, v, a);
        return std::make_tuple(MatrixX(data.dtau_dq), MatrixX(data.dtau_dv));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"),
      "(dtau_dq, dtau_dv) of inverse dynamics, nv x nv each (q along its tangent, as "
      "integrate); dtau_da is crba(q)");
  m.def(
      "aba_derivatives",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v, ConstVectorRef tau) {
        Data& data = dataFor(model, d);
        computeAbaDerivatives(model, data, q, v, tau);
        return std::make_tuple(MatrixX(data.ddq_dq), MatrixX(data.ddq_dv), MatrixX(data.ddq_dtau));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("tau"),
      "(ddq_dq, ddq_dv, ddq_dtau) of forward dynamics, nv x nv each; ddq_dtau = M^-1");
  m.def(
      "gravity_torques",
      [](const Model& model, PyData& d, ConstVectorRef q) {
        return VectorX(computeGeneralizedGravity(model, dataFor(model, d), q));
      },
      py::arg("model"), py::arg("data"), py::arg("q"));
  m.def(
      "nonlinear_effects",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v) {
        return VectorX(nonLinearEffects(model, dataFor(model, d), q, v));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"),
      "C(q, v) v + g(q) (and the drives' terms)");
  m.def(
      "kinetic_energy",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v) {
        return kineticEnergy(model, dataFor(model, d), q, v);
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"));
  m.def(
      "potential_energy",
      [](const Model& model, PyData& d, ConstVectorRef q) {
        return potentialEnergy(model, dataFor(model, d), q);
      },
      py::arg("model"), py::arg("data"), py::arg("q"));
  m.def(
      "joint_torque_regressor",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v, ConstVectorRef a) {
        return MatrixX(jointTorqueRegressor(model, dataFor(model, d), q, v, a));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"),
      "Y with tau = Y pi");
  m.def("inertial_parameters", &inertialParameters, py::arg("model"), "pi: 10 per body");
  m.def(
      "joint_torque_component_derivative",
      [](const Model& model, PyData& d, ConstVectorRef q, ConstVectorRef v, ConstVectorRef a,
         const std::string& component, const std::string& parameter) {
        static const char* names[] = {"mass", "com_x", "com_y", "com_z", "ixx",
                                      "ixy",  "ixz",   "iyy",   "iyz",   "izz"};
        for (int k = 0; k < 10; ++k)
          if (parameter == names[k])
            return VectorX(jointTorqueComponentDerivative(model, dataFor(model, d), q, v, a,
                                                          model.massComponentId(component),
                                                          static_cast<MassParameter>(k)));
        throw ArgumentError("joint_torque_component_derivative: parameter '" + parameter +
                            "' is not one of mass, com_x, com_y, com_z, ixx, ixy, ixz, iyy, "
                            "iyz, izz");
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"),
      py::arg("component"), py::arg("parameter") = "mass",
      "d tau / d (a named link's or body's own mass, centre of mass or inertia about it)");
  m.def(
      "frame_component_parameter_jacobian",
      [](const Model& model, PyData& d, ConstVectorRef q, const std::string& frame) {
        return Matrix6X(
            frameComponentParameterJacobian(model, dataFor(model, d), q, model.frameId(frame)));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("frame"),
      "6 x P pose sensitivity [v; w] (world-aligned) to the components' parameters, columns "
      "named by Model.component_parameter_names");

  // Singularity analysis (docs/user-guide.md, "Singularities").
  m.def(
      "singularity",
      [](const Model& model, const std::string& frame, ConstVectorRef q, const std::string& space,
         double length_scale, double tolerance) {
        SingularityOptions o;
        if (space == "full")
          o.space = TaskSpace::Full;
        else if (space == "position")
          o.space = TaskSpace::Position;
        else if (space == "orientation")
          o.space = TaskSpace::Orientation;
        else
          throw ArgumentError("space must be 'full', 'position' or 'orientation', not '" + space +
                              "'");
        o.length_scale = length_scale;
        o.tolerance = tolerance;
        SingularityAnalyzer an(model, frame, o);
        const SingularityReport r = an.analyze(q);
        py::dict out;
        out["type"] = std::string(toString(r.type));
        out["singular_values"] = VectorX(r.sigma.head(r.count));
        out["condition"] = r.condition;  // inf at a singularity
        out["manipulability"] = r.manipulability;
        out["serial_distance"] = r.serial_distance;
        out["parallel_distance"] = r.parallel_distance;
        out["generic_rank"] = an.genericRank();
        out["columns"] = an.columns();
        out["lost_directions"] = r.lost_directions;
        out["null_motions"] = r.null_motions;
        return out;
      },
      py::arg("model"), py::arg("frame"), py::arg("q"), py::arg("space") = "full",
      py::arg("length_scale") = 1.0, py::arg("tolerance") = 1e-6,
      "Singular values, condition number, manipulability, serial and parallel distance, type "
      "('none', 'serial', 'parallel'), lost directions and null motions of a frame at q");

  // Workspace analysis (docs/user-guide.md, "Workspaces").
  m.def(
      "workspace",
      [](const Model& model, const std::string& frame, long long samples, int resolution,
         unsigned long long seed, int threads) {
        if (samples <= 0) throw ArgumentError("workspace: samples must be positive");
        WorkspaceOptions o;
        o.samples = static_cast<std::size_t>(samples);
        o.resolution = resolution;
        o.seed = seed;
        o.threads = threads;
        WorkspaceResult r;
        {
          py::gil_scoped_release release;
          r = sampleWorkspace(model, frame, o);
        }
        py::dict out;
        out["dimension"] = r.dimension;
        out["volume"] = r.volume;
        out["area"] = r.area;
        out["uncertainty"] = r.uncertainty;
        out["measure_coarse"] = r.measure_coarse;
        out["measure_fine"] = r.measure_fine;
        out["bounding_box_min"] = r.bounding_box_min;
        out["bounding_box_max"] = r.bounding_box_max;
        out["samples"] = r.samples;
        out["reached"] = r.reached;
        out["closure_failures"] = r.closure_failures;
        out["limit_violations"] = r.limit_violations;
        out["threads"] = r.threads;
        out["seconds"] = r.seconds;
        py::dict phases;
        phases["sampling"] = r.phase_seconds.sampling;
        phases["binning"] = r.phase_seconds.binning;
        phases["expansion"] = r.phase_seconds.expansion;
        phases["manipulability"] = r.phase_seconds.manipulability;
        out["phase_seconds"] = phases;
        py::dict mstat;
        mstat["cells"] = r.manipulability.count;
        mstat["min"] = r.manipulability.min;
        mstat["max"] = r.manipulability.max;
        mstat["mean"] = r.manipulability.mean;
        mstat["median"] = r.manipulability.median;
        out["manipulability"] = mstat;
        out["warnings"] = r.warnings;
        // The reached cells' centres (k x 3) and their sample counts.
        std::vector<Vector3> centres;
        std::vector<double> counts;
        const VoxelGrid& g = r.grid;
        for (int k = 0; k < g.nz; ++k)
          for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
              if (!g.count.empty() && g.reached(i, j, k)) {
                centres.push_back(g.center(i, j, k));
                counts.push_back(g.count[g.index(i, j, k)]);
              }
        Eigen::MatrixX3d cells(static_cast<Eigen::Index>(centres.size()), 3);
        for (std::size_t c = 0; c < centres.size(); ++c)
          cells.row(static_cast<Eigen::Index>(c)) = centres[c];
        out["cells"] = cells;
        out["cell_counts"] = counts;
        out["cell_size"] = g.cell;
        return out;
      },
      py::arg("model"), py::arg("frame"), py::arg("samples") = 1000000, py::arg("resolution") = 64,
      py::arg("seed") = 1, py::arg("threads") = 0,
      "Reachable workspace of a frame's position by joint-space sampling: volume (or area), "
      "bounding box, reached cells, manipulability statistics");

  // Numerical inverse kinematics (docs/ik.md).
  py::class_<IkResult>(m, "IkResult")
      .def_readonly("success", &IkResult::success)
      .def_property_readonly("status",
                             [](const IkResult& r) { return std::string(toString(r.status)); })
      .def_readonly("q", &IkResult::q)
      .def_readonly("position_error", &IkResult::position_error)
      .def_readonly("orientation_error", &IkResult::orientation_error)
      .def_readonly("iterations", &IkResult::iterations)
      .def_readonly("restarts", &IkResult::restarts)
      .def_readonly("time_us", &IkResult::time_us)
      .def_property_readonly("message", &IkResult::message);
  py::class_<PyIk>(m, "NumericalIk",
                   "Damped least squares IK of one frame, with limits and random restarts")
      .def(py::init([](const Model& model, const std::string& frame, bool position_only,
                       double position_tolerance, double orientation_tolerance,
                       double time_budget_ms, int max_restarts, unsigned long long seed) {
             if (!(time_budget_ms > 0.0) || !std::isfinite(time_budget_ms))
               throw ArgumentError("time_budget_ms must be a positive number of milliseconds");
             if (!(position_tolerance > 0.0) || !(orientation_tolerance > 0.0))
               throw ArgumentError("the tolerances must be positive");
             IkOptions o;
             o.target = position_only ? IkTarget::Position : IkTarget::Pose;
             o.position_tolerance = position_tolerance;
             o.orientation_tolerance = orientation_tolerance;
             o.time_budget =
                 std::chrono::microseconds(static_cast<long long>(time_budget_ms * 1000.0));
             o.max_restarts = max_restarts;
             o.seed = seed;
             return std::make_unique<PyIk>(model, frame, o);
           }),
           py::arg("model"), py::arg("frame"), py::arg("position_only") = false,
           py::arg("position_tolerance") = 1e-6, py::arg("orientation_tolerance") = 1e-6,
           py::arg("time_budget_ms") = 5.0, py::arg("max_restarts") = -1, py::arg("seed") = 42,
           py::keep_alive<1, 2>())
      .def(
          "solve",
          [](PyIk& s, const Eigen::MatrixXd& target, ConstVectorRef q0) {
            s.stamp.check(*s.stamp.model, "NumericalIk");
            s.ik.solve(transform(target, "target"), q0, s.result);
            return s.result;  // a copy: the next solve reuses the solver's
          },
          py::arg("target"), py::arg("q0"),
          "an IkResult; result.q is the best configuration found");

  // Dynamic identification (include/modyn/calibration/dynamic_identification.hpp).
  py::class_<DynamicIdentificationResult>(m, "DynamicIdentificationResult")
      .def_readonly("names", &DynamicIdentificationResult::names)
      .def_readonly("nominal", &DynamicIdentificationResult::nominal)
      .def_readonly("parameters", &DynamicIdentificationResult::parameters)
      .def_property_readonly("base_names",
                             [](const DynamicIdentificationResult& r) { return r.base.names; })
      .def_property_readonly("base_K",
                             [](const DynamicIdentificationResult& r) { return r.base.K; })
      .def_property_readonly("rank",
                             [](const DynamicIdentificationResult& r) { return r.base.rank(); })
      .def_readonly("base_values", &DynamicIdentificationResult::base_values)
      .def_readonly("base_standard_deviations",
                    &DynamicIdentificationResult::base_standard_deviations)
      .def_readonly("joint_noise", &DynamicIdentificationResult::joint_noise)
      .def_readonly("condition_number", &DynamicIdentificationResult::condition_number)
      .def_readonly("structural_rank", &DynamicIdentificationResult::structural_rank)
      .def_readonly("warning", &DynamicIdentificationResult::warning)
      .def_readonly("rms_tau_before", &DynamicIdentificationResult::rms_tau_before)
      .def_readonly("rms_tau_after", &DynamicIdentificationResult::rms_tau_after)
      .def_readonly("rms_tau_least_squares", &DynamicIdentificationResult::rms_tau_least_squares)
      .def_readonly("consistent", &DynamicIdentificationResult::consistent)
      .def_readonly("iterations", &DynamicIdentificationResult::iterations)
      .def_readonly("non_physical", &DynamicIdentificationResult::non_physical);
  m.def(
      "identify_dynamics",
      [](const Model& model, const Eigen::MatrixXd& q, const Eigen::MatrixXd& v,
         const Eigen::MatrixXd& a, const Eigen::MatrixXd& tau, bool friction, bool rotor_inertia,
         double coulomb_smoothing, bool consistent, bool weighted) {
        DynamicIdentificationOptions o;
        o.layout = {friction, rotor_inertia, coulomb_smoothing};
        o.consistent = consistent;
        o.weighted = weighted;
        return identifyDynamics(model, torqueSamples(model, q, v, a, tau), o);
      },
      py::arg("model"), py::arg("q"), py::arg("v"), py::arg("a"), py::arg("tau"),
      py::arg("friction") = false, py::arg("rotor_inertia") = false,
      py::arg("coulomb_smoothing") = 0.0, py::arg("consistent") = false, py::arg("weighted") = true,
      "Base parameters (two-pass weighted LS) and the identified parameters; rows are samples");
  m.def(
      "identified_model",
      [](const Model& model, const DynamicIdentificationResult& r, bool friction,
         bool rotor_inertia, double coulomb_smoothing) {
        return identifiedModel(model, r, {friction, rotor_inertia, coulomb_smoothing});
      },
      py::arg("model"), py::arg("result"), py::arg("friction") = false,
      py::arg("rotor_inertia") = false, py::arg("coulomb_smoothing") = 0.0,
      "A copy of the model with the identified parameters (same layout flags as "
      "identify_dynamics)");
  m.def(
      "differentiate_positions",
      [](const std::vector<double>& t, const Eigen::MatrixXd& q, int half_window, int order) {
        MatrixX v, a;
        differentiatePositions(t, q, {half_window, order}, v, a);
        return py::make_tuple(v, a);
      },
      py::arg("t"), py::arg("q"), py::arg("half_window") = 10, py::arg("order") = 4,
      "(v, a) of positions q (rows: samples) by Savitzky-Golay differentiation");
  m.def(
      "excitation_trajectory",
      [](const Model& model, double base_frequency, int harmonics, int samples,
         ConstVectorRef lower, ConstVectorRef upper, ConstVectorRef velocity,
         ConstVectorRef acceleration, int restarts, int evaluations, unsigned long long seed,
         bool friction) {
        ExcitationOptions o;
        o.base_frequency = base_frequency;
        o.harmonics = harmonics;
        o.samples = samples;
        o.lower = lower;
        o.upper = upper;
        o.velocity = velocity;
        o.acceleration = acceleration;
        o.restarts = restarts;
        o.evaluations = evaluations;
        o.seed = seed;
        o.layout.friction = friction;
        const ExcitationResult r = optimizeExcitation(model, o);
        const auto n = static_cast<Eigen::Index>(r.times.size());
        MatrixX Q(n, model.nv), V(n, model.nv), A(n, model.nv);
        VectorX qi, vi, ai;
        for (Eigen::Index k = 0; k < n; ++k) {
          r.trajectory.evaluate(r.times[static_cast<size_t>(k)], qi, vi, ai);
          Q.row(k) = qi.transpose();
          V.row(k) = vi.transpose();
          A.row(k) = ai.transpose();
        }
        py::dict d;
        d["t"] = r.times;
        d["q"] = Q;
        d["v"] = V;
        d["a"] = A;
        d["condition"] = r.condition;
        d["initial_condition"] = r.initial_condition;
        d["q0"] = r.trajectory.q0;
        d["a_coefficients"] = r.trajectory.a;
        d["b_coefficients"] = r.trajectory.b;
        return d;
      },
      py::arg("model"), py::arg("base_frequency") = 0.1, py::arg("harmonics") = 5,
      py::arg("samples") = 200, py::arg("lower") = VectorX(), py::arg("upper") = VectorX(),
      py::arg("velocity") = VectorX(), py::arg("acceleration") = VectorX(), py::arg("restarts") = 5,
      py::arg("evaluations") = 2000, py::arg("seed") = 1, py::arg("friction") = false,
      "Optimised Fourier excitation: dict t, q, v, a (one period's grid), condition, "
      "initial_condition, q0, a_coefficients, b_coefficients");
  // Kinematic calibration, measurement choice and the YAML writer (docs/user-guide.md,
  // "Calibration").
  m.def("to_yaml", &toYaml, py::arg("robot"), "The robot's description as a modyn YAML model");
  m.def("save_yaml", &saveYaml, py::arg("robot"), py::arg("path"));
  py::class_<PoseErrorStatistics>(m, "PoseErrorStatistics")
      .def_readonly("count", &PoseErrorStatistics::count)
      .def_readonly("mean_position", &PoseErrorStatistics::mean_position)
      .def_readonly("rms_position", &PoseErrorStatistics::rms_position)
      .def_readonly("max_position", &PoseErrorStatistics::max_position)
      .def_readonly("mean_orientation", &PoseErrorStatistics::mean_orientation)
      .def_readonly("rms_orientation", &PoseErrorStatistics::rms_orientation)
      .def_readonly("max_orientation", &PoseErrorStatistics::max_orientation);
  py::class_<CalibrationResult>(m, "CalibrationResult")
      .def_readonly("names", &CalibrationResult::names)
      .def_readonly("values", &CalibrationResult::values)
      .def_readonly("standard_deviations", &CalibrationResult::standard_deviations)
      .def_readonly("parameters", &CalibrationResult::parameters)
      .def_readonly("rank", &CalibrationResult::rank)
      .def_readonly("condition_number", &CalibrationResult::condition_number)
      .def_readonly("unidentifiable", &CalibrationResult::unidentifiable)
      .def_readonly("unidentifiable_leading", &CalibrationResult::unidentifiable_leading)
      .def_readonly("warning", &CalibrationResult::warning)
      .def_readonly("iterations", &CalibrationResult::iterations)
      .def_readonly("converged", &CalibrationResult::converged)
      .def_readonly("before", &CalibrationResult::before)
      .def_readonly("after", &CalibrationResult::after)
      .def_readonly("validation_before", &CalibrationResult::validation_before)
      .def_readonly("validation_after", &CalibrationResult::validation_after);
  m.def(
      "calibrate_kinematics",
      [](Manipulator& robot, const std::string& frame, const Eigen::MatrixXd& Q,
         const Eigen::MatrixXd& positions, const std::optional<Eigen::MatrixXd>& quaternions,
         const std::optional<Eigen::MatrixXd>& validation_q,
         const std::optional<Eigen::MatrixXd>& validation_positions,
         const std::optional<Eigen::MatrixXd>& validation_quaternions, bool position_only,
         double length_scale, int max_iterations, const std::vector<std::string>& fixed) {
        CalibrationOptions o;
        o.position_only = position_only || !quaternions;
        o.length_scale = length_scale;
        o.max_iterations = max_iterations;
        o.fixed = fixed;
        std::vector<PoseMeasurement> validation;
        if (validation_q.has_value() != validation_positions.has_value())
          throw ArgumentError("give validation_q and validation_positions together");
        if (validation_q)
          validation = measurements(*validation_q, *validation_positions, validation_quaternions,
                                    "validation");
        if (!o.position_only && validation_q && !validation_quaternions)
          throw ArgumentError(
              "validation_quaternions are needed for a pose calibration (or position_only=True)");
        return calibrateKinematics(robot, frame, measurements(Q, positions, quaternions, "Q"),
                                   validation, o);
      },
      py::arg("robot"), py::arg("frame"), py::arg("q"), py::arg("positions"),
      py::arg("quaternions") = py::none(), py::arg("validation_q") = py::none(),
      py::arg("validation_positions") = py::none(), py::arg("validation_quaternions") = py::none(),
      py::arg("position_only") = false, py::arg("length_scale") = 0.1,
      py::arg("max_iterations") = 50, py::arg("fixed") = std::vector<std::string>{},
      "Kinematic calibration from measured positions (n x 3) and optionally quaternions (n x 4, "
      "x y z w) of a frame at the joint vectors Q (n x nq); the robot is left at nominal");
  m.def("apply_calibration", &applyCalibration, py::arg("robot"), py::arg("result"),
        "Set the robot's description to the calibrated one (and re-initialise it)");
  m.def(
      "simulate_calibration_experiment",
      [](Manipulator& robot, const std::string& frame, int identification, int validation,
         double max_translation, double max_rotation, double position_noise,
         double orientation_noise, double q_low, double q_high, unsigned long long seed) {
        SimulatedExperimentOptions o;
        o.identification = identification;
        o.validation = validation;
        o.max_translation = max_translation;
        o.max_rotation = max_rotation;
        o.position_noise = position_noise;
        o.orientation_noise = orientation_noise;
        o.q_low = q_low;
        o.q_high = q_high;
        o.seed = seed;
        const SimulatedExperiment ex = simulateCalibrationExperiment(robot, frame, o);
        py::dict out;
        out["true_errors"] = ex.true_errors;
        const int nq = robot.model().nq;
        putMeasurements(out, "", ex.identification, nq);
        putMeasurements(out, "validation_", ex.validation, nq);
        putMeasurements(out, "validation_exact_", ex.validation_exact, nq);
        return out;
      },
      py::arg("robot"), py::arg("frame"), py::arg("identification") = 40,
      py::arg("validation") = 20, py::arg("max_translation") = 2e-3,
      py::arg("max_rotation") = 0.5 * M_PI / 180, py::arg("position_noise") = 0.0,
      py::arg("orientation_noise") = 0.0, py::arg("q_low") = 0.0, py::arg("q_high") = 0.0,
      py::arg("seed") = 1,
      "A simulated experiment: dict of true_errors, q, positions, quaternions and the same "
      "with prefixes validation_ and validation_exact_");
  m.def(
      "observability_index",
      [](Manipulator& robot, const std::string& frame, const Eigen::MatrixXd& Q, bool position_only,
         double length_scale) {
        MeasurementSelectionOptions o;
        o.position_only = position_only;
        o.length_scale = length_scale;
        const ObservabilityIndex x = observabilityIndex(robot, frame, rowsOf(Q), o);
        py::dict out;
        out["o1"] = x.o1;
        out["condition_number"] = x.condition_number;
        out["rank"] = x.rank;
        return out;
      },
      py::arg("robot"), py::arg("frame"), py::arg("q"), py::arg("position_only") = false,
      py::arg("length_scale") = 0.1,
      "O1 (Borm and Menq), condition number and rank of the scaled identification Jacobian");
  m.def(
      "select_measurement_configurations",
      [](Manipulator& robot, const std::string& frame, const Eigen::MatrixXd& candidates, int k,
         bool position_only, double length_scale) {
        MeasurementSelectionOptions o;
        o.position_only = position_only;
        o.length_scale = length_scale;
        const MeasurementSelection sel =
            selectMeasurementConfigurations(robot, frame, rowsOf(candidates), k, o);
        py::dict out;
        out["chosen"] = sel.chosen;
        out["o1"] = sel.index.o1;
        out["condition_number"] = sel.index.condition_number;
        out["rank"] = sel.index.rank;
        out["exchanges"] = sel.exchanges;
        return out;
      },
      py::arg("robot"), py::arg("frame"), py::arg("candidates"), py::arg("k"),
      py::arg("position_only") = false, py::arg("length_scale") = 0.1,
      "k of the candidate rows (n x nq) chosen for the largest O1 (greedy, then exchanges)");

  // --- task-based design (docs/design.md): the ranking as modyn design writes it ---
  m.def(
      "design",
      [](const std::string& catalogue, const std::string& task_path, const std::string& objective,
         const std::string& method, unsigned long long seed, int threads, int max_modules,
         int max_dof, int population, int generations) {
        const modular::Catalogue cat = modular::loadCatalogue(catalogue);
        const design::Task task = design::loadTask(task_path);
        design::DesignOptions o;
        o.objective = design::parseObjective(objective);
        if (method == "genetic")
          o.method = design::Method::Genetic;
        else if (method != "enumerate")
          throw ArgumentError("method must be 'enumerate' or 'genetic', got '" + method + "'");
        o.seed = seed;
        o.threads = threads;
        o.max_modules = max_modules;
        o.max_dof = max_dof;
        o.genetic.population = population;
        o.genetic.generations = generations;
        design::DesignResult r;
        {
          py::gil_scoped_release release;
          r = design::runDesign(cat, task, o);
        }
        py::dict out;
        out["method"] = design::toString(r.method);
        out["sequences"] = r.sequences;
        out["distinct"] = r.distinct;
        out["evaluations"] = r.evaluations;
        out["feasible"] = r.feasible;
        if (!r.ok()) out["failure"] = r.failureMessage(task);
        py::list ranking;
        for (const design::RankedCandidate& rc : r.ranking) {
          const design::Objectives& ob = rc.evaluation.objectives;
          py::dict d;
          d["assembly"] = rc.description;
          d["feasible"] = rc.evaluation.feasible;
          d["reason"] = rc.evaluation.reason;
          d["score"] = rc.evaluation.score;
          d["modules"] = ob.modules;
          d["dof"] = ob.dof;
          d["mass"] = ob.mass;
          d["torque"] = ob.torque;
          d["torque_ratio"] = ob.torque_ratio;
          d["manipulability"] = ob.manipulability;
          py::list poses;
          for (const design::PoseResult& p : rc.evaluation.poses) {
            py::dict pd;
            pd["reached"] = p.reached;
            pd["position_error"] = p.position_error;
            pd["orientation_error"] = p.orientation_error;
            pd["q"] = p.q;
            poses.append(pd);
          }
          d["poses"] = poses;
          ranking.append(d);
        }
        out["ranking"] = ranking;
        return out;
      },
      py::arg("catalogue"), py::arg("task"), py::arg("objective") = "modules",
      py::arg("method") = "enumerate", py::arg("seed") = 1, py::arg("threads") = 0,
      py::arg("max_modules") = 0, py::arg("max_dof") = 0, py::arg("population") = 100,
      py::arg("generations") = 100,
      "The best assemblies of a catalogue's inventory for a task file (as modyn design): dict of "
      "counts and the ranking, best first");
  // --- parallel design (docs/design.md#parallel-robots): as modyn design-parallel ---
  m.def(
      "design_parallel",
      [](const std::string& problem_path, int threads) {
        const design::ParallelProblem p = design::loadParallelProblem(problem_path);
        design::ParallelDesignOptions o;
        o.threads = threads;
        design::ParallelDesignResult r;
        {
          py::gil_scoped_release release;
          r = design::runParallelDesign(p, o);
        }
        const double deg = 180.0 / 3.14159265358979323846;
        const design::StewartDesign& b = r.best;
        py::dict out;
        out["family"] = p.family;
        out["feasible"] = r.ok();
        if (!r.ok()) out["failure"] = r.failureMessage(p);
        py::dict d;
        d["base_radius"] = b.base_radius;
        d["platform_radius"] = b.platform_radius;
        d["base_separation_deg"] = b.base_separation * deg;
        d["platform_separation_deg"] = b.platform_separation * deg;
        d["actuator"] = p.actuators[static_cast<size_t>(b.actuator)].name;
        out["design"] = d;
        out["worst_condition"] = r.evaluation.worst_condition;
        out["mean_condition"] = r.evaluation.mean_condition;
        out["worst_sample"] = r.evaluation.worst_sample + 1;
        out["samples"] = r.samples;
        out["samples_good"] = r.evaluation.good;
        out["evaluations"] = r.evaluations;
        out["grid_feasible"] = r.grid_feasible;
        if (r.ok()) {
          const std::string yaml = design::stewartModelYaml(p, b);
          const design::ParallelVerification v = design::verifyParallelDesign(p, b, yaml);
          out["model_yaml"] = yaml;
          py::dict vd;
          vd["samples"] = v.samples;
          vd["loops_closed"] = v.closed;
          vd["position_error"] = v.position_error;
          vd["orientation_error"] = v.orientation_error;
          vd["condition_relative_error"] = v.condition_error;
          vd["worst_condition"] = v.worst_condition;
          vd["parallel_sign_constant"] = v.parallel_sign_constant;
          vd["type2_samples"] = v.type2;
          out["verification"] = vd;
        }
        return out;
      },
      py::arg("problem"), py::arg("threads") = 0,
      "A Gough-Stewart design for a problem file (as modyn design-parallel): dict of the "
      "design, its worst and mean condition numbers, the model file text and its re-check");
  // --- the web viewer (modyn/io/viewer.hpp; docs/python.md) ---
  m.def(
      "write_viewer",
      [](const py::object& model_or_robot, const std::string& path, const std::optional<VectorX>& q,
         const py::object& trajectory, const std::optional<std::string>& points,
         const std::optional<std::string>& urdf) {
        const Model& model = py::isinstance<Manipulator>(model_or_robot)
                                 ? model_or_robot.cast<Manipulator&>().model()
                                 : model_or_robot.cast<const Model&>();
        ViewerOptions o;
        if (q) o.q = *q;
        if (py::isinstance<py::str>(trajectory)) {
          o.trajectory_path = trajectory.cast<std::string>();
        } else if (!trajectory.is_none()) {
          const auto [t, Q] = trajectory.cast<std::pair<std::vector<double>, Eigen::MatrixXd>>();
          if (Q.rows() != static_cast<Eigen::Index>(t.size()) || Q.cols() != model.nq)
            throw ArgumentError("write_viewer: trajectory (t, Q) needs Q of len(t) x nq = " +
                                std::to_string(t.size()) + " x " + std::to_string(model.nq) +
                                ", got " + std::to_string(Q.rows()) + " x " +
                                std::to_string(Q.cols()));
          o.trajectory_t = t;
          for (Eigen::Index k = 0; k < Q.rows(); ++k)
            o.trajectory_q.push_back(Q.row(k).transpose());
        }
        if (points) o.points_path = *points;
        if (urdf) o.urdf_path = *urdf;
        const ViewerScene scene = buildViewerScene(model, o);
        writeViewerHtml(scene, path);
        py::dict out;
        out["out"] = path;
        out["bodies"] = model.nbodies - 1;
        out["frames"] = model.frames.size();
        out["sliders"] = scene.sliders.size();
        out["samples"] = scene.times.size();
        out["points"] = scene.points.size();
        out["warnings"] = scene.warnings;
        return out;
      },
      py::arg("model_or_robot"), py::arg("path"), py::arg("q") = py::none(),
      py::arg("trajectory") = py::none(), py::arg("points") = py::none(),
      py::arg("urdf") = py::none(),
      "Write one self-contained HTML page that draws the model (open it in a web browser).\n"
      "q: base configuration (default neutral). trajectory: a CSV path as modyn simulate\n"
      "writes, or (t, Q) with Q len(t) x nq. points: a PLY point cloud. urdf: the model's\n"
      "URDF file, for its <visual> geometry. Returns {out, bodies, frames, sliders, samples,\n"
      "points, warnings}.");
  m.def("viewer_available", &viewerAvailable,
        "Whether this build carries the viewer page (built with node and npm)");
}
