// The ASCII PLY point reader (see include/modyn/io/point_cloud.hpp).
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "modyn/errors.hpp"
#include "modyn/io/point_cloud.hpp"

namespace modyn {

std::vector<Vector3> readPointCloudPly(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "cannot read the point cloud");
  std::string line;
  int row = 0;
  auto next = [&]() -> bool {
    if (!std::getline(in, line)) return false;
    ++row;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next() || line != "ply") throw ParseError(path, 1, "not a PLY file (no 'ply' line)");
  long long count = -1;
  bool in_vertex = false;
  std::vector<std::string> properties;  // of the vertex element
  for (;;) {
    if (!next()) throw ParseError(path, row, "the header has no 'end_header'");
    std::istringstream words(line);
    std::string w;
    words >> w;
    if (w == "end_header") break;
    if (w == "format") {
      std::string f;
      words >> f;
      if (f != "ascii") throw ParseError(path, row, "format '" + f + "': only ascii PLY is read");
    } else if (w == "element") {
      std::string name;
      long long n = -1;
      words >> name >> n;
      in_vertex = name == "vertex";
      if (in_vertex) {
        if (n < 0) throw ParseError(path, row, "element vertex without a count");
        count = n;
      } else if (count < 0) {
        throw ParseError(path, row, "element '" + name + "' before 'vertex': not read");
      }
    } else if (w == "property" && in_vertex) {
      std::string type, name;
      words >> type >> name;
      if (type == "list") throw ParseError(path, row, "list properties of a vertex are not read");
      properties.push_back(name);
    }
  }
  if (count < 0) throw ParseError(path, row, "no 'element vertex'");
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t k = 0; k < properties.size(); ++k) {
    if (properties[k] == "x") ix = static_cast<int>(k);
    if (properties[k] == "y") iy = static_cast<int>(k);
    if (properties[k] == "z") iz = static_cast<int>(k);
  }
  if (ix < 0 || iy < 0 || iz < 0) throw ParseError(path, row, "the vertices have no x, y and z");
  std::vector<Vector3> points;
  points.reserve(static_cast<std::size_t>(count));
  std::vector<double> v(properties.size());
  for (long long i = 0; i < count; ++i) {
    if (!next())
      throw ParseError(
          path, row,
          "ends after " + std::to_string(i) + " of " + std::to_string(count) + " vertices");
    std::istringstream words(line);
    for (double& x : v) {
      std::string s;
      words >> s;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(x))
        throw ParseError(path, row,
                         "vertex " + std::to_string(i) + ": '" + s + "' is not a finite number");
    }
    points.emplace_back(v[static_cast<std::size_t>(ix)], v[static_cast<std::size_t>(iy)],
                        v[static_cast<std::size_t>(iz)]);
  }
  return points;
}

}  // namespace modyn
