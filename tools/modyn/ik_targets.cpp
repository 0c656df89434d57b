// modyn ik's targets file (ik_targets.hpp).
#include "ik_targets.hpp"

#include <cmath>
#include <sstream>

#include "cli_common.hpp"
#include "json_input.hpp"

namespace modyn::cli {

using nlohmann::json;

namespace {
std::string shortNumber(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}
}  // namespace

std::vector<IkTargetEntry> parseIkTargets(const std::string& text, const std::string& source,
                                          const Model& model) {
  const json root = parseJson(text, source);
  if (!root.is_object())
    throw InputError(source + ": expected a JSON object with a 'targets' array, found " +
                     std::string(root.type_name()));
  auto list = root.find("targets");
  if (list == root.end()) throw InputError(source + ": missing key 'targets'");
  if (!list->is_array())
    throw InputError(source + ": 'targets' must be an array, not " +
                     std::string(list->type_name()));
  std::vector<IkTargetEntry> out;
  for (size_t i = 0; i < list->size(); ++i) {
    const json& t = (*list)[i];
    const std::string where = source + ": target " + std::to_string(i) + ": ";
    if (!t.is_object())
      throw InputError(where + "must be an object, not " + std::string(t.type_name()));
    auto numbers = [&](const char* key, size_t expected, const std::string& what) {
      const json& a = t.at(key);
      if (!a.is_array())
        throw InputError(where + "'" + key + "' must be an array of numbers, not " +
                         std::string(a.type_name()));
      if (a.size() != expected)
        throw InputError(where + "'" + key + "' has " + std::to_string(a.size()) +
                         " entries, expected " + std::to_string(expected) + " (" + what + ")");
      std::vector<double> x(expected);
      for (size_t k = 0; k < expected; ++k) {
        if (!a[k].is_number())
          throw InputError(where + key + "[" + std::to_string(k) + "] must be a number, not " +
                           std::string(a[k].type_name()));
        x[k] = a[k].get<double>();
        if (!std::isfinite(x[k]))
          throw InputError(where + key + "[" + std::to_string(k) + "] is not finite");
      }
      return x;
    };
    IkTargetEntry tg;
    if (t.contains("pose") && t.contains("position"))
      throw InputError(where + "give 'pose' or 'position', not both");
    if (t.contains("position")) {
      const std::vector<double> p = numbers("position", 3, "x, y, z of the frame origin, m");
      tg.position_only = true;
      tg.pose = Transform::Translation(Vector3(p[0], p[1], p[2]));
      const double distance = tg.pose.p.stableNorm();
      if (!(distance <= kMaxTargetDistance))
        throw InputError(where + "'position' is " + shortNumber(distance) +
                         " m from the origin; at most 1e6 m is accepted (a unit or typing error?)");
    } else {
      if (!t.contains("pose")) throw InputError(where + "missing key 'pose' (or 'position')");
      const std::vector<double> p = numbers("pose", 16, "a 4x4 matrix, row-major");
      Matrix4 M;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) M(r, c) = p[4 * r + c];
      if (std::abs(M(3, 0)) + std::abs(M(3, 1)) + std::abs(M(3, 2)) + std::abs(M(3, 3) - 1.0) >
          1e-9)
        throw InputError(where + "'pose' bottom row must be [0, 0, 0, 1]");
      const double distance = M.topRightCorner<3, 1>().stableNorm();
      if (!(distance <= kMaxTargetDistance))
        throw InputError(where + "'pose' position is " + shortNumber(distance) +
                         " m from the origin; at most 1e6 m is accepted (a unit or typing error?)");
      const Matrix3 R = M.topLeftCorner<3, 3>();
      const double orth = (R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff();
      if (orth > 1e-6 || R.determinant() < 0.0)
        throw InputError(where + "'pose' rotation is not a rotation matrix (|R^T R - I| = " +
                         std::to_string(orth) + ", det " + std::to_string(R.determinant()) + ")");
      // Re-orthonormalise the accepted rotation so that FK round-off in the file does not count.
      const Eigen::Quaterniond q(R);
      tg.pose = Transform(q.normalized().toRotationMatrix(), M.topRightCorner<3, 1>());
    }
    if (t.contains("q0") && !t["q0"].is_null()) {
      const std::vector<double> q0 =
          numbers("q0", static_cast<size_t>(model.nq),
                  "one per joint coordinate, in the model's joint order");
      tg.has_q0 = true;
      tg.q0 = Eigen::Map<const VectorX>(q0.data(), model.nq);
    }
    out.push_back(std::move(tg));
  }
  return out;
}

}  // namespace modyn::cli
