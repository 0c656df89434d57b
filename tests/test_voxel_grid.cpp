// VoxelGrid's index arithmetic against its definition: index(i, j, k) and
// indices(cell) are inverse; a face neighbour is the cell one step along one
// axis, and exactly the cells whose centres lie one edge away; cellOf puts a
// cell's centre in that cell; the boundary count against a direct count on a
// ball of cells.
#include <gtest/gtest.h>

#include <array>

#include "modyn/analysis/voxel_grid.hpp"

using namespace modyn;

TEST(VoxelGrid, IndicesInvertIndexAndNeighboursAreOneEdgeAway) {
  const Matrix3 axes = Eigen::AngleAxisd(0.4, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  const VoxelGrid g(Vector3(0.1, -0.2, 0.3), axes, 0.05, 5, 4, 3);
  for (std::size_t c = 0; c < g.count.size(); ++c) {
    const std::array<int, 3> ijk = g.indices(c);
    ASSERT_EQ(g.index(ijk[0], ijk[1], ijk[2]), c);
    const Vector3 centre = g.center(ijk[0], ijk[1], ijk[2]);
    EXPECT_EQ(g.cellOf(centre), static_cast<std::ptrdiff_t>(c));
    int found = 0;
    for (int f = 0; f < 6; ++f) {
      std::array<int, 3> d{};
      if (!g.faceNeighbour(ijk, f, d)) continue;
      ++found;
      EXPECT_NEAR((g.center(d[0], d[1], d[2]) - centre).norm(), g.cell, 1e-12);
    }
    // The neighbours within the grid: the cells whose centres are one edge away.
    int direct = 0;
    for (std::size_t o = 0; o < g.count.size(); ++o) {
      const std::array<int, 3> q = g.indices(o);
      direct += std::abs((g.center(q[0], q[1], q[2]) - centre).norm() - g.cell) < 1e-9 ? 1 : 0;
    }
    EXPECT_EQ(found, direct) << "cell " << c;
  }
  EXPECT_EQ(g.cellOf(g.origin - 0.01 * axes.col(0)), -1);
}

TEST(VoxelGrid, BoundaryCellsOfABallOfCells) {
  VoxelGrid g(Vector3::Zero(), Matrix3::Identity(), 1.0, 9, 9, 9);
  auto inside = [](int i, int j, int k) {
    return (i - 4) * (i - 4) + (j - 4) * (j - 4) + (k - 4) * (k - 4) <= 9;
  };
  for (int k = 0; k < 9; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i)
        if (inside(i, j, k)) g.count[g.index(i, j, k)] = 1;
  std::size_t reached = 0, boundary = 0;
  for (int k = 0; k < 9; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i) {
        if (!inside(i, j, k)) continue;
        ++reached;
        boundary += !inside(i - 1, j, k) || !inside(i + 1, j, k) || !inside(i, j - 1, k) ||
                            !inside(i, j + 1, k) || !inside(i, j, k - 1) || !inside(i, j, k + 1)
                        ? 1
                        : 0;
      }
  EXPECT_EQ(g.reachedCells(), reached);
  EXPECT_EQ(g.boundaryCells(), boundary);
  EXPECT_GT(boundary, 0u);
  EXPECT_LT(boundary, reached);
}
