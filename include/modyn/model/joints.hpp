#pragma once
// Joints: one-coordinate revolute, prismatic and screw joints, the
// two-coordinate universal joint, the three-coordinate spherical (ball) joint
// and the six-coordinate free-flyer of a floating base. At q = 0 (identity quaternion) frame_b
// coincides with frame_a; the axis is given in frame_a.
#include <limits>
#include <optional>

#include "modyn/math/types.hpp"
#include "modyn/model/component.hpp"

namespace modyn {

enum class Axis { X, Y, Z };
Vector3 unitAxis(Axis a);

// A driven joint has its coordinate in q; a dependent one is solved by a loop closure.
enum class JointMode { Driven, Dependent };
inline constexpr JointMode DRIVEN = JointMode::Driven;
inline constexpr JointMode DEPENDENT = JointMode::Dependent;

enum class JointKind { Revolute, Prismatic, Screw };
const char* toString(JointKind kind);

struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
};

// A drive on a joint: a gear of `ratio` (motor turns per joint turn) with a rotor
// inertia reflected to the joint as ratio^2 * rotor_inertia, and joint-side
// viscous (N m s/rad or N s/m) and Coulomb (N m or N) friction.
struct Gear {
  double ratio = 1.0;
  double rotor_inertia = 0.0;
  double viscous = 0.0;
  double coulomb = 0.0;
};

// A torsional (or, on a prismatic joint, linear) spring-damper on the joint
// coordinate: tau_spring = -stiffness (q - rest) - damping qdot.
struct JointSpring {
  double stiffness = 0.0;
  double rest = 0.0;
  double damping = 0.0;
};

class Joint : public Component {
 public:
  Connector frame_a{this, "frame_a", ConnectorSide::A};
  Connector frame_b{this, "frame_b", ConnectorSide::B};

  JointKind jointKind() const { return joint_kind_; }
  const Vector3& axis() const { return axis_; }
  void setAxis(const Vector3& a) { axis_ = a; }  // in frame_a; init() normalises it
  double pitch() const { return pitch_; }        // m per rad (screw joints)
  JointMode mode() const { return mode_; }
  const JointLimits& limits() const { return limits_; }
  Joint& setLimits(const JointLimits& l) {
    limits_ = l;
    return *this;
  }
  const Gear& gear() const { return gear_; }
  Joint& setGear(const Gear& g) {
    gear_ = g;
    return *this;
  }
  // Couple this joint to `master`: q = ratio * q_master + offset (a mimic joint,
  // or two joints driven by one motor through gears). The joint then has no
  // coordinate of its own; both must be one-coordinate joints of the model.
  Joint& couple(const Joint& master, double ratio = 1.0, double offset = 0.0) {
    coupling_ = {&master, ratio, offset};
    return *this;
  }
  Joint& uncouple() {
    coupling_ = {};
    return *this;
  }
  struct Coupling {
    const Joint* master = nullptr;
    double ratio = 1.0, offset = 0.0;
  };
  const Coupling& coupling() const { return coupling_; }
  const JointSpring& spring() const { return spring_; }
  Joint& setSpring(const JointSpring& s) {
    spring_ = s;
    return *this;
  }
  // The joint's value in the assembly configuration, where init() closes the
  // model's loops (unset: 0). For a DEPENDENT joint it is the guess that picks
  // the loop's branch (assembly mode); for the others, where the loops are
  // closed. Rod lengths given as 0 are measured there.
  Joint& setAssembly(double q) {
    assembly_ = q;
    return *this;
  }
  const std::optional<double>& assembly() const { return assembly_; }
  // The zero offset (rad or m; a calibration's encoder offset): the joint
  // moves by q + offset, q its coordinate (what the encoder reads; limits and
  // assembly values are in q). init() folds it into the joint's placement.
  double offset() const { return offset_; }
  Joint& setOffset(double offset) {
    offset_ = offset;
    return *this;
  }
  std::vector<Connector*> connectors() override { return {&frame_a, &frame_b}; }

 protected:
  Joint(JointKind k, const Vector3& axis, double pitch, JointMode mode, std::string name)
      : Component(ComponentKind::Joint, std::move(name)),
        joint_kind_(k),
        axis_(axis),
        pitch_(pitch),
        mode_(mode) {}

 private:
  JointKind joint_kind_;
  Vector3 axis_;
  double pitch_;
  JointMode mode_;
  JointLimits limits_;
  Gear gear_;
  JointSpring spring_;
  Coupling coupling_;
  std::optional<double> assembly_;
  double offset_ = 0.0;
};

class RevoluteJoint : public Joint {
 public:
  explicit RevoluteJoint(Axis a, JointMode mode = DRIVEN, std::string name = "")
      : RevoluteJoint(unitAxis(a), mode, std::move(name)) {}
  RevoluteJoint(Axis a, std::string name) : RevoluteJoint(unitAxis(a), DRIVEN, std::move(name)) {}
  explicit RevoluteJoint(const Vector3& axis, JointMode mode = DRIVEN, std::string name = "")
      : Joint(JointKind::Revolute, axis, 0.0, mode, std::move(name)) {}
};

class PrismaticJoint : public Joint {
 public:
  explicit PrismaticJoint(Axis a, JointMode mode = DRIVEN, std::string name = "")
      : PrismaticJoint(unitAxis(a), mode, std::move(name)) {}
  PrismaticJoint(Axis a, std::string name) : PrismaticJoint(unitAxis(a), DRIVEN, std::move(name)) {}
  explicit PrismaticJoint(const Vector3& axis, JointMode mode = DRIVEN, std::string name = "")
      : Joint(JointKind::Prismatic, axis, 0.0, mode, std::move(name)) {}
};

