#pragma once
// Point clouds as ASCII PLY files (x y z and one scalar per point): workspace
// cells for a viewer or MeshLab / ParaView.
#include <string>
#include <vector>

#include "modyn/math/types.hpp"

namespace modyn {

// Writes the points with one scalar property `value_name` per point (values
// empty: no scalar). Throws Error if the file cannot be written, the sizes
// differ, or a number is not finite.
void writePointCloudPly(const std::string& path, const std::vector<Vector3>& points,
                        const std::vector<double>& values = {},
                        const std::string& value_name = "value");

// Reads the x y z of every vertex of an ASCII PLY file (as written above; other
// vertex properties are skipped). Throws ParseError ("file:line: ...") for a
// file that is not such a PLY or has a malformed row.
std::vector<Vector3> readPointCloudPly(const std::string& path);

}  // namespace modyn
