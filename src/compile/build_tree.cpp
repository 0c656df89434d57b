#include <cmath>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "model_joints.hpp"
#include "modyn/errors.hpp"
#include "modyn/model/assembly.hpp"
#include "phases.hpp"

namespace modyn::detail {

namespace {

ConstraintKind constraintKindOf(CutJoint::Kind k) {
  switch (k) {
    case CutJoint::Kind::Spherical:
      return ConstraintKind::Spherical;
    case CutJoint::Kind::Rigid:
      return ConstraintKind::Rigid;
    case CutJoint::Kind::Revolute:
      return ConstraintKind::Revolute;
    case CutJoint::Kind::Universal:
      return ConstraintKind::Universal;
  }
  return ConstraintKind::Spherical;
}

// |axis1 x axis2| below which a universal joint's unit axes count as parallel.
constexpr double kParallelAxes = 1e-6;

// The compiled kind of a one-coordinate joint component: an axis-aligned kind
// when the axis is +-x, +-y or +-z exactly (the fast kernels), else the general one.
JointType classify(JointKind kind, const Vector3& axis) {
  int aligned = -1;  // coordinate axis the joint axis lies on
  for (int k = 0; k < 3; ++k)
    if (std::abs(axis(k)) == 1.0 && axis((k + 1) % 3) == 0.0 && axis((k + 2) % 3) == 0.0)
      aligned = k;
  switch (kind) {
    case JointKind::Revolute: {
      constexpr JointType kinds[] = {JointType::RevoluteX, JointType::RevoluteY,
                                     JointType::RevoluteZ};
      return aligned >= 0 ? kinds[aligned] : JointType::Revolute;
    }
    case JointKind::Prismatic: {
      constexpr JointType kinds[] = {JointType::PrismaticX, JointType::PrismaticY,
                                     JointType::PrismaticZ};
      return aligned >= 0 ? kinds[aligned] : JointType::Prismatic;
    }
    case JointKind::Screw:
      return JointType::Screw;
  }
  return JointType::Revolute;  // not reached: every kind is listed above
}

// A placement must be a rigid motion: R orthonormal with determinant +1 (to
// 1e-9, the file readers' rule) and p finite. A mirror (determinant -1) is
// named as such.
void checkPlacement(const Component& c, const Transform& T, const std::string& what) {
  const double err = (T.R * T.R.transpose() - Matrix3::Identity()).cwiseAbs().maxCoeff();
  const double det = T.R.determinant();
  if (!T.p.allFinite() || !(err <= 1e-9) || !(det > 0.0)) {
    std::string why =
        !T.p.allFinite() ? "its translation is not finite"
        : !(err <= 1e-9)
            ? "its rotation is not orthonormal (|R R^T - I| = " + std::to_string(err) + ")"
            : "its rotation has determinant " + std::to_string(det) + " (a mirror, not a rotation)";
    throw ModelError(
        c.describe() + ": " + what + " is not a rigid placement: " + why +
            "; give a rotation matrix (orthonormal, determinant +1) and a finite translation",
        c);
  }
}

class TreeBuilder {
 public:
  TreeBuilder(const CompileOptions& o, Model& m) : options_(o), model_(m) {}

  // Rods and dependent joints found in the walk.
  void collectLoops(TreeExtras& out) {
    finishActuatedRods();
    out.rods = rods_;
    out.dependent = dependent_;
    out.assembly = assembly_;
  }

  // Joint::couple settings, by body, once the whole tree is known.
  void collectCouplings(std::vector<PendingCoupling>& out) const {
    for (const auto& [body, joint] : coupled_) {
      const Joint::Coupling& c = joint->coupling();
      auto it = joint_body_.find(c.master);
      if (it == joint_body_.end())
        throw ModelError(
            joint->describe() + " is coupled to " + c.master->describe() +
                ", which is not part of the model (connect it to the base, or uncouple)",
            *joint);
      if (!std::isfinite(c.ratio) || !std::isfinite(c.offset))
        throw ModelError(joint->describe() + ": coupling ratio and offset must be finite", *joint);
      out.push_back({body, it->second, c.ratio, c.offset});
      model_.mimics.push_back(
          {model_.joint_names[body], model_.joint_names[it->second], c.ratio, c.offset});
    }
  }

