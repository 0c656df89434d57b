#include "modyn/algorithms/kinematics.hpp"

#include <cmath>

#include "closure/tree_coordinates.hpp"
#include "compile/model_joints.hpp"
#include "compile/support_path.hpp"

namespace modyn {

// The inputs are checked for NaN and infinity at every algorithm's entry (a
// pass over nq + nv numbers), so that no result is NaN because an input was:
// "q[3] is nan" instead.
void detail::throwNotFinite(ConstVectorRef x, const char* what) {
  Eigen::Index k = 0;
  while (k + 1 < x.size() && std::isfinite(x(k))) ++k;
  throw ArgumentError(std::string(what) + "[" + std::to_string(k) + "] is " + std::to_string(x(k)) +
                      "; the algorithms take finite numbers only");
}

void detail::throwBadSize(const Model& model, Eigen::Index size, Eigen::Index expected,
                          const char* what) {
  throw ArgumentError(std::string(what) + " has " + std::to_string(size) + " entries; model '" +
                      model.name + "' takes " + std::to_string(expected));
}

void detail::throwForeignData(const Model& model) {
  throw ArgumentError("the Data passed with model '" + model.name +
                      "' was made for another model, or for this one before it was re-initialised; "
                      "make a new one with Data(model)");
}

void detail::throwBadFrame(const Model& model, int frame, const char* who) {
  throw ArgumentError(std::string(who) + ": frame index " + std::to_string(frame) +
                      " is out of range; model '" + model.name + "' has frames 0.." +
                      std::to_string(static_cast<int>(model.frames.size()) - 1) +
                      " (Model::frameId finds one by name)");
}

void acceptClosure(const Model& model, Data& data) {
  checkData(model, data);
  detail::acceptClosureReference(data);
}

void forwardKinematics(const Model& model, Data& data, ConstVectorRef q) {
  checkData(model, data);
  checkConfiguration(model, q);
  const detail::TreeRef qt = detail::treeConfiguration(model, data, q);
  data.oMi[0] = Transform::Identity();
  for (int i = 1; i < model.nbodies; ++i) {
    detail::jointPlacement(model, i, qt.data() + model.idx_q[i], data.liMi[i]);
    const Transform& P = data.oMi[model.parent[i]];
    data.oMi[i].R.noalias() = P.R * data.liMi[i].R;
    data.oMi[i].p.noalias() = P.R * data.liMi[i].p;
    data.oMi[i].p += P.p;
  }
}

void forwardKinematics(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v) {
  checkVelocity(model, v);
  forwardKinematics(model, data, q);
  const detail::TreeRef vt = detail::treeVelocity(model, data, v);
  data.v[0] = Motion::Zero();
  for (int i = 1; i < model.nbodies; ++i) {
    data.v[i] = actInv(data.liMi[i], data.v[model.parent[i]]) +
                detail::jointMotion(model, i, vt.data() + model.idx_v[i]);
  }
}

void forwardKinematics(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef v,
                       ConstVectorRef a) {
  checkVelocity(model, a, "a");
  forwardKinematics(model, data, q, v);
  const detail::TreeRef vt = detail::treeVelocity(model, data, v);
  const detail::TreeRef at = detail::treeAcceleration(model, data, a);
  data.a[0] = Motion::Zero();
  for (int i = 1; i < model.nbodies; ++i) {
    const Motion vj = detail::jointMotion(model, i, vt.data() + model.idx_v[i]);
    data.a[i] = actInv(data.liMi[i], data.a[model.parent[i]]) +
                detail::jointMotion(model, i, at.data() + model.idx_v[i]) + data.v[i].cross(vj);
  }
}

void updateFramePlacements(const Model& model, Data& data) {
  checkData(model, data);
  for (size_t f = 0; f < model.frames.size(); ++f)
    data.oMf[f] = data.oMi[model.frames[f].body] * model.frames[f].placement;
}

const Transform& updateFramePlacement(const Model& model, Data& data, int frame) {
  checkData(model, data);
  checkFrame(model, frame, "updateFramePlacement");
  const Frame& f = model.frames[frame];
  data.oMf[frame] = data.oMi[f.body] * f.placement;
  return data.oMf[frame];
}

const Transform& framePlacement(const Model& model, Data& data, ConstVectorRef q, int frame) {
  checkData(model, data);
  checkFrame(model, frame, "framePlacement");
  checkConfiguration(model, q);
  const int body = model.frames[frame].body;
  const detail::TreeRef qt = detail::treeConfigurationFor(model, data, q, body);
  data.oMi[0] = Transform::Identity();
  for (const int i : detail::supportRootFirst(model, data, body)) {
    detail::jointPlacement(model, i, qt.data() + model.idx_q[i], data.liMi[i]);
    const Transform& P = data.oMi[model.parent[i]];
    data.oMi[i].R.noalias() = P.R * data.liMi[i].R;
    data.oMi[i].p.noalias() = P.R * data.liMi[i].p;
    data.oMi[i].p += P.p;
  }
  return updateFramePlacement(model, data, frame);
}

namespace {
// Express a frame-local motion (at the frame origin, frame axes) as asked.
Motion express(const Transform& oMf, const Motion& local, ReferenceFrame rf) {
  switch (rf) {
    case ReferenceFrame::Local:
      return local;
    case ReferenceFrame::WorldAligned:
      return Motion(oMf.R * local.v, oMf.R * local.w);
    case ReferenceFrame::World:
      return act(oMf, local);
  }
  return local;
}
}  // namespace

Motion frameVelocity(const Model& model, const Data& data, int frame, ReferenceFrame rf) {
  checkData(model, data);
  checkFrame(model, frame, "frameVelocity");
  const Frame& f = model.frames[frame];
  const Transform oMf = data.oMi[f.body] * f.placement;
  return express(oMf, actInv(f.placement, data.v[f.body]), rf);
}

Motion frameAcceleration(const Model& model, const Data& data, int frame, ReferenceFrame rf) {
  checkData(model, data);
  checkFrame(model, frame, "frameAcceleration");
  const Frame& f = model.frames[frame];
  const Transform oMf = data.oMi[f.body] * f.placement;
  return express(oMf, actInv(f.placement, data.a[f.body]), rf);
}

Motion frameClassicalAcceleration(const Model& model, const Data& data, int frame,
                                  ReferenceFrame rf) {
  checkData(model, data);
  checkFrame(model, frame, "frameClassicalAcceleration");
  if (rf == ReferenceFrame::World)
    throw ArgumentError(
        "frameClassicalAcceleration: the classical acceleration is defined at the "
        "frame origin; use WorldAligned or Local");
  const Frame& f = model.frames[frame];
  const Transform oMf = data.oMi[f.body] * f.placement;
  const Motion vf = actInv(f.placement, data.v[f.body]);
  Motion af = actInv(f.placement, data.a[f.body]);
  af.v += vf.w.cross(vf.v);
  return express(oMf, af, rf);
}

}  // namespace modyn
