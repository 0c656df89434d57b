#include "modyn/errors.hpp"
#include "modyn/model/joints.hpp"

namespace modyn {

size_t UniversalJoint::index(int k) const {
  if (k != 1 && k != 2)
    throw ModelError(describe() + ": axis " + std::to_string(k) +
                         " does not exist; a universal joint has axes 1 and 2",
                     *this);
  return static_cast<size_t>(k - 1);
}

UniversalJoint& UniversalJoint::setAxis(int k, const Vector3& a) {
  axes_[index(k)] = a;
  return *this;
}

UniversalJoint& UniversalJoint::setLimits(int k, const JointLimits& l) {
  limits_[index(k)] = l;
  return *this;
}

UniversalJoint& UniversalJoint::setAssembly(int k, double q) {
  assembly_[index(k)] = q;
  return *this;
}

std::string UniversalJoint::coordinateName(int k) const {
  return fullName() + "." + std::to_string(index(k) + 1);
}

}  // namespace modyn