  void addWorld(Base& base) {
    model_.parent.push_back(-1);
    model_.joint_type.push_back(JointType::Root);
    model_.axis.emplace_back(Vector3::Zero());
    model_.pitch.push_back(0.0);
    model_.placement.push_back(Transform::Identity());
    model_.inertia.push_back(Inertia::Zero());
    model_.nq_joint.push_back(0);
    model_.nv_joint.push_back(0);
    model_.joint_names.emplace_back();
    model_.body_names.push_back(base.fullName());
    model_.limits.push_back({});
    pushDriveDefaults();
    visited_.insert(&base);
    checkPlacement(base, base.placement(), "placement");
    const int node = newNode(-1);
    addFrame(base, 0, base.placement(), FrameKind::Base, node);
    addPlacementParameter(base.fullName(), base.name(), 0, Transform::Identity(), base.placement(),
                          node);
    walk(base.frame_b, 0, base.placement(), node);
    // Depth-first with an explicit stack (deep chains would overflow the call
    // stack, under ASan already at a few hundred joints). A visit records its
    // children in order; they go on the stack reversed, so the first child's
    // subtree is finished before the second child: the same pre-order as a
    // recursive walk, and so the same body and joint order.
    flushChildren();
    while (!stack_.empty()) {
      const Pending p = stack_.back();
      stack_.pop_back();
      visit(*p.in, p.body, p.bodyTin, p.node);
      flushChildren();
    }
  }

  bool visited(const Component* c) const { return visited_.contains(c); }

 private:
  struct Pending {
    Connector* in;
    int body;
    Transform bodyTin;
    int node;  // the node `in` hangs below
  };

  // Children of the component being visited: everything attached to `out`,
  // whose node is `node`.
  void walk(Connector& out, int body, const Transform& bodyTout, int node) {
    for (Connector* child : out.resolve().peers())
      children_.push_back({child, body, bodyTout, node});
  }
  int newNode(int parent) {
    model_.node_parent.push_back(parent);
    return static_cast<int>(model_.node_parent.size()) - 1;
  }
  void flushChildren() {
    stack_.insert(stack_.end(), children_.rbegin(), children_.rend());
    children_.clear();
  }

