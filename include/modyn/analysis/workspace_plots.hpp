#pragma once
// Pictures of a workspace (workspace.hpp): slices of its cells coloured by a
// per-cell value, as SVG and PNG (io/plot.hpp), and the reached cells as a
// point cloud (io/point_cloud.hpp).
#include <string>
#include <vector>

#include "modyn/analysis/workspace.hpp"

namespace modyn {

// What the slices are coloured by: one value per cell of result.grid (NaN:
// not reached), its name and unit.
struct CellValues {
  std::vector<double> values;
  std::string label;
  std::string unit;
};

// Writes into `dir` (which must exist): for a planar workspace its cells
// (workspace.svg, workspace.png); for a volume the slices through the middle
// of its bounding box normal to z and to y (workspace_xy.*, workspace_xz.*);
// and the reached cells' centres with their values (workspace_cells.ply).
// Returns the paths written. Throws Error when a file cannot be written.
std::vector<std::string> writeWorkspacePictures(const Model& model, const WorkspaceResult& result,
                                                const CellValues& colour, const std::string& dir);

// The largest manipulability in each cell (result.cell_manipulability).
CellValues cellManipulability(const WorkspaceResult& result);
// The samples in each cell (result.grid.count), as a colouring.
CellValues sampleDensity(const WorkspaceResult& result);

}  // namespace modyn
