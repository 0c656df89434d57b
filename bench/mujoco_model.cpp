#include "mujoco_model.hpp"

#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

namespace modyn::bench {

MujocoRobot::MujocoRobot(const std::string& urdf_path) : path_(urdf_path) {
  char error[1000] = "";
  m_ = mj_loadXML(urdf_path.c_str(), nullptr, error, sizeof error);
  if (m_ == nullptr) throw std::runtime_error(urdf_path + ": MuJoCo could not load it: " + error);
  for (int k = 0; k < m_->nv; ++k)
    if (m_->dof_armature[k] != 0 || m_->dof_damping[k] != 0 || m_->dof_frictionloss[k] != 0) {
      mj_deleteModel(m_);
      throw std::runtime_error(urdf_path + ": MuJoCo model has armature, damping or friction loss");
    }
  d_ = mj_makeData(m_);
}

MujocoRobot::~MujocoRobot() {
  if (d_ != nullptr) mj_deleteData(d_);
  if (m_ != nullptr) mj_deleteModel(m_);
}

int MujocoRobot::qposOf(const std::string& joint) const {
  const int j = mj_name2id(m_, mjOBJ_JOINT, joint.c_str());
  if (j < 0) throw std::runtime_error(path_ + ": MuJoCo model has no joint '" + joint + "'");
  return m_->jnt_qposadr[j];
}

int MujocoRobot::dofOf(const std::string& joint) const {
  const int j = mj_name2id(m_, mjOBJ_JOINT, joint.c_str());
  if (j < 0) throw std::runtime_error(path_ + ": MuJoCo model has no joint '" + joint + "'");
  return m_->jnt_dofadr[j];
}

namespace {
// Row-major rotation matrix of a urdfdom pose.
void rotation(const urdf::Pose& pose, mjtNum R[9]) {
  const mjtNum quat[4] = {pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z};
  mju_quat2Mat(R, quat);
}
}  // namespace

MujocoRobot::LinkFrame MujocoRobot::linkFrame(const std::string& link) const {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path_);
  if (!urdf) throw std::runtime_error(path_ + ": urdfdom could not parse it");
  urdf::LinkConstSharedPtr l = urdf->getLink(link);
  if (!l) throw std::runtime_error(path_ + ": no link '" + link + "'");
  LinkFrame f;
  // Walk up fused (fixed-jointed) links, composing their joint origins:
  // body_T_link = origin_1 * ... * origin_n.
  while (mj_name2id(m_, mjOBJ_BODY, l->name.c_str()) < 0) {
    const urdf::JointSharedPtr j = l->parent_joint;
    if (!j || j->type != urdf::Joint::FIXED)
      throw std::runtime_error(path_ + ": link '" + l->name + "' is neither a MuJoCo body nor fixed to one");
    mjtNum Rj[9], R[9], p[3];
    rotation(j->parent_to_joint_origin_transform, Rj);
    const mjtNum pj[3] = {j->parent_to_joint_origin_transform.position.x,
                          j->parent_to_joint_origin_transform.position.y,
                          j->parent_to_joint_origin_transform.position.z};
    mju_mulMatMat(R, Rj, f.R, 3, 3, 3);
    mju_mulMatVec(p, Rj, f.p, 3, 3);
    mju_addTo3(p, pj);
    mju_copy(f.R, R, 9);
    mju_copy3(f.p, p);
    l = urdf->getLink(j->parent_link_name);
    // The root link is welded to the world body.
    if (!l->parent_joint && mj_name2id(m_, mjOBJ_BODY, l->name.c_str()) < 0) {
      f.body = 0;
      return f;
    }
  }
  f.body = mj_name2id(m_, mjOBJ_BODY, l->name.c_str());
  return f;
}

void linkPose(const mjData* d, const MujocoRobot::LinkFrame& f, mjtNum R[9], mjtNum p[3]) {
  const mjtNum* xmat = d->xmat + 9 * f.body;
  mju_mulMatMat(R, xmat, f.R, 3, 3, 3);
  mju_mulMatVec(p, xmat, f.p, 3, 3);
  mju_addTo3(p, d->xpos + 3 * f.body);
}

}  // namespace modyn::bench
