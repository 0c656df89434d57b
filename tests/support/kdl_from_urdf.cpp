#include "support/kdl_from_urdf.hpp"

#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

namespace modyn::kdltest {

namespace {

KDL::Vector toKdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

KDL::Frame toKdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    toKdl(p.position));
}

// URDF <inertial> (tensor about the centre of mass, in the inertial frame's
// axes) -> KDL inertia about the link origin in link axes. KDL's
// RigidBodyInertia(m, c, Ic) takes the rotational inertia about the centre of
// mass c, in the axes of the reference frame, and shifts it itself.
KDL::RigidBodyInertia toKdl(const urdf::InertialSharedPtr& in) {
  if (!in) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame F = toKdl(in->origin);
  const double Ic[3][3] = {{in->ixx, in->ixy, in->ixz}, {in->ixy, in->iyy, in->iyz}, {in->ixz, in->iyz, in->izz}};
  double I[3][3] = {};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) I[a][b] += F.M(a, k) * Ic[k][l] * F.M(b, l);
  return KDL::RigidBodyInertia(in->mass, F.p,
                               KDL::RotationalInertia(I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]));
}

KDL::Joint toKdl(const urdf::Joint& j, const KDL::Frame& origin, const std::string& source) {
  const KDL::Vector axis = origin.M * toKdl(j.axis);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(j.name, origin.p, axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(j.name, origin.p, axis, KDL::Joint::TransAxis);
    case urdf::Joint::FIXED:
      return KDL::Joint(j.name, KDL::Joint::Fixed);
    default:
      throw std::runtime_error(source + ": joint '" + j.name +
                               "': only revolute, continuous, prismatic and fixed joints are supported");
  }
}

void addChildren(KDL::Tree& tree, const urdf::Link& link, const std::string& source) {
  for (const urdf::JointSharedPtr& j : link.child_joints) {
    const KDL::Frame origin = toKdl(j->parent_to_joint_origin_transform);
    urdf::LinkSharedPtr child;
    for (const urdf::LinkSharedPtr& c : link.child_links)
      if (c->name == j->child_link_name) child = c;
    if (!child) throw std::runtime_error(source + ": joint '" + j->name + "': child link not found");
    const KDL::Segment seg(child->name, toKdl(*j, origin, source), origin, toKdl(child->inertial));
    if (!tree.addSegment(seg, link.name))
      throw std::runtime_error(source + ": could not add link '" + child->name + "' to the KDL tree");
    addChildren(tree, *child, source);
  }
}

KDL::Tree build(const urdf::ModelInterfaceSharedPtr& model, const std::string& source) {
  if (!model) throw std::runtime_error(source + ": urdfdom could not parse the URDF");
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw std::runtime_error(source + ": URDF has no root link");
  KDL::Tree tree(root->name);
  addChildren(tree, *root, source);
  return tree;
}

}  // namespace

KDL::Tree treeFromUrdfFile(const std::string& path) { return build(urdf::parseURDFFile(path), path); }

KDL::Tree treeFromUrdfString(const std::string& xml, const std::string& source_name) {
  return build(urdf::parseURDF(xml), source_name);
}

std::string rootLinkName(const KDL::Tree& tree) { return tree.getRootSegment()->first; }

KDL::Chain chainBetween(const KDL::Tree& tree, const std::string& root, const std::string& tip) {
  KDL::Chain chain;
  if (!tree.getChain(root, tip, chain))
    throw std::runtime_error("KDL tree has no chain from '" + root + "' to '" + tip + "'");
  return chain;
}

KDL::Chain chainToTip(const KDL::Tree& tree, const std::string& tip) {
  return chainBetween(tree, rootLinkName(tree), tip);
}

std::vector<std::string> chainJointNames(const KDL::Chain& chain) {
  std::vector<std::string> names;
  for (unsigned i = 0; i < chain.getNrOfSegments(); ++i) {
    const KDL::Joint& j = chain.getSegment(i).getJoint();
    if (j.getType() != KDL::Joint::Fixed) names.push_back(j.getName());
  }
  return names;
}

double chainMass(const KDL::Chain& chain) {
  double m = 0.0;
  for (unsigned i = 0; i < chain.getNrOfSegments(); ++i) m += chain.getSegment(i).getInertia().getMass();
  return m;
}

double treeMass(const KDL::Tree& tree) {
  double m = 0.0;
  for (const auto& [name, element] : tree.getSegments()) m += GetTreeElementSegment(element).getInertia().getMass();
  return m;
}

}  // namespace modyn::kdltest
