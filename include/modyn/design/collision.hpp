#pragma once
// Simple collision geometry for designed robots (docs/design.md#collisions):
// every module is a set of capsules of one radius, derived from its port
// placements (the catalogue has no shapes): a link module is a capsule from
// its module frame's origin to each of its ports (and to the tool point of an
// end effector), a joint module a capsule from its input port through the
// joint origin to its output port. Obstacles are boxes.
#include <string>
#include <vector>

#include "modyn/compile/data.hpp"
#include "modyn/compile/model.hpp"
#include "modyn/design/search_space.hpp"
#include "modyn/design/task.hpp"

namespace modyn::design {

// Distance between the segments [p0, p1] and [q0, q1].
double segmentDistance(const Vector3& p0, const Vector3& p1, const Vector3& q0, const Vector3& q1);
// Distance from the segment [p0, p1] to the box (0 when they intersect).
double segmentBoxDistance(const Vector3& p0, const Vector3& p1, const ObstacleBox& box);

// A capsule between the origins of two frames of a model.
struct CapsuleSegment {
  int frame_a = 0, frame_b = 0;
  int module = 0;  // position of its module along the chain: base 0, j1 1, l1 2, ..., tool 2n
};

// The capsules of the model generated from toAssembly(space, c) (frames
// "base", "base.p1", "j1_mount", "j1_output", "l1", "l1.p1", ...,
// "tool_mount", "tool"). Throws ArgumentError if a frame is missing.
std::vector<CapsuleSegment> designCapsules(const Model& model, const SearchSpace& space,
                                           const Candidate& c);

struct CollisionReport {
  bool collides = false;
  std::string what;        // "module 3 (l1) hits obstacle 2", "modules 1 and 5 touch"
  double clearance = 0.0;  // smallest distance between surfaces found (negative: penetration)
};

// Check the frames placed in `data` (updateFramePlacements run) against the
// obstacles and, with `self`, modules more than two apart along the chain.
CollisionReport checkCollisions(const Model& model, const Data& data,
                                const std::vector<CapsuleSegment>& capsules, double radius,
                                const std::vector<ObstacleBox>& obstacles, bool self);

}  // namespace modyn::design
