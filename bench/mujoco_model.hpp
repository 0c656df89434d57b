#pragma once
// MuJoCo models of the shared URDFs, for benchmarks (kinematics here, dynamics
// later). MuJoCo's URDF compiler loads the files directly: fixed base (the root
// link is welded to the world), fixed-jointed links fused into their parent
// body (its default for URDF), joint damping, armature and friction loss zero
// (checked at load).
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

namespace modyn::bench {

class MujocoRobot {
 public:
  // Throws std::runtime_error with MuJoCo's message when the file does not load.
  explicit MujocoRobot(const std::string& urdf_path);
  ~MujocoRobot();
  MujocoRobot(const MujocoRobot&) = delete;
  MujocoRobot& operator=(const MujocoRobot&) = delete;

  mjModel* model() const { return m_; }
  mjData* data() const { return d_; }
  const std::string& path() const { return path_; }
  // qpos and dof address of the joint called `joint`; throws when missing.
  int qposOf(const std::string& joint) const;
  int dofOf(const std::string& joint) const;

  // Where the frame of URDF link `link` is in MuJoCo: the body it became or
  // was fused into, and the link frame in that body's frame (R row-major).
  struct LinkFrame {
    int body = 0;
    mjtNum R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    mjtNum p[3] = {0, 0, 0};
  };
  LinkFrame linkFrame(const std::string& link) const;

 private:
  std::string path_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

// World pose of a LinkFrame from d->xpos / d->xmat (after mj_kinematics).
void linkPose(const mjData* d, const MujocoRobot::LinkFrame& f, mjtNum R[9], mjtNum p[3]);

}  // namespace modyn::bench
