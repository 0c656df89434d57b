// Workspaces of poses (poseWorkspace) against closed forms:
//  - the 3-RRR's constant-orientation workspace (the platform not turned):
//    the platform centres where every leg reaches its joint with its crank
//    within limits, from the closed-form inverse kinematics of each leg
//    (tests/support/three_rrr_geometry.hpp) on a fine grid, the piece around
//    home; its area to 1 % at the default resolution, closer as it doubles;
//  - a planar 3R arm's positions with the tool along +x (the 2R annulus
//    shifted by the last link), and along both +x and +y (two shifted
//    annuli's intersection), against the annuli's membership on a fine grid;
//  - bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "modyn/analysis/pose_workspace.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/load.hpp"
#include "modyn/io/yaml_model.hpp"
#include "support/sanitizers.hpp"
#include "support/test_models.hpp"
#include "support/three_rrr_geometry.hpp"

using namespace modyn;

namespace {

// The 3-RRR with its crank limits at +-0.7 rad: the constant-orientation
// workspace is then bounded by the crank limits and the legs' reach, without
// a singular configuration inside (checked below).
std::unique_ptr<Manipulator> poseWorkspaceThreeRrr() {
  std::ifstream f(test::sourcePath("models/three_rrr.yaml"));
  std::stringstream s;
  s << f.rdbuf();
  std::string text = s.str();
  for (std::size_t at = text.find("lower: -1.2, upper: 1.2"); at != std::string::npos;
       at = text.find("lower: -1.2, upper: 1.2"))
    text.replace(at, 23, "lower: -0.7, upper: 0.7");
  return loadYamlString(text, {}, "three_rrr_0.7.yaml");
}

// The closed form's area: cells of h on a square of side 0.6 m whose centre
// the legs reach with the cranks within 0.7 rad, flood-filled from the
// centre's cell (the piece around home), and the least |det| of the
// platform's constraint rows there over its value at home.
double threeRrrReferenceArea(double h, double& least_det_ratio) {
  const test::ThreeRrrGeometry g;
  const int n = static_cast<int>(std::lround(0.6 / h));
  auto centre = [&](int i) { return -0.3 + (i + 0.5) * h; };
  std::vector<char> in(static_cast<std::size_t>(n) * n, 0), seen(in.size(), 0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      Vector3 theta;
      in[static_cast<std::size_t>(i) * n + j] =
          g.inverse(Vector3(centre(i), centre(j), 0.0), theta) && theta.cwiseAbs().maxCoeff() <= 0.7
              ? 1
              : 0;
    }
  Vector3 theta0;
  g.inverse(Vector3::Zero(), theta0);
  const double det0 = g.platformDeterminant(Vector3::Zero(), theta0);
  least_det_ratio = 1.0;
  std::vector<int> stack{(n / 2) * n + n / 2};
  seen[static_cast<std::size_t>(stack[0])] = 1;
  std::size_t count = 0;
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    ++count;
    const int i = c / n, j = c % n;
    Vector3 theta;
    g.inverse(Vector3(centre(i), centre(j), 0.0), theta);
    least_det_ratio = std::min(
        least_det_ratio, g.platformDeterminant(Vector3(centre(i), centre(j), 0.0), theta) / det0);
    const int di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
    for (int t = 0; t < 4; ++t) {
      const int a = i + di[t], b = j + dj[t];
      if (a < 0 || b < 0 || a >= n || b >= n) continue;
      const auto k = static_cast<std::size_t>(a) * n + b;
      if (in[k] != 0 && seen[k] == 0) {
        seen[k] = 1;
        stack.push_back(a * n + b);
      }
    }
  }
  return static_cast<double>(count) * h * h;
}

}  // namespace

TEST(PoseWorkspace, ThreeRrrConstantOrientationAreaIsTheClosedForm) {
  double least_det = 0.0;
  // (1 mm and 0.5 mm cells: 1.8 million closed-form solves, seconds under
  // the sanitizers.)
  const double fine = threeRrrReferenceArea(0.001, least_det);
  const double finer = threeRrrReferenceArea(0.0005, least_det);
  // The reference itself: converged to well under the 1 % asked of modyn,
  // and no singular configuration inside (the determinant keeps its sign).
  ASSERT_NEAR(fine, finer, 1e-3 * finer);
  ASSERT_GT(least_det, 0.0);
  const auto robot = poseWorkspaceThreeRrr();
  PoseWorkspaceOptions o;
  o.orientations = {Matrix3::Identity()};
  // (Under the sanitizers, where a solve takes 100 times longer: fewer
  // samples of the position workspace, and the convergence to M = 32.)
  o.samples = test::releaseOr<std::size_t>(o.samples, 30'000);
  const PoseWorkspaceResult r = poseWorkspace(robot->model(), "platform", o);
  EXPECT_EQ(r.dimension, 2);
  EXPECT_EQ(r.volume, 0.0);
  EXPECT_NEAR(r.area, finer, 0.01 * finer) << "cells " << r.cells << " solves " << r.solves;
  // Converging as the resolution doubles: a cell is counted by its centre, so
  // only cells on the boundary can be wrong; their area halves with each
  // doubling, and the error stays under it.
  double bound_last = std::numeric_limits<double>::infinity();
  o.samples = 30'000;  // enough for the cells to search at these resolutions
  for (int m : {16, 32, 64}) {
    if (test::kUnderSanitizers && m > 32) break;
    o.resolution = m;
    const PoseWorkspaceResult rm = poseWorkspace(robot->model(), "platform", o);
    const double bound = static_cast<double>(rm.grid.boundaryCells()) * rm.grid.cell * rm.grid.cell;
    std::printf(
        "3-RRR constant orientation, M = %d: %.6f m^2 (reference %.6f, error %.2e, bound %.2e), "
        "%zu solves, %.2f s\n",
        m, rm.area, finer, std::abs(rm.area - finer), bound, rm.solves, rm.seconds);
    EXPECT_LE(std::abs(rm.area - finer), bound);
    EXPECT_LT(bound, 0.6 * bound_last);
    bound_last = bound;
  }
}

TEST(PoseWorkspace, ThreeRArmReachesShiftedAnnuli) {
  // A planar 3R arm (0.5, 0.3, 0.1 m): with the tool along u, its wrist (the
  // tool less 0.1 u) anywhere in the 2R annulus 0.2 <= r <= 0.8; so the tool
  // reaches that annulus shifted by 0.1 u.
  const auto robot = loadYamlString(R"(name: planar_3r
components:
  - {name: base, type: base}
  - {name: j1, type: revolute, axis: z}
  - {name: l1, type: link, placement: {xyz: [0.5, 0, 0]}, mass: 1, inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}}
  - {name: j2, type: revolute, axis: z}
  - {name: l2, type: link, placement: {xyz: [0.3, 0, 0]}, mass: 1, inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}}
  - {name: j3, type: revolute, axis: z}
  - {name: l3, type: link, placement: {xyz: [0.1, 0, 0]}, mass: 1, inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01}}
