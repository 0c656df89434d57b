#include <cmath>
#include <unordered_map>
#include <unordered_set>
#include <vector>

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
  void collectLoops(TreeExtras& out) const {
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
        addAxisParameter(c, b, axis);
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
    auto [it, fresh] = rod_index_.try_emplace(&c, rods_.size());
    if (fresh) {
      PendingRod r;
      r.what = c.describe();
      r.name = c.fullName();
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
    if (!c.name().empty())
      addNamedFrame(c.fullName() + (end_a ? ".frame_a1" : ".frame_a2"), body, bodyTin,
                    FrameKind::Other, in_node);
  }

  int addBody(Component& c, int parent, const Transform& placement, JointType type,
              const Vector3& axis, double pitch, int node) {
    const int b = static_cast<int>(model_.parent.size());
    model_.parent.push_back(parent);
    model_.joint_type.push_back(type);
    model_.axis.push_back(axis);
    model_.pitch.push_back(pitch);
    model_.placement.push_back(placement);
    model_.inertia.push_back(Inertia::Zero());
    model_.nq_joint.push_back(nqOf(type));
    model_.nv_joint.push_back(nvOf(type));
    model_.joint_names.push_back(c.fullName());
    model_.body_names.push_back(c.fullName());
    model_.limits.push_back({});
    pushDriveDefaults();
    body_named_.push_back(false);
    addFrame(c, b, Transform::Identity(), FrameKind::Joint, node);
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
    if (!std::isfinite(mp.mass) || mp.mass < 0.0 || !mp.com.allFinite())
      throw ModelError(c.describe() + ": mass " + std::to_string(mp.mass) +
                           " kg is invalid; a mass must be finite and >= 0",
                       c);
    const std::string problem = checkInertia(mp.mass, mp.inertia);
    if (!problem.empty()) {
      const std::string msg = c.describe() + ": " + problem;
      if (options_.inertia == InertiaCheck::Reject) throw ModelError(msg, c);
      model_.warnings.push_back(msg);
    }
    if (!c.name().empty())
      model_.mass_components.push_back(
          MassComponent{c.fullName(), body, bodyTin, mp.mass, mp.com, mp.inertia});
    if (mp.mass == 0.0 && mp.inertia.isZero(0.0)) return;
    model_.inertia[body] =
        model_.inertia[body] + Inertia(mp.mass, mp.com, mp.inertia).transformed(bodyTin);
  }

  void addFrame(const Component& c, int body, const Transform& T, FrameKind kind, int node) {
    if (c.name().empty()) return;
    addNamedFrame(c.fullName(), body, T, kind, node);
  }
  void addNamedFrame(const std::string& name, int body, const Transform& T, FrameKind kind,
                     int node) {
    if (!frame_names_.insert(name).second)
      throw ModelError(
          "two components are named '" + name + "'; names of components must be unique",
          ElementKind::Frame, name);
    model_.frames.push_back(Frame{name, body, T, kind, node});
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
  void addAxisParameter(const Component& c, int body, const Vector3& axis) {
    if (c.name().empty()) return;
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(axis(i)) < std::abs(axis(k))) k = i;
    ComponentParameter p;
    p.component = c.fullName();
    p.kind = ComponentParameterKind::Axis;
    p.body = body;
    p.u1 = (Vector3::Unit(k) - axis(k) * axis).normalized();
    p.u2 = axis.cross(p.u1);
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
  std::vector<bool> body_named_;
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