  void visit(Connector& in, int body, const Transform& bodyTin, int in_node) {
    Component& c = in.owner();
    visited_.insert(&c);
    switch (c.kind()) {
      case ComponentKind::Joint: {
        auto& j = static_cast<Joint&>(c);
        const double n = j.axis().norm();
        if (!(n > 1e-9) || !j.axis().allFinite())
          throw ModelError(j.describe() + ": axis (" + vec(j.axis()) +
                               ") has zero length; give a non-zero direction",
                           j);
        if (j.mode() == JointMode::Dependent && j.coupling().master != nullptr)
          throw ModelError(j.describe() + " is DEPENDENT and coupled to " +
                               j.coupling().master->describe() +
                               "; a joint is either solved by its loop or follows another joint",
                           j);
        if (j.limits().lower > j.limits().upper)
          throw ModelError(j.describe() + ": lower limit " + std::to_string(j.limits().lower) +
                               " is above upper limit " + std::to_string(j.limits().upper),
                           j);
        const Vector3 axis = j.axis() / n;
        const int node = newNode(in_node);
        const int b =
            addBody(c, body, bodyTin, classify(j.jointKind(), axis), axis, j.pitch(), node);
        if (!std::isfinite(j.offset()))
          throw ModelError(j.describe() + ": offset is not finite", j);
        foldOffset(b, j.offset());
        addAxisParameter(c, b, axis, j.offset());
        // An offset of a DEPENDENT joint moves nothing (its loop re-solves), and a
        // coupled joint's is its coupling's offset.
        if (j.mode() != JointMode::Dependent && j.coupling().master == nullptr)
          addOffsetParameter(c, b, j.offset());
        joint_body_[&j] = b;
        if (j.mode() == JointMode::Dependent) dependent_.push_back(b);
        if (j.assembly()) {
          if (!std::isfinite(*j.assembly()))
            throw ModelError(j.describe() + ": assembly value is not finite", j);
          assembly_.push_back({b, *j.assembly()});
        }
        if (j.coupling().master != nullptr) coupled_.emplace_back(b, &j);
        model_.limits.back() = j.limits();
        setDrive(j);
        walk(j.frame_b, b, Transform::Identity(), node);
        break;
      }
      case ComponentKind::FreeFlyer: {
        auto& f = static_cast<FreeFlyerJoint&>(c);
        const int node = newNode(in_node);
        const int b = addBody(c, body, bodyTin, JointType::FreeFlyer, Vector3::Zero(), 0.0, node);
        if (f.mode() == JointMode::Dependent) dependent_.push_back(b);
        walk(f.frame_b, b, Transform::Identity(), node);
        break;
      }
      case ComponentKind::Spherical: {
        auto& s = static_cast<SphericalJoint&>(c);
        const int node = newNode(in_node);
        const int b = addBody(c, body, bodyTin, JointType::Spherical, Vector3::Zero(), 0.0, node);
        if (s.mode() == JointMode::Dependent) dependent_.push_back(b);
        walk(s.frame_b, b, Transform::Identity(), node);
        break;
      }
      case ComponentKind::Universal:
        visitUniversal(static_cast<UniversalJoint&>(c), body, bodyTin, in_node);
        break;
      case ComponentKind::ActuatedRod:
        visitActuatedRod(static_cast<ActuatedRod&>(c),
                         &in == &static_cast<ActuatedRod&>(c).frame_a1, body, bodyTin, in_node);
        break;
      case ComponentKind::FixedJoint: {
        auto& f = static_cast<FixedJoint&>(c);
        checkPlacement(c, f.placement(), "placement");
        const Transform T = bodyTin * f.placement();
        const int node = newNode(in_node);
        addFrame(c, body, T, FrameKind::Other, node);
        addPlacementParameter(c.fullName(), c.name(), body, bodyTin, f.placement(), node);
        walk(f.frame_b, body, T, node);
        break;
      }
      case ComponentKind::Link: {
        auto& l = static_cast<Link&>(c);
        checkPlacement(c, l.placement(), "placement");
        for (const auto& p : l.ports())
          checkPlacement(c, p.placement, "port '" + p.connector->name() + "'");
        addMass(c, l.massProperties(), body, bodyTin);
        nameBody(c, body);
        const Transform T = bodyTin * l.placement();
        const int node = newNode(in_node);
        addFrame(c, body, T, FrameKind::Link, node);
        addPlacementParameter(c.fullName(), c.name(), body, bodyTin, l.placement(), node);
        walk(l.frame_b, body, T, node);
        for (const auto& p : l.ports()) {
          const Transform Tp = bodyTin * p.placement;
          const int port_node = newNode(in_node);
          const std::string port = c.fullName() + "." + p.connector->name();
          if (!c.name().empty()) {
            addNamedFrame(port, body, Tp, FrameKind::Port, port_node);
            addPlacementParameter(port, c.name(), body, bodyTin, p.placement, port_node);
          }
          walk(*p.connector, body, Tp, port_node);
        }
        break;
      }
      case ComponentKind::Body: {
        auto& bd = static_cast<Body&>(c);
        addMass(c, bd.massProperties(), body, bodyTin);
        nameBody(c, body);
        addFrame(c, body, bodyTin, FrameKind::Body, in_node);
        break;
      }
      case ComponentKind::Spring: {
        auto& sp = static_cast<Spring&>(c);
        if (!(sp.stiffness() >= 0.0) || !(sp.restLength() >= 0.0) || !(sp.damping() >= 0.0))
          throw ModelError(
              c.describe() + ": stiffness, rest length and damping must be finite and >= 0", c);
        auto [it, fresh] = spring_index_.try_emplace(&c, model_.springs.size());
        if (fresh)
          model_.springs.push_back(SpringElement{c.fullName(), 0, 0, Vector3::Zero(),
                                                 Vector3::Zero(), sp.stiffness(), sp.restLength(),
                                                 sp.damping()});
        SpringElement& e = model_.springs[it->second];
        (&in == &sp.frame_a1 ? e.body_a : e.body_b) = body;
        (&in == &sp.frame_a1 ? e.point_a : e.point_b) = bodyTin.p;
        break;
      }
      case ComponentKind::ExternalLoad: {
        auto& l = static_cast<ExternalLoad&>(c);
        if (!l.force().allFinite() || !l.torque().allFinite())
          throw ModelError(c.describe() + ": force and torque must be finite", c);
        model_.loads.push_back(LoadElement{c.fullName(), body, bodyTin, l.force(), l.torque(),
                                           l.axes() == ExternalLoad::Axes::World});
        addFrame(c, body, bodyTin, FrameKind::Other, in_node);
        break;
      }
      case ComponentKind::ConnectingRod: {
        auto& rod = static_cast<ConnectingRod&>(c);
        if (!std::isfinite(rod.length()) || !(rod.mass() >= 0.0) || !std::isfinite(rod.mass()))
          throw ModelError(
              c.describe() +
                  ": length must be finite (<= 0: taken from the initial configuration) "
                  "and mass finite and >= 0",
              c);
        addLoopEnd(c, ConstraintKind::Distance, rod.length(), rod.mass(), &in == &rod.frame_a1,
                   body, bodyTin, in_node);
        break;
      }
      case ComponentKind::CutJoint: {
        auto& cut = static_cast<CutJoint&>(c);
        addLoopEnd(c, constraintKindOf(cut.cutKind()), 0.0, 0.0, &in == &cut.frame_a1, body,
                   bodyTin, in_node);
        break;
      }
      case ComponentKind::Base:
      case ComponentKind::Assembly:
        throw ModelError(c.describe() + " cannot be a child of another component", c);
    }
  }

