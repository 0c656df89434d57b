#pragma once
// Applies values of the model's component parameters (Model::component_parameters,
// the columns of frameComponentParameterJacobian) to a Manipulator's description
// and re-initialises it. The values are offsets from the nominal description
// captured at construction:
//   Placement (x y z rx ry rz): placement = (p0 + [x y z], R0 exp([rx ry rz]))
//   Axis (axis1 axis2):         axis = normalize(a0 + axis1 u1 + axis2 u2), u1, u2 nominal
//   Length:                     length = L0 + value
//   Offset:                     offset = o0 + value (Joint, ActuatedRod)
// so that x = 0 is the nominal model and small x match the Jacobian's columns.
#include "modyn/manipulator.hpp"

namespace modyn {

class ComponentParameterEditor {
 public:
  // Captures `robot`'s description as nominal (initialising it if needed).
  // Rod lengths measured at the assembly (given as 0) are written into the
  // rods first, so that a moved placement does not change them.
  explicit ComponentParameterEditor(Manipulator& robot);

  // Sets the description to nominal (+) x (size: component_parameter_names) and
  // calls init(). Throws ArgumentError on a wrong size or a non-finite value.
  void apply(const VectorX& x);
  void restore() { apply(VectorX::Zero(size())); }

  int size() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  Manipulator& robot() { return robot_; }

  // d(pose)/dx from the current model's frameComponentParameterJacobian Jcomp
  // (taken at nominal (+) x, in its local parameters): Jcomp * dlocal/dx.
  void chainToOffsets(const VectorX& x, Matrix6X& Jcomp) const;

 private:
  struct Nominal {
    ComponentParameter param;  // as compiled from the nominal description
    Component* component = nullptr;
    Link* port_link = nullptr;  // a Link's port "link.port"
    std::string port;
    UniversalJoint* universal = nullptr;  // a universal joint's axis "<name>.k"
    int axis_k = 0;
    Transform T0;
    Vector3 a0 = Vector3::Zero();
    double L0 = 0.0;
    double o0 = 0.0;
  };
  Manipulator& robot_;
  std::vector<Nominal> nominal_;
  std::vector<std::string> names_;
};

}  // namespace modyn
