#include "modyn/analysis/workspace_plots.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"
#include "modyn/io/point_cloud.hpp"

namespace modyn {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The name of grid axis a: a world axis's letter, or u / v for a plane's own.
std::string axisName(const VoxelGrid& g, int a) {
  const Vector3 e = g.axes.col(a);
  for (int w = 0; w < 3; ++w)
    if (std::abs(std::abs(e(w)) - 1.0) < 1e-12) return std::string(1, static_cast<char>('x' + w));
  return a == 0 ? "u" : "v";
}

// The layer of cells normal to axis `normal` at index `at`, as an image over
// the other two axes (first, second).
plot::Image slice(const VoxelGrid& g, const CellValues& colour, int first, int second, int normal,
                  int at) {
  const int n[3] = {g.nx, g.ny, g.nz};
  plot::Image im;
  im.nx = n[first];
  im.ny = n[second];
  const double o1 = g.axes.col(first).dot(g.origin), o2 = g.axes.col(second).dot(g.origin);
  im.x0 = o1;
  im.x1 = o1 + im.nx * g.cell;
  im.y0 = o2;
  im.y1 = o2 + im.ny * g.cell;
  im.values.assign(static_cast<std::size_t>(im.nx) * static_cast<std::size_t>(im.ny), kNaN);
  for (int j = 0; j < im.ny; ++j)
    for (int i = 0; i < im.nx; ++i) {
      int c[3];
      c[first] = i;
      c[second] = j;
      c[normal] = at;
      const std::size_t k = g.index(c[0], c[1], c[2]);
      if (g.count[k] > 0)
        im.values[static_cast<std::size_t>(j) * static_cast<std::size_t>(im.nx) + i] =
            colour.values[k];
    }
  return im;
}

void writeBoth(const plot::Figure& f, const std::filesystem::path& stem,
               std::vector<std::string>& files) {
  for (const char* ext : {".svg", ".png"}) {
    const std::string path = stem.string() + ext;
    plot::write(f, path);
    files.push_back(path);
  }
}

}  // namespace

CellValues cellManipulability(const WorkspaceResult& result) {
  if (result.cell_manipulability.size() != result.grid.count.size())
    throw Error("workspace pictures: the workspace was sampled without its manipulability");
  return {result.cell_manipulability, "manipulability", ""};
}

CellValues sampleDensity(const WorkspaceResult& result) {
  CellValues c;
  c.values.resize(result.grid.count.size());
  for (std::size_t k = 0; k < c.values.size(); ++k)
    c.values[k] = result.grid.count[k] > 0 ? static_cast<double>(result.grid.count[k]) : kNaN;
  c.label = "samples per cell";
  return c;
}

std::vector<std::string> writeWorkspacePictures(const Model& model, const WorkspaceResult& result,
                                                const CellValues& colour, const std::string& dir) {
  const VoxelGrid& g = result.grid;
  if (colour.values.size() != g.count.size())
    throw Error("workspace pictures: " + std::to_string(colour.values.size()) +
                " cell values for " + std::to_string(g.count.size()) + " cells");
  std::vector<std::string> files;
  if (result.reached == 0 || result.dimension < 2) return files;
  const std::filesystem::path d(dir);
  const std::string frame = model.frames[static_cast<std::size_t>(result.frame)].name;
  plot::Figure f;
  f.color = {colour.label, colour.unit, kNaN, kNaN};
  f.equal_aspect = true;
  auto draw = [&](int first, int second, int normal, int at, const std::string& what,
                  const std::string& stem) {
    f.title = "Workspace of '" + frame + "' (" + model.name + ")" + what;
    f.x = {axisName(g, first), "m", kNaN, kNaN};
    f.y = {axisName(g, second), "m", kNaN, kNaN};
    f.images = {slice(g, colour, first, second, normal, at)};
    writeBoth(f, d / stem, files);
  };
  if (result.dimension == 2) {
    draw(0, 1, 2, 0, "", "workspace");
  } else {
    // The layers through the bounding box's middle.
    const Vector3 mid = 0.5 * (result.bounding_box_min + result.bounding_box_max);
    const Vector3 local = g.axes.transpose() * (mid - g.origin) / g.cell;
    const int kz = std::clamp(static_cast<int>(local.z()), 0, g.nz - 1);
    const int ky = std::clamp(static_cast<int>(local.y()), 0, g.ny - 1);
    char at[64];
    std::snprintf(at, sizeof at, ", slice z = %.3f m", g.center(0, 0, kz).z());
    draw(0, 1, 2, kz, at, "workspace_xy");
    std::snprintf(at, sizeof at, ", slice y = %.3f m", g.center(0, ky, 0).y());
    draw(0, 2, 1, ky, at, "workspace_xz");
  }
  std::vector<Vector3> points;
  std::vector<double> values;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        if (g.reached(i, j, k)) {
          points.push_back(g.center(i, j, k));
          const double v = colour.values[g.index(i, j, k)];
          values.push_back(std::isfinite(v) ? v : 0.0);
        }
  const std::string ply = (d / "workspace_cells.ply").string();
  writePointCloudPly(ply, points, values, "value");
  files.push_back(ply);
  return files;
}

}  // namespace modyn