  // One end of a loop-closing element (the first end seen creates its record;
  // a named rod's, its mass and length as parameters).
  void addLoopEnd(Component& c, ConstraintKind kind, double length, double mass, bool end_a,
                  int body, const Transform& bodyTin, int in_node) {
    const std::string end_frame =
        c.name().empty() ? "" : c.fullName() + (end_a ? ".frame_a1" : ".frame_a2");
    addLoopEnd(c, c.describe(), c.fullName(), kind, length, mass, end_a, body, bodyTin, in_node,
               end_frame);
  }
  // The same for element `name` of component `c` (`c`'s only one), with a frame
  // `end_frame` at this end unless it is "".
  void addLoopEnd(Component& c, const std::string& what, const std::string& name,
                  ConstraintKind kind, double length, double mass, bool end_a, int body,
                  const Transform& bodyTin, int in_node, const std::string& end_frame) {
    auto [it, fresh] = rod_index_.try_emplace(&c, rods_.size());
    if (fresh) {
      PendingRod r;
      r.what = what;
      r.name = name;
      r.kind = kind;
      r.length = length;
      r.mass = mass;
      rods_.push_back(r);
      if (kind == ConstraintKind::Distance && !c.name().empty()) {
        // Its loop is known after the loop analysis (setUpLoops).
        model_.mass_components.push_back(MassComponent{c.fullName(), -1, Transform::Identity(),
                                                       mass, Vector3::Zero(), Matrix3::Zero(),
                                                       static_cast<int>(it->second)});
        ComponentParameter p;
        p.component = c.fullName();
        p.kind = ComponentParameterKind::Length;
        p.loop = static_cast<int>(it->second);
        addParameter(std::move(p), {".length"});
      }
    }
    PendingRod& r = rods_[it->second];
    (end_a ? r.body_a : r.body_b) = body;
    (end_a ? r.point_a : r.point_b) = bodyTin.p;
    (end_a ? r.rot_a : r.rot_b) = bodyTin.R;
    (end_a ? r.node_a : r.node_b) = in_node;
    if (!end_frame.empty()) addNamedFrame(end_frame, body, bodyTin, FrameKind::Other, in_node);
  }

  // A universal joint: two revolute joints "<name>.1" and "<name>.2", the
  // massless cross "<name>.cross" between them.
  void visitUniversal(UniversalJoint& u, int body, const Transform& bodyTin, int in_node) {
    Vector3 axes[2];
    for (int k = 1; k <= 2; ++k) {
      const Vector3& a = u.axis(k);
      const double n = a.norm();
      if (!(n > 1e-9) || !a.allFinite())
        throw ModelError(u.describe() + ": axis" + std::to_string(k) + " (" + vec(a) +
                             ") has zero length; give a non-zero direction",
                         u);
      axes[k - 1] = a / n;
      const JointLimits& l = u.limits(k);
      if (l.lower > l.upper)
        throw ModelError(u.describe() + ": axis " + std::to_string(k) + " lower limit " +
                             std::to_string(l.lower) + " is above its upper limit " +
                             std::to_string(l.upper),
                         u);
      if (u.assembly(k) && !std::isfinite(*u.assembly(k)))
        throw ModelError(
            u.describe() + ": assembly value of axis " + std::to_string(k) + " is not finite", u);
    }
    // Parallel axes would leave one direction of turning out and make the
    // two angles one (a singular joint everywhere).
    if (axes[0].cross(axes[1]).norm() < kParallelAxes)
      throw ModelError(u.describe() + ": axis1 (" + vec(u.axis(1)) + ") and axis2 (" +
                           vec(u.axis(2)) +
                           ") are parallel; a universal joint turns about two axes that are not "
                           "(typically perpendicular ones)",
                       u);
    const bool named = !u.name().empty();
    if (named) reserveName(u.fullName(), "");
    int b = body, node = in_node;
    Transform T = bodyTin;
    for (int k = 1; k <= 2; ++k) {
      const std::string name = u.coordinateName(k);
      node = newNode(node);
      b = addBody(name, named, u.describe() + " (its coordinate " + std::to_string(k) + ")", b, T,
                  classify(JointKind::Revolute, axes[k - 1]), axes[k - 1], 0.0, node);
      if (named) addAxisParameter(name, b, axes[k - 1]);
      if (u.mode() == JointMode::Dependent) dependent_.push_back(b);
      if (u.assembly(k)) assembly_.push_back({b, *u.assembly(k)});
      model_.limits.back() = u.limits(k);
      body_named_[b - 1] = k == 1;  // the cross keeps its name; frame_b's body takes a link's
      T = Transform::Identity();
      if (k == 1) {
        model_.body_names[b] = u.crossName();
        // A link frame names the cross where it is written out (URDF's intermediate link).
        if (named)
          addNamedFrame(u.crossName(), b, T, FrameKind::Link, node, u.describe() + " (its cross)");
      }
    }
    walk(u.frame_b, b, Transform::Identity(), node);
  }

