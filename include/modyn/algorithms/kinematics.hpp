#pragma once
// Forward kinematics: poses, velocities and accelerations of bodies and frames.
// Free functions over (const Model&, Data&, inputs); nothing allocates.
#include "modyn/compile/data.hpp"

namespace modyn {

// How a frame's velocity, acceleration or Jacobian is expressed.
enum class ReferenceFrame {
  WorldAligned,  // at the frame origin, in world axes (the default)
  Local,         // at the frame origin, in the frame's own axes
  World          // spatial: at the world origin, in world axes
};

// Poses of all bodies. Reads q; fills data.liMi, data.oMi.
void forwardKinematics(const Model& model, Data& data, ConstVectorRef q);
// ... and body twists. Also fills data.v.
void forwardKinematics(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v);
// ... and body spatial accelerations (without gravity). Also fills data.a.
void forwardKinematics(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                       ConstVectorRef a);

// World poses of all frames from data.oMi. Fills data.oMf.
void updateFramePlacements(const Model& model, Data& data);
// World pose of one frame from data.oMi. Fills data.oMf[frame].
const Transform& updateFramePlacement(const Model& model, Data& data, int frame);

// Partial forward kinematics: the pose of one frame, touching only the bodies
// on its path from the base (their data.liMi, data.oMi, and data.oMf[frame]).
const Transform& framePlacement(const Model& model, Data& data, ConstVectorRef q, int frame);

// Velocity of a frame (after forwardKinematics with q, v).
Motion frameVelocity(const Model& model, const Data& data, int frame,
                     ReferenceFrame rf = ReferenceFrame::WorldAligned);
// Spatial acceleration of a frame (after forwardKinematics with q, v, a).
Motion frameAcceleration(const Model& model, const Data& data, int frame,
                         ReferenceFrame rf = ReferenceFrame::WorldAligned);
// Classical acceleration: second derivative of the frame origin's position and
// the angular acceleration. WorldAligned or Local only.
Motion frameClassicalAcceleration(const Model& model, const Data& data, int frame,
                                  ReferenceFrame rf = ReferenceFrame::WorldAligned);

// Closed loops solved numerically start Newton's method from a reference
// configuration (Data::closure), the model's assembly configuration in a new
// Data, so that results depend on the inputs alone. This makes the
// configuration last evaluated with `data` the reference: call it along a
// trajectory (the Simulator does, after every step) to follow the branch the
// loops are on by continuity. A no-op without numeric loops.
void acceptClosure(const Model& model, Data& data);

// Checks shared by the algorithms; each throws ArgumentError naming the input.
// They run at every algorithm's entry, so the passing case is inline (a
// compare, or a pass over the numbers) and only the message is out of line.
namespace detail {
[[noreturn]] void throwBadSize(const Model& model, Eigen::Index size, Eigen::Index expected,
                               const char* what);
[[noreturn]] void throwNotFinite(ConstVectorRef x, const char* what);
[[noreturn]] void throwForeignData(const Model& model);
[[noreturn]] void throwBadFrame(const Model& model, int frame, const char* who);
}  // namespace detail

// Size of q (nq), finite entries.
inline void checkConfiguration(const Model& model, ConstVectorRef q) {
  if (q.size() != model.nq) [[unlikely]]
    detail::throwBadSize(model, q.size(), model.nq, "q");
  if (!q.allFinite()) [[unlikely]]
    detail::throwNotFinite(q, "q");
}
// Size of a velocity-sized vector (nv), finite entries.
inline void checkVelocity(const Model& model, ConstVectorRef v, const char* what = "v") {
  if (v.size() != model.nv) [[unlikely]]
    detail::throwBadSize(model, v.size(), model.nv, what);
  if (!v.allFinite()) [[unlikely]]
    detail::throwNotFinite(v, what);
}
// data was made for this model (Data(model)), not another one or the model
// before a re-initialisation; one integer compare.
inline void checkData(const Model& model, const Data& data) {
  if (data.model_id != model.id) [[unlikely]]
    detail::throwForeignData(model);
}
// A frame index in 0 .. frames.size()-1.
inline void checkFrame(const Model& model, int frame, const char* who) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size())) [[unlikely]]
    detail::throwBadFrame(model, frame, who);
}

}  // namespace modyn
