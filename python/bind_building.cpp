// Robots from components in Python (docs/python.md, "Building a robot"): a
// Robot owns its components (robot.add_*), which are joined port to port with
// modyn.connect and compiled by robot.init(); changing a component and calling
// init() again is a reconfiguration. Component objects returned to Python
// keep their robot alive.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "modyn/manipulator.hpp"

namespace modyn::python {

namespace {

// "x", "y", "z" (or "-x" ...) or a 3-vector: a joint axis.
Vector3 axisFrom(const py::object& a, const char* what) {
  if (py::isinstance<py::str>(a)) {
    std::string s = a.cast<std::string>();
    double sign = 1.0;
    if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
      sign = s[0] == '-' ? -1.0 : 1.0;
      s.erase(0, 1);
    }
    if (s == "x") return sign * Vector3::UnitX();
    if (s == "y") return sign * Vector3::UnitY();
    if (s == "z") return sign * Vector3::UnitZ();
    throw ArgumentError(std::string(what) + ": axis '" + a.cast<std::string>() +
                        "' is not x, y, z (optionally signed) or a 3-vector");
  }
  const auto v = a.cast<Eigen::VectorXd>();
  if (v.size() != 3 || !v.allFinite() || !(v.norm() > 0.0))
    throw ArgumentError(std::string(what) + ": the axis must be a finite, non-zero 3-vector");
  return v;
}

JointMode modeFrom(const std::string& mode) {
  if (mode == "driven") return JointMode::Driven;
  if (mode == "dependent") return JointMode::Dependent;
  throw ArgumentError("mode must be 'driven' or 'dependent', not '" + mode + "'");
}

CutJoint::Kind cutKindFrom(const std::string& kind) {
  if (kind == "spherical") return CutJoint::Kind::Spherical;
  if (kind == "rigid") return CutJoint::Kind::Rigid;
  if (kind == "revolute") return CutJoint::Kind::Revolute;
  if (kind == "universal") return CutJoint::Kind::Universal;
  throw ArgumentError(
      "cut joint kind must be 'spherical', 'rigid', 'revolute' or 'universal', not '" + kind + "'");
}

Transform placementFrom(const std::optional<Eigen::MatrixXd>& T, const char* what) {
  return T ? transform(*T, what) : Transform::Identity();
}

MassProperties massFrom(double mass, const Vector3& com, const std::optional<Matrix3>& inertia) {
  return MassProperties{mass, com, inertia ? *inertia : Matrix3::Zero()};
}

constexpr auto kRef = py::return_value_policy::reference_internal;

}  // namespace

