// What the viewer draws (include/modyn/io/viewer.hpp): every pose computed
// here by forwardKinematics, loops closed by modyn, so the page composes or
// looks up transforms and never evaluates a joint itself.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>

#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/point_cloud.hpp"
#include "modyn/io/trajectory_csv.hpp"
#include "modyn/io/viewer.hpp"

namespace modyn {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Box with the inertia's principal moments: I1 = m (b^2 + c^2) / 12, ...
// A moment that breaks the triangle inequality (lenient models) gives a
// thin side instead of an imaginary one; sides are kept within [thinnest,
// longest] (placeholder inertias, as in the common UR5 URDF, give a metre-wide
// box for a 10 cm wrist).
ViewerShape inertiaBox(const Inertia& inertia, double thinnest, double longest) {
  Eigen::SelfAdjointEigenSolver<Matrix3> eig(inertia.I_com);
  const Vector3& I = eig.eigenvalues();
  Matrix3 R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  ViewerShape box;
  box.kind = ViewerShape::Kind::Box;
  box.placement = Transform(R, inertia.com);
  for (int k = 0; k < 3; ++k) {
    const double sq = 6.0 * (I.sum() - 2.0 * I(k)) / inertia.mass;
    box.size(k) = std::clamp(std::sqrt(std::max(0.0, sq)), thinnest, std::max(thinnest, longest));
  }
  return box;
}

bool isOneCoordinate(const Model& model, int body) {
  const JointFamily f = family(model.joint_type[static_cast<std::size_t>(body)]);
  return f == JointFamily::Revolute || f == JointFamily::Prismatic || f == JointFamily::Screw;
}

// The slider's range: the joint's limits, else +-pi (an angle) or +-1 m.
void sliderRange(const Model& model, int body, ViewerSlider& s) {
  const JointLimits& l = model.limits[static_cast<std::size_t>(body)];
  const double half =
      family(model.joint_type[static_cast<std::size_t>(body)]) == JointFamily::Prismatic ? 1.0
                                                                                         : kPi;
  s.lower = std::isfinite(l.lower) ? l.lower : -half;
  s.upper = std::isfinite(l.upper) ? l.upper : half;
  if (!(s.upper > s.lower)) s.upper = s.lower;  // a joint locked by its limits
}

double sampleValue(const ViewerSlider& s, int k) {
  return s.samples < 2 ? s.lower
                       : s.lower + (s.upper - s.lower) * k / static_cast<double>(s.samples - 1);
}

// Sweeps one joint from the base configuration up and then down, each
// direction continuing from the last closed sample (acceptClosure), so the
// loops stay on the base configuration's branch; a sample where they do not
// close ends its direction.
void sweepWithLoops(const Model& model, const VectorX& base, ViewerSlider& s) {
  s.world.assign(static_cast<std::size_t>(s.samples), ViewerPoses{});
  s.closed.assign(static_cast<std::size_t>(s.samples), 0);
  int start = 0;
  for (int k = 1; k < s.samples; ++k)
    if (std::abs(sampleValue(s, k) - s.base) < std::abs(sampleValue(s, start) - s.base)) start = k;
  for (const int step : {+1, -1}) {
    Data data(model);
    forwardKinematics(model, data, base);
    acceptClosure(model, data);
    VectorX q = base;
    for (int k = step > 0 ? start : start - 1; k >= 0 && k < s.samples; k += step) {
      q(s.q_index) = sampleValue(s, k);
      try {
        forwardKinematics(model, data, q);
      } catch (const Error&) {
        break;  // ClosureError, or a singular closure: the rest of this side is out of reach
      }
      acceptClosure(model, data);
      s.world[static_cast<std::size_t>(k)] = data.oMi;
      s.closed[static_cast<std::size_t>(k)] = 1;
    }
  }
}

void addSliders(const Model& model, const VectorX& base, const ViewerOptions& options,
                ViewerScene& scene) {
  Data data(model);
  for (int i = 1; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (model.idx_v[ui] >= model.nv || !isOneCoordinate(model, i)) continue;
    ViewerSlider s;
    s.joint = model.joint_names[ui];
    s.body = i;
    s.q_index = model.idx_q[ui];
    s.base = base(s.q_index);
    sliderRange(model, i, s);
    if (scene.loops) {
      s.samples = std::max(2, options.loop_samples);
      sweepWithLoops(model, base, s);
    } else {
      s.samples = std::max(2, options.tree_samples);
      s.bodies.push_back(i);
      for (const JointCoupling& c : model.couplings)
        if (c.master == i) s.bodies.push_back(c.body);
      VectorX q = base;
      for (int k = 0; k < s.samples; ++k) {
        q(s.q_index) = sampleValue(s, k);
        forwardKinematics(model, data, q);
        std::vector<Transform> local;
        for (const int b : s.bodies) local.push_back(data.liMi[static_cast<std::size_t>(b)]);
        s.local.push_back(std::move(local));
      }
    }
    scene.sliders.push_back(std::move(s));
  }
}

void addDerivedShapes(const Model& model, ViewerScene& scene) {
  const double thinnest = 0.02 * scene.scale;
  // Each body's own size: its farthest child joint or link frame.
  std::vector<double> extent(static_cast<std::size_t>(model.nbodies), 0.0);
  for (int c = 1; c < model.nbodies; ++c) {
    double& e = extent[static_cast<std::size_t>(model.parent[static_cast<std::size_t>(c)])];
    e = std::max(e, model.placement[static_cast<std::size_t>(c)].p.norm());
  }
  for (const Frame& f : model.frames) {
    double& e = extent[static_cast<std::size_t>(f.body)];
    if (f.kind == FrameKind::Link) e = std::max(e, f.placement.p.norm());
  }
  for (int i = 0; i < model.nbodies; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (scene.has_visuals[ui]) continue;
    const double longest =
        std::min(0.3 * scene.scale, std::max(0.08 * scene.scale, 1.5 * extent[ui]));
    const Inertia& inertia = model.inertia[ui];
    if (inertia.mass > 0.0) scene.shapes[ui].push_back(inertiaBox(inertia, thinnest, longest));
  }
  // Capsules to the link frames fixed to a body (a tool flange, a link after a
  // fixed joint); the joint origins are joined by the page's bones.
  for (const Frame& f : model.frames) {
    const auto ui = static_cast<std::size_t>(f.body);
    if (scene.has_visuals[ui] || f.kind != FrameKind::Link || f.placement.p.norm() < 1e-9) continue;
    ViewerShape c;
    c.kind = ViewerShape::Kind::Capsule;
    c.end = f.placement.p;
    c.size = Vector3(scene.scale * 0.015, 0, 0);
    scene.shapes[ui].push_back(c);
  }
}

void addVisuals(const Model& model, const std::string& urdf_path, ViewerScene& scene) {
  std::map<std::string, const Frame*> link_frames;
  for (const Frame& f : model.frames)
    if (f.kind == FrameKind::Link || f.kind == FrameKind::Base) link_frames.emplace(f.name, &f);
  for (UrdfVisual& v : readUrdfVisuals(urdf_path, scene.warnings)) {
    const auto it = link_frames.find(v.link);
    if (it == link_frames.end()) {
      scene.warnings.push_back(urdf_path + ": link '" + v.link +
                               "' has a <visual> but no frame in the model; not drawn");
      continue;
    }
    const auto body = static_cast<std::size_t>(it->second->body);
    v.shape.placement = it->second->placement * v.shape.placement;
    scene.shapes[body].push_back(std::move(v.shape));
    scene.has_visuals[body] = 1;
  }
}

}  // namespace