  // An actuated rod, entered through frame_a1 (the universal joint
  // "<name>.u1", "<name>.u2", the length "<name>" and the cut's end on the
  // piston) or frame_a2 (the cut's other end).
  void visitActuatedRod(ActuatedRod& r, bool end_a1, int body, const Transform& bodyTin,
                        int in_node) {
    const std::string name = r.fullName();
    const bool named = !r.name().empty();
    const std::string what = "the spherical cut '" + name + ".cut' of " + r.describe();
    auto [slot, fresh] = rod_ends_index_.try_emplace(&r, rod_ends_.size());
    if (fresh) rod_ends_.push_back(ActuatedRodEnds{&r});
    ActuatedRodEnds& ends = rod_ends_[slot->second];
    if (!end_a1) {
      ends.body_b = body;
      ends.b = bodyTin.p;
      addLoopEnd(r, what, name + ".cut", ConstraintKind::Spherical, 0.0, 0.0, false, body, bodyTin,
                 in_node, named ? name + ".frame_a2" : "");
      return;
    }
    const JointLimits& l = r.limits();
    if (l.lower > l.upper)
      throw ModelError(r.describe() + ": lower length limit " + std::to_string(l.lower) +
                           " is above the upper limit " + std::to_string(l.upper),
                       r);
    if (r.assembly() && !std::isfinite(*r.assembly()))
      throw ModelError(r.describe() + ": assembly length is not finite", r);
    ends.body_a = body;
    ends.a = bodyTin.p;
    if (named) addNamedFrame(name + ".frame_a1", body, bodyTin, FrameKind::Other, in_node);
    const std::string who = r.describe();
    const int n1 = newNode(in_node);
    const int cross = addBody(name + ".u1", named, who + " (its universal angle 1)", body, bodyTin,
                              JointType::RevoluteX, Vector3::UnitX(), 0.0, n1);
    const int n2 = newNode(n1);
    const int cylinder =
        addBody(name + ".u2", named, who + " (its universal angle 2)", cross, Transform::Identity(),
                JointType::RevoluteY, Vector3::UnitY(), 0.0, n2);
    const int n3 = newNode(n2);
    const int piston = addBody(name, named, "", cylinder, Transform::Identity(),
                               JointType::PrismaticZ, Vector3::UnitZ(), 0.0, n3);
    if (!std::isfinite(r.offset())) throw ModelError(r.describe() + ": offset is not finite", r);
    foldOffset(piston, r.offset());
    if (r.mode() != JointMode::Dependent) addOffsetParameter(r, piston, r.offset());
    dependent_.push_back(cross);
    dependent_.push_back(cylinder);
    if (r.mode() == JointMode::Dependent) dependent_.push_back(piston);
    if (r.assembly()) assembly_.push_back({piston, *r.assembly()});
    ends.piston = piston;
    ends.has_assembly = r.assembly().has_value();
    model_.limits.back() = l;
    const char* parts[3] = {".cross", ".cylinder", ".piston"};
    const int bodies[3] = {cross, cylinder, piston};
    for (int k = 0; k < 3; ++k) {
      model_.body_names[bodies[k]] = name + parts[k];
      body_named_[bodies[k] - 1] = true;
    }
    addMass(r, name + ".cylinder", r.cylinder(), cylinder, Transform::Identity());
    addMass(r, name + ".piston", r.piston(), piston, Transform::Identity());
    addLoopEnd(r, what, name + ".cut", ConstraintKind::Spherical, 0.0, 0.0, true, piston,
               Transform::Identity(), n3, "");
  }

