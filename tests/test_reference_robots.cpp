// The shipped robots, loaded through loadUrdf, against the reference values in
// ../shared/robots/reference/*.json (computed with Pinocchio 3.7.0): joint order,
// end-effector pose and world-aligned Jacobian for every state, to 1e-9.
// (tau_rnea, mass_matrix and aba_ddq belong to the dynamics tests.)
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

VectorX toVector(const nlohmann::json& a) {
  VectorX v(static_cast<Eigen::Index>(a.size()));
  for (size_t i = 0; i < a.size(); ++i) v(static_cast<Eigen::Index>(i)) = a[i].get<double>();
  return v;
}

// Row-major flat array to a rows x cols matrix.
MatrixX toMatrix(const nlohmann::json& a, Eigen::Index rows, Eigen::Index cols) {
  EXPECT_EQ(a.size(), static_cast<size_t>(rows * cols));
  MatrixX m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c) m(r, c) = a[static_cast<size_t>(r * cols + c)].get<double>();
  return m;
}

class ReferenceRobot : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceRobot, JointOrderPoseAndJacobian) {
  const std::string robot = GetParam();
  const nlohmann::json ref = readJson(test::sharedPath("robots/reference/" + robot + ".json"));
  auto m = loadUrdf(test::sharedPath("robots/" + robot + ".urdf"));
  const Model& model = m->model();

  const auto names = ref["joint_names"].get<std::vector<std::string>>();
  ASSERT_EQ(model.jointNamesInOrder(), names);
  ASSERT_EQ(model.nq, ref["dof"].get<int>());
  ASSERT_EQ(model.nv, ref["dof"].get<int>());

  const int ee = model.frameId(ref["end_effector_link"].get<std::string>());
  EXPECT_EQ(model.frames[ee].kind, FrameKind::Link);
  Data data(model);
  const auto& states = ref["states"];
  ASSERT_EQ(states.size(), 20u);
  for (size_t s = 0; s < states.size(); ++s) {
    const VectorX q = toVector(states[s]["q"]);
    ASSERT_EQ(q.size(), model.nq);
    forwardKinematics(model, data, q);
    updateFramePlacements(model, data);
    const Matrix4 pose_ref = toMatrix(states[s]["ee_pose"], 4, 4);
    EXPECT_LT(test::maxAbsDiff(data.oMf[ee].matrix(), pose_ref), 1e-9) << robot << " state " << s;

    const MatrixX J_ref = toMatrix(states[s]["ee_jacobian"], 6, model.nv);
    const Matrix6X& J = computeFrameJacobian(model, data, q, ee);  // world-aligned is the default
    EXPECT_LT(test::maxAbsDiff(J, J_ref), 1e-9) << robot << " state " << s;
    // The partial kinematics agrees with the full one.
    EXPECT_LT(test::maxAbsDiff(framePlacement(model, data, q, ee).matrix(), pose_ref), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Shared, ReferenceRobot,
                         ::testing::Values("ur5", "panda", "iiwa14", "solo12", "romeo_small"),
                         [](const auto& info) { return info.param; });

// The reference joint order of romeo_small (whose file lists joints out of tree
// order) is depth-first with children in byte order of their joint names; check
// that rule explicitly on the loaded tree, independently of the reference list.
TEST(ReferenceRobot, RomeoOrderIsDepthFirstByJointName) {
  auto m = loadUrdf(test::sharedPath("robots/romeo_small.urdf"));
  const Model& model = m->model();
  // Depth-first: each body's parent comes before it and every subtree is contiguous.
  for (int b = 1; b < model.nbodies; ++b) {
    EXPECT_LT(model.parent[b], b);
    const int p = model.parent[b];
    for (int c = p + 1; c < b; ++c) {
      // bodies between the parent and b are in the subtree of an earlier sibling of b
      int a = c;
      while (model.parent[a] != p) a = model.parent[a];
      EXPECT_LT(a, b);
    }
  }
  // Among siblings whose joints hang directly from the same link, names ascend.
  EXPECT_LT(model.jointId("LHipYaw"), model.jointId("RHipYaw"));
  EXPECT_LT(model.jointId("RHipYaw"), model.jointId("TrunkYaw"));
  EXPECT_LT(model.jointId("LShoulderPitch"), model.jointId("NeckYaw"));
  EXPECT_LT(model.jointId("NeckYaw"), model.jointId("RShoulderPitch"));
}

}  // namespace
