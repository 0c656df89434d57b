#include "modyn/io/point_cloud.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "modyn/errors.hpp"

namespace modyn {

void writePointCloudPly(const std::string& path, const std::vector<Vector3>& points,
                        const std::vector<double>& values, const std::string& value_name) {
  if (!values.empty() && values.size() != points.size())
    throw Error("point cloud '" + path + "': " + std::to_string(values.size()) + " values for " +
                std::to_string(points.size()) + " points");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite() || (!values.empty() && !std::isfinite(values[i])))
      throw Error("point cloud '" + path + "': point " + std::to_string(i) + " is not finite");
  std::ofstream out(path);
  if (!out) throw Error("point cloud: cannot write '" + path + "'");
  out << "ply\nformat ascii 1.0\ncomment written by modyn\nelement vertex " << points.size()
      << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (!values.empty()) out << "property double " << value_name << "\n";
  out << "end_header\n";
  char line[128];
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int n = std::snprintf(line, sizeof line, "%.9g %.9g %.9g", points[i].x(), points[i].y(),
                                points[i].z());
    out.write(line, n);
    if (!values.empty()) out << ' ' << values[i];
    out << '\n';
  }
  if (!out) throw Error("point cloud: writing '" + path + "' failed");
}

}  // namespace modyn
