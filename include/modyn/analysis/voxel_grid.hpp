#pragma once
// A regular grid of cubic cells counting the points that fall in each: the
// reachable-workspace estimate of sampleWorkspace (workspace.hpp), its volume,
// boundary and slices.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "modyn/math/types.hpp"

namespace modyn {

struct VoxelGrid {
  // Cell (i, j, k) spans origin + axes * ([i, i+1] x [j, j+1] x [k, k+1]) * cell.
  Vector3 origin = Vector3::Zero();    // world, m
  Matrix3 axes = Matrix3::Identity();  // the grid's unit axes in world (columns)
  double cell = 0.0;                   // edge, m
  int nx = 0, ny = 0, nz = 0;          // cells per axis (nz = 1 for a planar grid)
  std::vector<std::uint32_t> count;    // points per cell, i fastest, then j, then k

  // An empty grid of nx x ny x nz cells.
  VoxelGrid(const Vector3& origin, const Matrix3& axes, double cell, int nx, int ny, int nz);
  VoxelGrid() = default;

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(nx) *
               (static_cast<std::size_t>(j) +
                static_cast<std::size_t>(ny) * static_cast<std::size_t>(k));
  }
  // The (i, j, k) of a cell index.
  std::array<int, 3> indices(std::size_t cell) const {
    const auto x = static_cast<std::size_t>(nx), y = static_cast<std::size_t>(ny);
    return {static_cast<int>(cell % x), static_cast<int>(cell / x % y),
            static_cast<int>(cell / (x * y))};
  }
  // The neighbour of cell c across its face f (0 to 5: -x, +x, -y, +y, -z,
  // +z), false when it is outside the grid.
  bool faceNeighbour(const std::array<int, 3>& c, int f, std::array<int, 3>& out) const {
    out = c;
    out[static_cast<std::size_t>(f / 2)] += f % 2 == 0 ? -1 : 1;
    const int n[3] = {nx, ny, nz};
    const int v = out[static_cast<std::size_t>(f / 2)];
    return v >= 0 && v < n[f / 2];
  }
  bool reached(int i, int j, int k) const { return count[index(i, j, k)] > 0; }
  // Centre of a cell, world.
  Vector3 center(int i, int j, int k) const;
  // The cell of point p (world), -1 outside the grid; points on the grid's
  // far faces are in the last cells.
  std::ptrdiff_t cellOf(const Vector3& p) const;
  // Counts p in its cell; false (nothing counted) outside the grid.
  bool add(const Vector3& p) {
    const std::ptrdiff_t c = cellOf(p);
    if (c >= 0) ++count[static_cast<std::size_t>(c)];
    return c >= 0;
  }
  // Cells with at least one point.
  std::size_t reachedCells() const;
  // Reached cells with a face neighbour (within the grid's dimension: in the
  // plane of a planar grid) that is not reached or is outside the grid.
  std::size_t boundaryCells() const;
  bool onBoundary(int i, int j, int k) const;
};

}  // namespace modyn
