#include "modyn/analysis/voxel_grid.hpp"

#include <cmath>

namespace modyn {

VoxelGrid::VoxelGrid(const Vector3& origin_, const Matrix3& axes_, double cell_, int nx_, int ny_,
                     int nz_)
    : origin(origin_),
      axes(axes_),
      cell(cell_),
      nx(nx_),
      ny(ny_),
      nz(nz_),
      count(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) *
                static_cast<std::size_t>(nz_),
            0) {}

Vector3 VoxelGrid::center(int i, int j, int k) const {
  return origin + axes * (Vector3(i + 0.5, j + 0.5, k + 0.5) * cell);
}

std::ptrdiff_t VoxelGrid::cellOf(const Vector3& p) const {
  const Vector3 local = axes.transpose() * (p - origin) / cell;
  const int n[3] = {nx, ny, nz};
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const double x = std::floor(local[a]);
    // A point on the far face (the bounding box's maximum) belongs to the last
    // cell; anything further out (or not a number) to none.
    if (!(x >= 0.0) || x > n[a]) return -1;
    c[a] = x >= n[a] ? n[a] - 1 : static_cast<int>(x);
  }
  return static_cast<std::ptrdiff_t>(index(c[0], c[1], c[2]));
}

std::size_t VoxelGrid::reachedCells() const {
  std::size_t n = 0;
  for (std::uint32_t c : count) n += c > 0 ? 1 : 0;
  return n;
}

bool VoxelGrid::onBoundary(int i, int j, int k) const {
  if (!reached(i, j, k)) return false;
  const int n[3] = {nx, ny, nz};
  const int c[3] = {i, j, k};
  for (int a = 0; a < 3; ++a) {
    if (n[a] == 1) continue;  // a planar grid's normal
    for (int s = -1; s <= 1; s += 2) {
      int d[3] = {c[0], c[1], c[2]};
      d[a] += s;
      if (d[a] < 0 || d[a] >= n[a] || !reached(d[0], d[1], d[2])) return true;
    }
  }
  return false;
}

std::size_t VoxelGrid::boundaryCells() const {
  std::size_t n = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) n += onBoundary(i, j, k) ? 1 : 0;
  return n;
}

}  // namespace modyn