  // After the walk: an actuated rod needs two bodies, and its length not
  // given is the distance between its ends at the assembly configuration
  // (every other joint at its assembly value: the ends' bodies do not move
  // with the rod's own joints).
  void finishActuatedRods() {
    std::vector<Transform> pose;
    for (const ActuatedRodEnds& e : rod_ends_) {
      if (e.body_a == e.body_b)
        throw ModelError(e.rod->describe() +
                             ": frame_a1 and frame_a2 are on the same rigid body '" +
                             model_.body_names[e.body_a] +
                             "'; an actuated rod joins two bodies that move relative to each "
                             "other",
                         *e.rod);
      if (e.has_assembly) continue;
      if (pose.empty()) pose = assemblyPoses();
      const double length = (pose[e.body_b].act(e.b) - pose[e.body_a].act(e.a)).norm();
      assembly_.push_back({e.piston, length - e.rod->offset()});  // the coordinate
    }
  }
  std::vector<Transform> assemblyPoses() const {
    const int n = static_cast<int>(model_.parent.size());
    std::vector<double> value(n, 0.0);
    for (const PendingAssembly& a : assembly_) value[a.body] = a.value;
    for (const auto& [b, joint] : coupled_)  // a mimic joint follows its master there
      if (auto it = joint_body_.find(joint->coupling().master); it != joint_body_.end())
        value[b] = joint->coupling().ratio * value[it->second] + joint->coupling().offset;
    std::vector<Transform> pose(n, Transform::Identity());
    for (int i = 1; i < n; ++i) {
      double q[7] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0};  // free-flyer: origin, identity
      const double* qi = q;
      if (model_.joint_type[i] == JointType::Spherical)
        qi = q + 3;  // identity quaternion
      else if (model_.nq_joint[i] == 1)
        q[0] = value[i];
      Transform X;
      jointPlacement(model_, i, qi, X);
      pose[i] = pose[model_.parent[i]] * X;
    }
    return pose;
  }

  int addBody(Component& c, int parent, const Transform& placement, JointType type,
              const Vector3& axis, double pitch, int node) {
    return addBody(c.fullName(), !c.name().empty(), "", parent, placement, type, axis, pitch, node);
  }
  // A body named `name` (and its joint), with a joint frame of that name when
  // `frame`; `generated_by` as for addNamedFrame.
  int addBody(const std::string& name, bool frame, const std::string& generated_by, int parent,
              const Transform& placement, JointType type, const Vector3& axis, double pitch,
              int node) {
    const int b = static_cast<int>(model_.parent.size());
    model_.parent.push_back(parent);
    model_.joint_type.push_back(type);
    model_.axis.push_back(axis);
    model_.pitch.push_back(pitch);
    model_.placement.push_back(placement);
    model_.inertia.push_back(Inertia::Zero());
    model_.nq_joint.push_back(nqOf(type));
    model_.nv_joint.push_back(nvOf(type));
    model_.joint_names.push_back(name);
    model_.body_names.push_back(name);
    model_.limits.push_back({});
    pushDriveDefaults();
    body_named_.push_back(false);
    if (frame) addNamedFrame(name, b, Transform::Identity(), FrameKind::Joint, node, generated_by);
    return b;
  }

  void pushDriveDefaults() {
    model_.armature.push_back(0.0);
    model_.gear_ratio.push_back(1.0);
    model_.damping.push_back(0.0);
    model_.coulomb.push_back(0.0);
    model_.stiffness.push_back(0.0);
    model_.rest.push_back(0.0);
  }

