#pragma once
// The joint kinds of a compiled model and the facts every layer needs about
// them. This is the bottom of the joint layer: compile and evaluate both read
// a joint kind only through it and through src/joint/. Every switch over
// JointType here and there lists each kind and has no `default:`, and the
// build turns -Wswitch into an error, so a new kind fails to compile wherever
// it is not handled yet (docs/architecture.md, "Adding a joint kind").
#include <cstdint>

#include "modyn/math/types.hpp"

namespace modyn {

// Joint motion of each body. The axis-aligned revolute and prismatic kinds
// carry the axis sign in JointModel::axis.
enum class JointType : std::uint8_t {
  Root,  // body 0, the world
  RevoluteX,
  RevoluteY,
  RevoluteZ,
  Revolute,  // general unit axis
  PrismaticX,
  PrismaticY,
  PrismaticZ,
  Prismatic,  // general unit axis
  Screw,
  FreeFlyer,
  Spherical  // ball joint: unit quaternion (x y z w) of the child in the parent
};

// The family of motion a kind belongs to: what its coordinate means.
enum class JointFamily : std::uint8_t {
  None,       // the world: no motion
  Revolute,   // one angle about the axis (rad)
  Prismatic,  // one displacement along the axis (m)
  Screw,      // one angle about the axis with `pitch` m of travel per rad
  Free,       // position (3) and unit quaternion (x y z w) of a floating body
  Spherical   // unit quaternion (x y z w) of the child; rates: its angular velocity (3)
};

constexpr JointFamily family(JointType t) {
  switch (t) {
    case JointType::Root:
      return JointFamily::None;
    case JointType::RevoluteX:
    case JointType::RevoluteY:
    case JointType::RevoluteZ:
    case JointType::Revolute:
      return JointFamily::Revolute;
    case JointType::PrismaticX:
    case JointType::PrismaticY:
    case JointType::PrismaticZ:
    case JointType::Prismatic:
      return JointFamily::Prismatic;
    case JointType::Screw:
      return JointFamily::Screw;
    case JointType::FreeFlyer:
      return JointFamily::Free;
    case JointType::Spherical:
      return JointFamily::Spherical;
  }
  return JointFamily::None;  // not reached: every kind is listed above
}

// Entries of the joint in q and in v.
constexpr int nqOf(JointFamily f) {
  switch (f) {
    case JointFamily::None:
      return 0;
    case JointFamily::Revolute:
    case JointFamily::Prismatic:
    case JointFamily::Screw:
      return 1;
    case JointFamily::Free:
      return 7;
    case JointFamily::Spherical:
      return 4;
  }
  return 0;
}
constexpr int nvOf(JointFamily f) {
  switch (f) {
    case JointFamily::None:
      return 0;
    case JointFamily::Revolute:
    case JointFamily::Prismatic:
    case JointFamily::Screw:
      return 1;
    case JointFamily::Free:
      return 6;
    case JointFamily::Spherical:
      return 3;
  }
  return 0;
}
constexpr int nqOf(JointType t) {
  return nqOf(family(t));
}
constexpr int nvOf(JointType t) {
  return nvOf(family(t));
}
// The largest nv of any kind (fixed-size workspaces of the multi-coordinate path).
inline constexpr int kMaxJointNv = 6;

constexpr bool isRevolute(JointType t) {
  return family(t) == JointFamily::Revolute;
}
constexpr bool isPrismatic(JointType t) {
  return family(t) == JointFamily::Prismatic;
}
// One coordinate that is its own rate (q and v entries are the same number):
// the kinds that gears, springs, friction, couplings and loops act on.
constexpr bool isScalar(JointType t) {
  return nqOf(t) == 1 && nvOf(t) == 1;
}
// The coordinate is an angle (periodic; sampled over a turn when unlimited).
constexpr bool isAngular(JointType t) {
  return family(t) == JointFamily::Revolute || family(t) == JointFamily::Screw;
}

const char* toString(JointType t);
const char* toString(JointFamily f);

// A compiled joint: its kind, unit axis (joint frame) and pitch (screws, m/rad).
struct JointModel {
  JointType type = JointType::Root;
  Vector3 axis = Vector3::Zero();
  double pitch = 0.0;
};

}  // namespace modyn
