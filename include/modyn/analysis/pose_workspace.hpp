#pragma once
// Workspaces of full poses: the positions where a frame reaches every
// orientation of a set. With one orientation, the constant-orientation
// workspace; with the orientations of a cone (orientationCone), the dexterous
// workspace of that cone.
//
// The cells of a position workspace (sampleWorkspace, which also gives the
// grid) are searched: a cell is reached for an orientation when inverse
// kinematics places the frame at the cell's centre with it, to the
// tolerances, within the joint limits (the passive joints' too). The search
// starts from configurations that reach (the neutral one and a few samples),
// and spreads to the neighbouring cells, each started from a reached
// neighbour's solution, so it follows the loops' branch; a cell reached
// from none of them (another connected piece, reached by no seed) is missed.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "modyn/analysis/voxel_grid.hpp"
#include "modyn/compile/model.hpp"

namespace modyn {

struct PoseWorkspaceOptions {
  std::vector<Matrix3> orientations;    // world orientations of the frame; at least one
  int resolution = 64;                  // cells along the position workspace's longest side
  std::size_t samples = 100'000;        // of the position workspace that gives the cells
  int seeds = 64;                       // random configurations tried as starting points
  double position_tolerance = 1e-9;     // m
  double orientation_tolerance = 1e-9;  // rad
  std::uint64_t seed = 1;
  int threads = 0;  // 0: every core
};

struct PoseWorkspaceResult {
  int dimension = 3;    // of the position workspace searched (2: planar, an area)
  double volume = 0.0;  // m^3, the reached cells' volume (dimension 3)
  double area = 0.0;    // m^2 (dimension 2)
  // The cells searched (the position workspace's at `resolution`), each
  // counting the orientations reached at its centre.
  VoxelGrid grid;
  std::size_t cells = 0;  // reached with every orientation
  std::vector<std::size_t> cells_per_orientation;
  std::size_t solves = 0;  // inverse kinematics runs
  double seconds = 0.0;
  int threads = 1;
};

// Throws ArgumentError for an empty orientation set, a non-orthonormal
// orientation, bad tolerances, and whatever sampleWorkspace throws.
PoseWorkspaceResult poseWorkspace(const Model& model, int frame,
                                  const PoseWorkspaceOptions& options);
PoseWorkspaceResult poseWorkspace(const Model& model, const std::string& frame,
                                  const PoseWorkspaceOptions& options);

// `count` orientations whose z axes lie within `half_angle` (rad) of the z
// axis of `centre`, spread evenly (a spiral), centre first, each turned from
// `centre` about an axis normal to its z (so no spin about z).
std::vector<Matrix3> orientationCone(const Matrix3& centre, double half_angle, int count);

}  // namespace modyn