  void setDrive(const Joint& j) {
    const Gear& g = j.gear();
    const JointSpring& sp = j.spring();
    if (!std::isfinite(g.ratio) || g.ratio == 0.0)
      throw ModelError(
          j.describe() + ": gear ratio " + std::to_string(g.ratio) + " must be finite and non-zero",
          j);
    if (!(g.rotor_inertia >= 0.0) || !(g.viscous >= 0.0) || !(g.coulomb >= 0.0) ||
        !std::isfinite(g.rotor_inertia) || !std::isfinite(g.viscous) || !std::isfinite(g.coulomb))
      throw ModelError(
          j.describe() + ": rotor inertia and friction coefficients must be finite and >= 0", j);
    if (!(sp.stiffness >= 0.0) || !(sp.damping >= 0.0) || !std::isfinite(sp.stiffness) ||
        !std::isfinite(sp.damping) || !std::isfinite(sp.rest))
      throw ModelError(j.describe() + ": spring stiffness and damping must be finite and >= 0", j);
    model_.armature.back() = g.ratio * g.ratio * g.rotor_inertia;
    model_.gear_ratio.back() = g.ratio;
    model_.damping.back() = g.viscous + sp.damping;
    model_.coulomb.back() = g.coulomb;
    model_.stiffness.back() = sp.stiffness;
    model_.rest.back() = sp.rest;
  }

  void nameBody(const Component& c, int body) {
    if (body == 0 || c.name().empty()) return;
    if (!body_named_[body - 1]) {
      model_.body_names[body] = c.fullName();
      body_named_[body - 1] = true;
    }
  }

  void addMass(const Component& c, const MassProperties& mp, int body, const Transform& bodyTin) {
    addMass(c, c.fullName(), mp, body, bodyTin);
  }
  // Mass `name` of component `c` (named: a mass component).
  void addMass(const Component& c, const std::string& name, const MassProperties& mp, int body,
               const Transform& bodyTin) {
    const std::string what = name == c.fullName() ? c.describe() : c.describe() + " '" + name + "'";
    if (!std::isfinite(mp.mass) || mp.mass < 0.0 || !mp.com.allFinite())
      throw ModelError(what + ": mass " + std::to_string(mp.mass) +
                           " kg is invalid; a mass must be finite and >= 0",
                       c);
    const std::string problem = checkInertia(mp.mass, mp.inertia);
    if (!problem.empty()) {
      const std::string msg = what + ": " + problem;
      if (options_.inertia == InertiaCheck::Reject) throw ModelError(msg, c);
      model_.warnings.push_back(msg);
    }
    if (!c.name().empty())
      model_.mass_components.push_back(
          MassComponent{name, body, bodyTin, mp.mass, mp.com, mp.inertia});
    if (mp.mass == 0.0 && mp.inertia.isZero(0.0)) return;
    model_.inertia[body] =
        model_.inertia[body] + Inertia(mp.mass, mp.com, mp.inertia).transformed(bodyTin);
  }

  void addFrame(const Component& c, int body, const Transform& T, FrameKind kind, int node) {
    if (c.name().empty()) return;
    addNamedFrame(c.fullName(), body, T, kind, node);
  }
  // `generated_by` describes the component whose name `name` is derived from
  // ("" when `name` is a component's own or a port's), for a clear message when
  // another component has it too.
  void addNamedFrame(const std::string& name, int body, const Transform& T, FrameKind kind,
                     int node, const std::string& generated_by = "") {
    reserveName(name, generated_by);
    model_.frames.push_back(Frame{name, body, T, kind, node});
  }
  void reserveName(const std::string& name, const std::string& generated_by) {
    if (!frame_names_.insert(name).second) {
      auto g = generated_.find(name);
      const std::string& by = g != generated_.end() ? g->second : generated_by;
      if (!by.empty())
        throw ModelError("the name '" + name + "' is taken twice: " + by +
                             " gives it to a part of the model, and another component or frame "
                             "has it too; rename one of them",
                         ElementKind::Frame, name);
      throw ModelError(
          "two components are named '" + name + "'; names of components must be unique",
          ElementKind::Frame, name);
    }
    if (!generated_by.empty()) generated_.emplace(name, generated_by);
  }