ViewerScene buildViewerScene(const Model& model, const ViewerOptions& options) {
  ViewerScene scene;
  scene.name = model.name;
  scene.loops = !model.loops.empty();
  scene.body_names = model.body_names;
  scene.parent = model.parent;
  const auto nb = static_cast<std::size_t>(model.nbodies);
  scene.shapes.assign(nb, {});
  scene.has_visuals.assign(nb, 0);
  // Default: the assembly configuration, where compile() closed the loops
  // (the neutral one without loops), as the Simulator's.
  if (options.q.size() != 0)
    scene.q = options.q;
  else if (model.assembly_q_tree.size() == model.nq_tree)
    scene.q = model.assembly_q_tree.head(model.nq);
  else
    scene.q = neutralConfiguration(model);
  if (scene.q.size() != model.nq)
    throw ArgumentError("viewer: the configuration has " + std::to_string(scene.q.size()) +
                        " entries, model '" + model.name +
                        "' has nq = " + std::to_string(model.nq));
  Data data(model);
  forwardKinematics(model, data, scene.q);
  scene.base = data.oMi;
  scene.base_local = data.liMi;

  // The model's extent at the base configuration sizes the capsules, the
  // frame triads and the camera.
  Vector3 lo = Vector3::Zero(), hi = Vector3::Zero();
  updateFramePlacements(model, data);
  for (const Transform& T : data.oMi) lo = lo.cwiseMin(T.p), hi = hi.cwiseMax(T.p);
  for (const Transform& T : data.oMf) lo = lo.cwiseMin(T.p), hi = hi.cwiseMax(T.p);
  scene.scale = std::max(0.1, (hi - lo).norm());

  for (const Frame& f : model.frames) scene.frames.push_back({f.name, f.body, f.placement});
  for (int i = 1; i < model.nbodies; ++i)
    if (isOneCoordinate(model, i))
      scene.axes.push_back(
          {model.joint_names[static_cast<std::size_t>(i)], i,
           model.axis[static_cast<std::size_t>(i)],
           family(model.joint_type[static_cast<std::size_t>(i)]) == JointFamily::Prismatic});
  for (const LoopClosure& l : model.loops)
    scene.loops_drawn.push_back(
        {l.rod, toString(l.kind), l.body_a, l.body_b, l.point_a, l.point_b});

  if (!options.urdf_path.empty()) addVisuals(model, options.urdf_path, scene);
  addDerivedShapes(model, scene);
  addSliders(model, scene.q, options, scene);

  TrajectorySamples samples;
  if (!options.trajectory_path.empty()) {
    samples = readTrajectoryCsv(model, options.trajectory_path);
  } else {
    if (options.trajectory_t.size() != options.trajectory_q.size())
      throw ArgumentError("viewer: " + std::to_string(options.trajectory_t.size()) +
                          " trajectory times for " + std::to_string(options.trajectory_q.size()) +
                          " configurations");
    samples.t = options.trajectory_t;
    samples.q = options.trajectory_q;
    for (std::size_t k = 0; k < samples.q.size(); ++k) {
      if (samples.q[k].size() != model.nq)
        throw ArgumentError("viewer: trajectory configuration " + std::to_string(k) + " has " +
                            std::to_string(samples.q[k].size()) +
                            " entries, nq = " + std::to_string(model.nq));
      if (!std::isfinite(samples.t[k]) || (k > 0 && samples.t[k] < samples.t[k - 1]))
        throw ArgumentError("viewer: trajectory time " + std::to_string(k) +
                            " is not finite or before the previous one");
    }
  }
  const std::string source =
      options.trajectory_path.empty() ? std::string("trajectory") : options.trajectory_path;
  if (!samples.t.empty()) {
    Data follow(model);
    for (std::size_t k = 0; k < samples.t.size(); ++k) {
      try {
        forwardKinematics(model, follow, samples.q[k]);
      } catch (const Error& e) {
        throw Error(source + ": sample " + std::to_string(k) +
                    " (t = " + std::to_string(samples.t[k]) + "): " + e.what());
      }
      acceptClosure(model, follow);  // the next row continues on this branch, as the simulation did
      scene.times.push_back(samples.t[k]);
      scene.trajectory.push_back(follow.oMi);
    }
  }
  if (!options.points_path.empty()) scene.points = readPointCloudPly(options.points_path);
  return scene;
}

}  // namespace modyn