connect:
  - [base, j1, l1, j2, l2, j3, l3]
)",
                                    {}, "planar_3r.yaml");
  const Matrix3 along_y =
      Eigen::AngleAxisd(std::numbers::pi / 2, Vector3::UnitZ()).toRotationMatrix();
  auto inAnnulus = [](const Eigen::Vector2d& p) { return p.norm() >= 0.2 && p.norm() <= 0.8; };
  // The closed form's areas on a 0.5 mm grid: one annulus, two shifted ones.
  const double h = 0.0005;
  double both = 0.0;
  for (double x = -1.0 + h / 2; x < 1.0; x += h)
    for (double y = -1.0 + h / 2; y < 1.0; y += h)
      if (inAnnulus({x - 0.1, y}) && inAnnulus({x, y - 0.1})) both += h * h;
  const double one = std::numbers::pi * (0.8 * 0.8 - 0.2 * 0.2);
  PoseWorkspaceOptions o;
  o.orientations = {Matrix3::Identity()};
  const PoseWorkspaceResult r = poseWorkspace(robot->model(), "l3", o);
  EXPECT_EQ(r.dimension, 2);
  EXPECT_NEAR(r.area, one, 0.01 * one) << r.cells << " cells, " << r.solves << " solves";
  o.orientations = {Matrix3::Identity(), along_y};
  const PoseWorkspaceResult r2 = poseWorkspace(robot->model(), "l3", o);
  EXPECT_NEAR(r2.area, both, 0.01 * both) << r2.cells << " cells";
  ASSERT_EQ(r2.cells_per_orientation.size(), 2u);
  EXPECT_NEAR(static_cast<double>(r2.cells_per_orientation[1]), static_cast<double>(r.cells),
              0.01 * r.cells);
  // An orientation out of the plane: reached nowhere, an empty result.
  o.orientations = {Eigen::AngleAxisd(0.3, Vector3::UnitX()).toRotationMatrix()};
  const PoseWorkspaceResult none = poseWorkspace(robot->model(), "l3", o);
  EXPECT_EQ(none.cells, 0u);
  EXPECT_EQ(none.area, 0.0);
}

TEST(PoseWorkspace, OrientationConeSpreadsWithinItsHalfAngle) {
  const Matrix3 centre = Eigen::AngleAxisd(0.4, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  const std::vector<Matrix3> cone = orientationCone(centre, 0.5, 20);
  ASSERT_EQ(cone.size(), 20u);
  double widest = 0.0;
  for (const Matrix3& R : cone) {
    EXPECT_LT((R.transpose() * R - Matrix3::Identity()).norm(), 1e-12);
    const double tilt = std::acos(std::clamp(R.col(2).dot(centre.col(2)), -1.0, 1.0));
    EXPECT_LE(tilt, 0.5 + 1e-12);
    widest = std::max(widest, tilt);
  }
  EXPECT_NEAR(widest, 0.5, 1e-12);  // the last one on the rim
}

TEST(PoseWorkspace, BadInput) {
  const auto robot = loadModel(test::sourcePath("tests/data/yaml/workspace_2r.yaml"));
  PoseWorkspaceOptions o;
  EXPECT_THROW(poseWorkspace(robot->model(), "tip", o), ArgumentError);  // no orientation
  o.orientations = {2.0 * Matrix3::Identity()};
  EXPECT_THROW(poseWorkspace(robot->model(), "tip", o), ArgumentError);
  o.orientations = {Matrix3::Identity()};
  o.position_tolerance = 0.0;
  EXPECT_THROW(poseWorkspace(robot->model(), "tip", o), ArgumentError);
  EXPECT_THROW(orientationCone(Matrix3::Identity(), -0.1, 3), ArgumentError);
  EXPECT_THROW(orientationCone(Matrix3::Identity(), 0.1, 0), ArgumentError);
}