  // Parameters per named component (Model::component_parameters), with one
  // column name per suffix.
  void addParameter(ComponentParameter p, std::initializer_list<const char*> suffixes) {
    p.col = static_cast<int>(model_.component_parameter_names.size());
    for (const char* s : suffixes) model_.component_parameter_names.push_back(p.component + s);
    model_.component_parameters.push_back(std::move(p));
  }
  void addPlacementParameter(const std::string& name, const std::string& own_name, int body,
                             const Transform& frame_a, const Transform& placement, int node) {
    if (own_name.empty()) return;
    ComponentParameter p;
    p.component = name;
    p.body = body;
    p.frame_a = frame_a;
    p.placement = placement;
    p.node = node;
    addParameter(std::move(p), {".x", ".y", ".z", ".rx", ".ry", ".rz"});
  }
  // The two directions an axis can turn to: the coordinate axis least aligned
  // with it, made orthogonal to it, and their cross product.
  // A joint offset moves the joint by q + offset: its placement becomes
  // placement * X_J(offset), so the algorithms never see it.
  void foldOffset(int body, double offset) {
    if (offset == 0.0) return;
    Transform X;
    jointPlacement(model_, body, &offset, X);
    model_.placement[body] = X;
  }
  void addOffsetParameter(const Component& c, int body, double offset) {
    if (c.name().empty()) return;
    ComponentParameter p;
    p.component = c.fullName();
    p.kind = ComponentParameterKind::Offset;
    p.body = body;
    p.offset = offset;
    addParameter(std::move(p), {".offset"});
  }
  void addAxisParameter(const Component& c, int body, const Vector3& axis, double offset = 0.0) {
    if (!c.name().empty()) addAxisParameter(c.fullName(), body, axis, offset);
  }
  void addAxisParameter(const std::string& component, int body, const Vector3& axis,
                        double offset = 0.0) {
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(axis(i)) < std::abs(axis(k))) k = i;
    ComponentParameter p;
    p.component = component;
    p.kind = ComponentParameterKind::Axis;
    p.body = body;
    p.u1 = (Vector3::Unit(k) - axis(k) * axis).normalized();
    p.u2 = axis.cross(p.u1);
    p.offset = offset;
    addParameter(std::move(p), {".axis1", ".axis2"});
  }

  static std::string vec(const Vector3& v) {
    return std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z());
  }

  const CompileOptions& options_;
  Model& model_;
  std::unordered_set<const Component*> visited_;
  std::vector<Pending> stack_;     // components still to visit, next on top
  std::vector<Pending> children_;  // children found by the current visit, in order
  std::unordered_map<const Joint*, int> joint_body_;   // body of each one-coordinate joint
  std::vector<std::pair<int, const Joint*>> coupled_;  // joints with Joint::couple set, by body
  std::vector<int> dependent_;                         // bodies of DEPENDENT joints
  std::vector<PendingAssembly> assembly_;              // Joint::setAssembly values
  std::vector<PendingRod> rods_;
  std::unordered_map<const Component*, size_t> rod_index_;
  std::unordered_set<std::string> frame_names_;
  std::unordered_map<std::string, std::string> generated_;  // derived names: who made them
  std::vector<bool> body_named_;
  struct ActuatedRodEnds {
    const ActuatedRod* rod = nullptr;
    int body_a = -1, body_b = -1, piston = -1;
    Vector3 a = Vector3::Zero(), b = Vector3::Zero();  // the centres in their bodies
    bool has_assembly = false;
  };
  std::vector<ActuatedRodEnds> rod_ends_;  // in the order met
  std::unordered_map<const Component*, size_t> rod_ends_index_;
  std::unordered_map<const Component*, size_t> spring_index_;
};

// A component not reached from the base while every A connector has one
// parent lies on (or hangs below) a cycle: follow parents until one repeats.
[[noreturn]] void reportCycle(Component* start) {
  std::vector<Component*> chain;
  std::unordered_map<Component*, size_t> pos;
  Component* c = start;
  while (pos.find(c) == pos.end()) {
    pos[c] = chain.size();
    chain.push_back(c);
    Connector* a = nullptr;
    for (Connector* k : c->connectors())
      if (k->side() == ConnectorSide::A && !k->peers().empty()) a = k;
    c = &a->peers().front()->owner();
  }
  std::string path;
  for (size_t i = pos[c]; i < chain.size(); ++i)
    path.append("'").append(chain[i]->fullName()).append("' <- ");
  path.append("'").append(c->fullName()).append("'");
  throw ModelError("kinematic cycle " + path +
                       " is not closed by a connecting rod or a cut joint; a component's frame_a "
                       "must lead back to the "
                       "base",
                   *c);
}

}  // namespace

void buildTree(Base& base, const std::vector<Component*>& components, const CompileOptions& options,
               Model& model, TreeExtras& extras) {
  TreeBuilder builder(options, model);
  builder.addWorld(base);
  for (Component* c : components)
    if (!builder.visited(c)) reportCycle(c);
  builder.collectCouplings(extras.couplings);
  builder.collectLoops(extras);
}

}  // namespace modyn::detail