// Rotation q about the axis with translation pitch * q along it.
class ScrewJoint : public Joint {
 public:
  ScrewJoint(Axis a, double pitch, JointMode mode = DRIVEN, std::string name = "")
      : ScrewJoint(unitAxis(a), pitch, mode, std::move(name)) {}
  ScrewJoint(Axis a, double pitch, std::string name)
      : ScrewJoint(unitAxis(a), pitch, DRIVEN, std::move(name)) {}
  ScrewJoint(const Vector3& axis, double pitch, JointMode mode = DRIVEN, std::string name = "")
      : Joint(JointKind::Screw, axis, pitch, mode, std::move(name)) {}
};

// Floating base: q = [x y z qx qy qz qw] (position, unit quaternion of frame_b
// in frame_a), v = [linear; angular] velocity of frame_b in frame_b axes.
// DEPENDENT: solved by a loop closure (which loops can be is the closures' to
// say); it takes no limits, gear, spring or coupling (one-coordinate joints only).
class FreeFlyerJoint : public Component {
 public:
  explicit FreeFlyerJoint(std::string name = "") : FreeFlyerJoint(DRIVEN, std::move(name)) {}
  explicit FreeFlyerJoint(JointMode mode, std::string name = "")
      : Component(ComponentKind::FreeFlyer, std::move(name)), mode_(mode) {}
  Connector frame_a{this, "frame_a", ConnectorSide::A};
  Connector frame_b{this, "frame_b", ConnectorSide::B};
  JointMode mode() const { return mode_; }
  std::vector<Connector*> connectors() override { return {&frame_a, &frame_b}; }

 private:
  JointMode mode_;
};

// Ball joint: frame_b turns about the common origin of the two frames.
// q = [qx qy qz qw] (unit quaternion of frame_b in frame_a), v = angular
// velocity of frame_b in frame_b axes. As the free-flyer, it takes no limits
// (random configurations are uniform over all orientations), gear, spring or
// coupling.
class SphericalJoint : public Component {
 public:
  explicit SphericalJoint(JointMode mode = DRIVEN, std::string name = "")
      : Component(ComponentKind::Spherical, std::move(name)), mode_(mode) {}
  explicit SphericalJoint(std::string name) : SphericalJoint(DRIVEN, std::move(name)) {}
  Connector frame_a{this, "frame_a", ConnectorSide::A};
  Connector frame_b{this, "frame_b", ConnectorSide::B};
  JointMode mode() const { return mode_; }
  std::vector<Connector*> connectors() override { return {&frame_a, &frame_b}; }

 private:
  JointMode mode_;
};

// Universal (Cardan) joint: a revolute joint about axis1 (in frame_a) turns a
// massless cross, and a revolute joint about axis2 (in the cross's frame, which
// is frame_a's at zero angles) turns frame_b about the cross; both axes pass
// through frame_a's origin and must not be parallel (typically they are
// perpendicular). init() compiles it into two revolute joints with the cross as
// a massless body between them: exact kinematics and dynamics, the joint layer's
// constant motion subspaces. Its coordinates are named coordinateName(1) =
// "<name>.1" and coordinateName(2) = "<name>.2" (also their joint frames), the
// cross body crossName() = "<name>.cross"; another component with one of these
// names is an error. Axis k (1 or 2) has its own limits and assembly value; it
// takes no gear, spring or coupling (write two RevoluteJoints for those).
class UniversalJoint : public Component {
 public:
  UniversalJoint(const Vector3& axis1, const Vector3& axis2, JointMode mode = DRIVEN,
                 std::string name = "")
      : Component(ComponentKind::Universal, std::move(name)), axes_{axis1, axis2}, mode_(mode) {}
  UniversalJoint(Axis axis1, Axis axis2, JointMode mode = DRIVEN, std::string name = "")
      : UniversalJoint(unitAxis(axis1), unitAxis(axis2), mode, std::move(name)) {}
  UniversalJoint(Axis axis1, Axis axis2, std::string name)
      : UniversalJoint(unitAxis(axis1), unitAxis(axis2), DRIVEN, std::move(name)) {}
  Connector frame_a{this, "frame_a", ConnectorSide::A};
  Connector frame_b{this, "frame_b", ConnectorSide::B};

  JointMode mode() const { return mode_; }
  // Axis k = 1 (in frame_a) or 2 (in the cross); any other k throws ModelError.
  const Vector3& axis(int k) const { return axes_[index(k)]; }
  UniversalJoint& setAxis(int k, const Vector3& a);  // init() normalises it
  const JointLimits& limits(int k) const { return limits_[index(k)]; }
  UniversalJoint& setLimits(int k, const JointLimits& l);
  // As Joint::setAssembly, for the angle about axis k.
  const std::optional<double>& assembly(int k) const { return assembly_[index(k)]; }
  UniversalJoint& setAssembly(int k, double q);
  // Names in the compiled model (they follow the full name).
  std::string coordinateName(int k) const;
  std::string crossName() const { return fullName() + ".cross"; }
  std::vector<Connector*> connectors() override { return {&frame_a, &frame_b}; }

 private:
  size_t index(int k) const;
  Vector3 axes_[2];
  JointMode mode_;
  JointLimits limits_[2];
  std::optional<double> assembly_[2];
};

}  // namespace modyn
