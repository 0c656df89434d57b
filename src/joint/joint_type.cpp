#include "modyn/joint/joint_type.hpp"

namespace modyn {

const char* toString(JointType t) {
  switch (t) {
    case JointType::Root:
      return "root";
    case JointType::RevoluteX:
      return "revolute-x";
    case JointType::RevoluteY:
      return "revolute-y";
    case JointType::RevoluteZ:
      return "revolute-z";
    case JointType::Revolute:
      return "revolute";
    case JointType::PrismaticX:
      return "prismatic-x";
    case JointType::PrismaticY:
      return "prismatic-y";
    case JointType::PrismaticZ:
      return "prismatic-z";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Screw:
      return "screw";
    case JointType::FreeFlyer:
      return "free-flyer";
    case JointType::Spherical:
      return "spherical";
  }
  return "?";
}

const char* toString(JointFamily f) {
  switch (f) {
    case JointFamily::None:
      return "none";
    case JointFamily::Revolute:
      return "revolute";
    case JointFamily::Prismatic:
      return "prismatic";
    case JointFamily::Screw:
      return "screw";
    case JointFamily::Free:
      return "free";
    case JointFamily::Spherical:
      return "spherical";
  }
  return "?";
}

}  // namespace modyn