void bindBuilding(py::module_& m) {
  py::class_<Connector>(m, "Connector", "A port of a component: joined to others by connect()")
      .def_property_readonly("name", &Connector::fullName, "'component.connector'")
      .def("__repr__", [](const Connector& c) { return "<modyn.Connector " + c.fullName() + ">"; });

  py::class_<Component>(m, "Component", "A part of a robot description")
      .def_property_readonly("name", &Component::fullName)
      .def_property_readonly("kind",
                             [](const Component& c) { return std::string(toString(c.kind())); })
      .def("describe", &Component::describe, "a one-line description")
      .def("__repr__", [](const Component& c) { return "<modyn." + c.describe() + ">"; });

  py::class_<Base, Component>(m, "Base", "The root of a robot: its frame_b is the robot's world")
      .def_property_readonly(
          "frame_b", [](Base& b) -> Connector& { return b.frame_b; }, kRef)
      .def_property(
          "placement", [](const Base& b) { return matrix(b.placement()); },
          [](Base& b, const Eigen::MatrixXd& T) { b.setPlacement(transform(T, "Base.placement")); },
          "world_T_base, 4x4");

  py::class_<Joint, Component>(m, "Joint", "A revolute, prismatic or screw joint (one coordinate)")
      .def_property_readonly(
          "frame_a", [](Joint& j) -> Connector& { return j.frame_a; }, kRef)
      .def_property_readonly(
          "frame_b", [](Joint& j) -> Connector& { return j.frame_b; }, kRef)
      .def_property(
          "axis", [](const Joint& j) { return Vector3(j.axis()); },
          [](Joint& j, const py::object& a) { j.setAxis(axisFrom(a, "Joint.axis")); },
          "the joint axis in frame_a (normalised by init())")
      .def_property_readonly("joint_kind",
                             [](const Joint& j) { return std::string(toString(j.jointKind())); })
      .def_property_readonly(
          "mode",
          [](const Joint& j) {
            return std::string(j.mode() == JointMode::Driven ? "driven" : "dependent");
          })
      .def_property(
          "offset", &Joint::offset, [](Joint& j, double o) { j.setOffset(o); },
          "zero offset: the joint moves by q + offset")
      .def(
          "set_limits",
          [](Joint& j, double lower, double upper, double velocity, double effort) -> Joint& {
            return j.setLimits(JointLimits{lower, upper, velocity, effort});
          },
          py::arg("lower") = -INFINITY, py::arg("upper") = INFINITY, py::arg("velocity") = INFINITY,
          py::arg("effort") = INFINITY, kRef)
      .def_property_readonly("limits",
                             [](const Joint& j) {
                               const JointLimits& l = j.limits();
                               return py::dict(
                                   py::arg("lower") = l.lower, py::arg("upper") = l.upper,
                                   py::arg("velocity") = l.velocity, py::arg("effort") = l.effort);
                             })
      .def(
          "set_gear",
          [](Joint& j, double ratio, double rotor_inertia, double viscous,
             double coulomb) -> Joint& {
            return j.setGear(Gear{ratio, rotor_inertia, viscous, coulomb});
          },
          py::arg("ratio") = 1.0, py::arg("rotor_inertia") = 0.0, py::arg("viscous") = 0.0,
          py::arg("coulomb") = 0.0, kRef)
      .def(
          "set_spring",
          [](Joint& j, double stiffness, double rest, double damping) -> Joint& {
            return j.setSpring(JointSpring{stiffness, rest, damping});
          },
          py::arg("stiffness"), py::arg("rest") = 0.0, py::arg("damping") = 0.0, kRef)
      .def(
          "couple",
          [](Joint& j, const Joint& master, double ratio, double offset) -> Joint& {
            return j.couple(master, ratio, offset);
          },
          py::arg("master"), py::arg("ratio") = 1.0, py::arg("offset") = 0.0, kRef,
          "q = ratio * q_master + offset (a mimic joint or a coupled drive)")
      .def("uncouple", &Joint::uncouple, kRef)
      .def("set_assembly", &Joint::setAssembly, py::arg("q"), kRef,
           "dependent joints: the value near which the loop is assembled");

  // The concrete kinds, so that a Component found by name comes back as what it is.
  py::class_<RevoluteJoint, Joint>(m, "RevoluteJoint", "A revolute joint (Robot.add_revolute)");
  py::class_<PrismaticJoint, Joint>(m, "PrismaticJoint", "A prismatic joint (Robot.add_prismatic)");
  py::class_<ScrewJoint, Joint>(m, "ScrewJoint", "A screw joint (Robot.add_screw)");

  py::class_<FixedJoint, Component>(m, "FixedJoint", "A massless rigid offset")
      .def_property_readonly(
          "frame_a", [](FixedJoint& j) -> Connector& { return j.frame_a; }, kRef)
      .def_property_readonly(
          "frame_b", [](FixedJoint& j) -> Connector& { return j.frame_b; }, kRef)
      .def_property(
          "placement", [](const FixedJoint& j) { return matrix(j.placement()); },
          [](FixedJoint& j, const Eigen::MatrixXd& T) {
            j.setPlacement(transform(T, "FixedJoint.placement"));
          },
          "frame_a_T_frame_b, 4x4");

  py::class_<SphericalJoint, Component>(m, "SphericalJoint", "A ball joint (unit quaternion)")
      .def_property_readonly(
          "frame_a", [](SphericalJoint& j) -> Connector& { return j.frame_a; }, kRef)
      .def_property_readonly(
          "frame_b", [](SphericalJoint& j) -> Connector& { return j.frame_b; }, kRef);
  py::class_<FreeFlyerJoint, Component>(m, "FreeFlyerJoint",
                                        "The six-coordinate joint of a floating base")
      .def_property_readonly(
          "frame_a", [](FreeFlyerJoint& j) -> Connector& { return j.frame_a; }, kRef)
      .def_property_readonly(
          "frame_b", [](FreeFlyerJoint& j) -> Connector& { return j.frame_b; }, kRef);
  py::class_<UniversalJoint, Component>(m, "UniversalJoint", "A Cardan joint: two revolute axes")
      .def_property_readonly(
          "frame_a", [](UniversalJoint& j) -> Connector& { return j.frame_a; }, kRef)
      .def_property_readonly(
          "frame_b", [](UniversalJoint& j) -> Connector& { return j.frame_b; }, kRef);

  auto massProperty = [](auto& cls) {
    using T = typename std::remove_reference_t<decltype(cls)>::type;
    cls.def_property_readonly("mass", [](const T& x) { return x.massProperties().mass; })
        .def_property_readonly("com", [](const T& x) { return Vector3(x.massProperties().com); })
        .def_property_readonly("inertia",
                               [](const T& x) { return Matrix3(x.massProperties().inertia); })
        .def(
            "set_mass_properties",
            [](T& x, double mass, const Vector3& com, const std::optional<Matrix3>& inertia) {
              x.setMassProperties(massFrom(mass, com, inertia));
            },
            py::arg("mass"), py::arg("com") = Vector3::Zero(), py::arg("inertia") = py::none(),
            "mass (kg), centre of mass and inertia about it (kg m^2), in frame_a");
  };
  py::class_<Link, Component> link(m, "Link", "A rigid body from frame_a to frame_b, with ports");
  link.def_property_readonly(
          "frame_a", [](Link& l) -> Connector& { return l.frame_a; }, kRef)
      .def_property_readonly(
          "frame_b", [](Link& l) -> Connector& { return l.frame_b; }, kRef)
      .def_property(
          "placement", [](const Link& l) { return matrix(l.placement()); },
          [](Link& l, const Eigen::MatrixXd& T) { l.setPlacement(transform(T, "Link.placement")); },
          "frame_a_T_frame_b, 4x4")
      .def(
          "add_port",
          [](Link& l, const std::string& name, const Eigen::MatrixXd& T) -> Connector& {
            return l.addPort(name, transform(T, "Link.add_port placement"));
          },
          py::arg("name"), py::arg("placement"), kRef, "a further B connector at frame_a_T_port")
      .def("port", &Link::port, py::arg("name"), kRef)
      .def(
          "set_port_placement",
          [](Link& l, const std::string& name, const Eigen::MatrixXd& T) {
            l.setPortPlacement(name, transform(T, "Link.set_port_placement"));
          },
          py::arg("name"), py::arg("placement"));
  massProperty(link);
  py::class_<Body, Component> body(m, "Body", "A payload: mass properties at its frame_a");
  body.def_property_readonly(
      "frame_a", [](Body& b) -> Connector& { return b.frame_a; }, kRef);
  massProperty(body);

  py::class_<ConnectingRod, Component>(
      m, "ConnectingRod", "A rigid rod with a spherical joint at each end (closes a loop)")
      .def_property_readonly(
          "frame_a1", [](ConnectingRod& r) -> Connector& { return r.frame_a1; }, kRef)
      .def_property_readonly(
          "frame_a2", [](ConnectingRod& r) -> Connector& { return r.frame_a2; }, kRef)
      .def_property("length", &ConnectingRod::length, &ConnectingRod::setLength)
      .def_property("mass", &ConnectingRod::mass, &ConnectingRod::setMass);
  py::class_<CutJoint, Component>(m, "CutJoint", "A joint between two branches (closes a loop)")
      .def_property_readonly(
          "frame_a1", [](CutJoint& c) -> Connector& { return c.frame_a1; }, kRef)
      .def_property_readonly(
          "frame_a2", [](CutJoint& c) -> Connector& { return c.frame_a2; }, kRef);
  py::class_<ActuatedRod, Component>(m, "ActuatedRod",
                                     "A linear actuator with a spherical joint at each end")
      .def_property_readonly(
          "frame_a1", [](ActuatedRod& r) -> Connector& { return r.frame_a1; }, kRef)
      .def_property_readonly(
          "frame_a2", [](ActuatedRod& r) -> Connector& { return r.frame_a2; }, kRef)
      .def(
          "set_limits",
          [](ActuatedRod& r, double lower, double upper) -> ActuatedRod& {
            JointLimits l;
            l.lower = lower;
            l.upper = upper;
            return r.setLimits(l);
          },
          py::arg("lower"), py::arg("upper"), kRef, "length limits, m")
      .def("set_assembly", &ActuatedRod::setAssembly, py::arg("length"), kRef)
      .def_property("offset", &ActuatedRod::offset,
                    [](ActuatedRod& r, double o) { r.setOffset(o); });
  py::class_<Spring, Component>(m, "Spring", "A linear spring-damper between two frames")
      .def_property_readonly(
          "frame_a1", [](Spring& s) -> Connector& { return s.frame_a1; }, kRef)
      .def_property_readonly(
          "frame_a2", [](Spring& s) -> Connector& { return s.frame_a2; }, kRef)
      .def_property_readonly("stiffness", &Spring::stiffness)
      .def_property_readonly("rest_length", &Spring::restLength)
      .def_property_readonly("damping", &Spring::damping);
  py::class_<ExternalLoad, Component>(m, "ExternalLoad", "A constant force and torque at a frame")
      .def_property_readonly(
          "frame_a", [](ExternalLoad& l) -> Connector& { return l.frame_a; }, kRef)
      .def_property(
          "force", [](const ExternalLoad& l) { return Vector3(l.force()); },
          [](ExternalLoad& l, const Vector3& f) { l.setForce(f); })
      .def_property(
          "torque", [](const ExternalLoad& l) { return Vector3(l.torque()); },
          [](ExternalLoad& l, const Vector3& t) { l.setTorque(t); });

  py::class_<ExtForce, ExternalLoad>(m, "ExtForce", "A constant force at a frame");
  py::class_<ExtTorque, ExternalLoad>(m, "ExtTorque", "A constant torque at a frame");

  m.def(
      "connect", [](Connector& a, Connector& b) { connect(a, b); }, py::arg("a"), py::arg("b"),
      "join a B connector and an A connector (either order)");
  m.def(
      "disconnect", [](Connector& a, Connector& b) { disconnect(a, b); }, py::arg("a"),
      py::arg("b"));

  auto robot = py::class_<Manipulator>(m, "Robot", "A robot description and its compiled model");
  robot.def(py::init<std::string>(), py::arg("name") = "robot")
      .def_property_readonly("name", &Manipulator::name)
      .def_property_readonly("model", &Manipulator::model, kRef,
                             "the compiled model (after init(); the same object after a re-init)")
      .def_property_readonly("initialized", &Manipulator::initialized)
      .def(
          "init",
          [](Manipulator& r) {
            r.init();
            ++modelGeneration(r.model());  // Data, solvers and simulators made before: stale
          },
          "compile the description (again, after a change): checks, tree, loops, flat model")
      .def(
          "find", [](const Manipulator& r, const std::string& name) { return r.find(name); },
          py::arg("name"), kRef, "the component of that full name, or None")
      .def(
          "set_base", [](Manipulator& r, Base& b) { r.setBase(b); }, py::arg("base"))
      .def(
          "add_base",
          [](Manipulator& r, const std::string& name,
             const std::optional<Eigen::MatrixXd>& T) -> Base& {
            Base& b = r.add<Base>(name, placementFrom(T, "add_base placement"));
            if (r.base() == nullptr) r.setBase(b);
            return b;
          },
          py::arg("name") = "base", py::arg("placement") = py::none(), kRef,
          "the robot's base (the first one added is the robot's base)")
      .def(
          "add_revolute",
          [](Manipulator& r, const py::object& axis, const std::string& name,
             const std::string& mode) -> Joint& {
            return r.add<RevoluteJoint>(axisFrom(axis, "add_revolute"), modeFrom(mode), name);
          },
          py::arg("axis"), py::arg("name") = "", py::arg("mode") = "driven", kRef)
      .def(
          "add_prismatic",
          [](Manipulator& r, const py::object& axis, const std::string& name,
             const std::string& mode) -> Joint& {
            return r.add<PrismaticJoint>(axisFrom(axis, "add_prismatic"), modeFrom(mode), name);
          },
          py::arg("axis"), py::arg("name") = "", py::arg("mode") = "driven", kRef)
      .def(
          "add_screw",
          [](Manipulator& r, const py::object& axis, double pitch, const std::string& name,
             const std::string& mode) -> Joint& {
            return r.add<ScrewJoint>(axisFrom(axis, "add_screw"), pitch, modeFrom(mode), name);
          },
          py::arg("axis"), py::arg("pitch"), py::arg("name") = "", py::arg("mode") = "driven", kRef,
          "pitch: m of travel per rad")
      .def(
          "add_spherical",
          [](Manipulator& r, const std::string& name, const std::string& mode) -> SphericalJoint& {
            return r.add<SphericalJoint>(modeFrom(mode), name);
          },
          py::arg("name") = "", py::arg("mode") = "driven", kRef)
      .def(
          "add_free_flyer",
          [](Manipulator& r, const std::string& name) -> FreeFlyerJoint& {
            return r.add<FreeFlyerJoint>(name);
          },
          py::arg("name") = "", kRef)
      .def(
          "add_universal",
          [](Manipulator& r, const py::object& axis1, const py::object& axis2,
             const std::string& name, const std::string& mode) -> UniversalJoint& {
            return r.add<UniversalJoint>(axisFrom(axis1, "add_universal"),
                                         axisFrom(axis2, "add_universal"), modeFrom(mode), name);
          },
          py::arg("axis1"), py::arg("axis2"), py::arg("name") = "", py::arg("mode") = "driven",
          kRef)
      .def(
          "add_fixed",
          [](Manipulator& r, const std::optional<Eigen::MatrixXd>& T,
             const std::string& name) -> FixedJoint& {
            return r.add<FixedJoint>(placementFrom(T, "add_fixed placement"), name);
          },
          py::arg("placement") = py::none(), py::arg("name") = "", kRef)
      .def(
          "add_link",
          [](Manipulator& r, const std::optional<Eigen::MatrixXd>& T, double mass,
             const Vector3& com, const std::optional<Matrix3>& inertia,
             const std::string& name) -> Link& {
            return r.add<Link>(placementFrom(T, "add_link placement"), massFrom(mass, com, inertia),
                               name);
          },
          py::arg("placement") = py::none(), py::arg("mass") = 0.0,
          py::arg("com") = Vector3::Zero(), py::arg("inertia") = py::none(), py::arg("name") = "",
          kRef,
          "placement: frame_a_T_frame_b; mass properties in frame_a (inertia about the centre "
          "of mass)")
      .def(
          "add_body",
          [](Manipulator& r, double mass, const Vector3& com, const std::optional<Matrix3>& inertia,
             const std::string& name) -> Body& {
            return r.add<Body>(massFrom(mass, com, inertia), name);
          },
          py::arg("mass"), py::arg("com") = Vector3::Zero(), py::arg("inertia") = py::none(),
          py::arg("name") = "", kRef)
      .def(
          "add_connecting_rod",
          [](Manipulator& r, double length, double mass, const std::string& name)
              -> ConnectingRod& { return r.add<ConnectingRod>(length, mass, name); },
          py::arg("length"), py::arg("mass") = 0.0, py::arg("name") = "", kRef)
      .def(
          "add_cut_joint",
          [](Manipulator& r, const std::string& kind, const std::string& name) -> CutJoint& {
            return r.add<CutJoint>(cutKindFrom(kind), name);
          },
          py::arg("kind") = "spherical", py::arg("name") = "", kRef)
      .def(
          "add_actuated_rod",
          [](Manipulator& r, const std::string& name, const std::string& mode) -> ActuatedRod& {
            return r.add<ActuatedRod>(modeFrom(mode), name);
          },
          py::arg("name") = "", py::arg("mode") = "driven", kRef)
      .def(
          "add_spring",
          [](Manipulator& r, double stiffness, double rest_length, double damping,
             const std::string& name) -> Spring& {
            return r.add<Spring>(stiffness, rest_length, damping, name);
          },
          py::arg("stiffness"), py::arg("rest_length"), py::arg("damping") = 0.0,
          py::arg("name") = "", kRef)
      .def(
          "add_load",
          [](Manipulator& r, const Vector3& force, const Vector3& torque, bool world_axes,
             const std::string& name) -> ExternalLoad& {
            return r.add<ExternalLoad>(
                force, torque, world_axes ? ExternalLoad::Axes::World : ExternalLoad::Axes::Local,
                name);
          },
          py::arg("force") = Vector3::Zero(), py::arg("torque") = Vector3::Zero(),
          py::arg("world_axes") = true, py::arg("name") = "", kRef,
          "a constant force (N) and torque (N m) at the frame it is connected to");
}

}  // namespace modyn::python
