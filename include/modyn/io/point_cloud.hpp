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

}  // namespace modyn
