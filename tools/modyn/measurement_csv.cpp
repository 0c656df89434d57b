#include "measurement_csv.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "cli_common.hpp"

namespace modyn::cli {

namespace {

const char* const kPoseColumns[] = {"x", "y", "z", "qx", "qy", "qz", "qw"};

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(trim(item));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// Whether the q entry of `body` is in q (independent, not coupled) and single.
int independentIndex(const Model& model, int body) {
  if (model.isCoupled(body) || model.nq_joint[body] == 0 || model.idx_q[body] >= model.nq)
    return -1;
  return model.idx_q[body];
}

std::string quotedList(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "'" : ", '") + n + "'";
  return s;
}

}  // namespace

std::vector<std::string> measurementJointNames(const Model& model) {
  std::vector<std::string> names;
  for (int b = 1; b < model.nbodies; ++b)
    if (independentIndex(model, b) >= 0) names.push_back(model.joint_names[b]);
  return names;
}

MeasurementFile parseMeasurementCsv(const Model& model, const std::string& text,
                                    const std::string& path, bool configurations_only) {
  auto fail = [&](int line, int column, const std::string& what) -> void {
    throw InputError(path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                     what);
  };
  std::map<std::string, int> body_of;
  for (int b = 1; b < model.nbodies; ++b) body_of.emplace(model.joint_names[b], b);
  const std::vector<std::string> joints = measurementJointNames(model);

  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  // Header: blank lines and '#' comments before it are skipped.
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    header = splitFields(line);
    break;
  }
  if (header.empty()) fail(std::max(line_no, 1), 1, "the file has no header line");
  const int header_line = line_no;

  // Column roles: q index of a joint, or -1 - k for pose column k.
  std::vector<int> role(header.size());
  std::map<std::string, int> first_column;
  int pose_columns[7] = {-1, -1, -1, -1, -1, -1, -1};
  for (size_t c = 0; c < header.size(); ++c) {
    const std::string& name = header[c];
    const int col = static_cast<int>(c) + 1;
    if (name.empty()) fail(header_line, col, "empty column name");
    auto [it, fresh] = first_column.emplace(name, col);
    if (!fresh)
      fail(header_line, col,
           "column '" + name + "' appears twice (first in column " + std::to_string(it->second) +
               ")");
    int pose = -1;
    for (int k = 0; k < 7; ++k)
      if (name == kPoseColumns[k]) pose = k;
    if (pose >= 0) {
      role[c] = -1 - pose;
      pose_columns[pose] = static_cast<int>(c);
      continue;
    }
    auto b = body_of.find(name);
    if (b == body_of.end())
      fail(header_line, col,
           "unknown column '" + name + "': model '" + model.name + "' has no joint of that name" +
               " (its joints: " + quotedList(joints) +
               "; then x, y, z and optionally qx, qy, qz, qw)");
    const int index = independentIndex(model, b->second);
    if (index < 0)
      fail(header_line, col,
           "joint '" + name + "' has no coordinate of its own in q (it is dependent or coupled); " +
               "the columns are the independent joints " + quotedList(joints));
    if (model.nq_joint[b->second] != 1)
      fail(header_line, col,
           "joint '" + name + "' has " + std::to_string(model.nq_joint[b->second]) +
               " coordinates; measurement files hold one-coordinate joints only");
    role[c] = index;
  }
  std::vector<std::string> missing;
  for (const std::string& j : joints)
    if (!first_column.contains(j)) missing.push_back(j);
  const bool any_position = pose_columns[0] >= 0 || pose_columns[1] >= 0 || pose_columns[2] >= 0;
  for (int k = 0; k < 3; ++k)
    if (pose_columns[k] < 0 && (!configurations_only || any_position))
      missing.emplace_back(kPoseColumns[k]);
  const int orientation_columns = (pose_columns[3] >= 0) + (pose_columns[4] >= 0) +
                                  (pose_columns[5] >= 0) + (pose_columns[6] >= 0);
  if (orientation_columns > 0 && orientation_columns < 4)
    for (int k = 3; k < 7; ++k)
      if (pose_columns[k] < 0) missing.emplace_back(kPoseColumns[k]);
  if (!missing.empty())
    fail(header_line, static_cast<int>(header.size()) + 1,
         "missing column(s) " + quotedList(missing) +
             (orientation_columns > 0 && orientation_columns < 4
                  ? " (an orientation needs all of qx, qy, qz, qw)"
                  : ""));

  MeasurementFile file;
  file.has_orientation = orientation_columns == 4;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> fields = splitFields(line);
    if (fields.size() != header.size())
      fail(line_no, static_cast<int>(std::min(fields.size(), header.size())) + 1,
           "the row has " + std::to_string(fields.size()) + " fields, the header " +
               std::to_string(header.size()));
    PoseMeasurement m{VectorX::Zero(model.nq), Transform::Identity(), {}};
    double pose[7] = {0, 0, 0, 0, 0, 0, 1};
    for (size_t c = 0; c < fields.size(); ++c) {
      const int col = static_cast<int>(c) + 1;
      const std::string& f = fields[c];
      char* end = nullptr;
      const double v = f.empty() ? 0.0 : std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size())
        fail(line_no, col, "column '" + header[c] + "': '" + f + "' is not a number");
      if (!std::isfinite(v))
        fail(line_no, col, "column '" + header[c] + "': " + f + " is not a finite number");
      if (role[c] >= 0)
        m.q(role[c]) = v;
      else
        pose[-1 - role[c]] = v;
    }
    m.pose.p = Vector3(pose[0], pose[1], pose[2]);
    if (file.has_orientation) {
      Eigen::Quaterniond quat(pose[6], pose[3], pose[4], pose[5]);
      const double norm = quat.norm();
      if (std::abs(norm - 1.0) > 1e-6)
        fail(line_no, pose_columns[3] + 1,
             "the quaternion (qx, qy, qz, qw) has norm " + num(norm) + ", not 1 (to 1e-6)");
      m.pose.R = quat.normalized().toRotationMatrix();
    }
    file.measurements.push_back(m);
    file.lines.push_back(line_no);
  }
  if (file.measurements.empty()) fail(header_line + 1, 1, "the file has no measurement rows");
  return file;
}

MeasurementFile readMeasurementCsv(const Model& model, const std::string& path,
                                   bool configurations_only) {
  return parseMeasurementCsv(model, readFile(path, "measurement file"), path, configurations_only);
}

void requireEnoughRows(const MeasurementFile& file, const std::string& path, int parameters,
                       bool position_only) {
  const bool pose = file.has_orientation && !position_only;
  const int per_row = pose ? 6 : 3;
  const int rows = static_cast<int>(file.measurements.size());
  if (rows * per_row >= parameters) return;
  throw InputError(path + ":" + std::to_string(file.lines.back()) + ":1: too few rows: " +
                   std::to_string(rows) + " measurement(s) of " + (pose ? "pose" : "position") +
                   " give " + std::to_string(rows * per_row) + " equations, fewer than the " +
                   std::to_string(parameters) + " kinematic parameters; give at least " +
                   std::to_string((parameters + per_row - 1) / per_row) + " rows");
}

void writeMeasurementCsv(const Model& model, const std::string& path,
                         const std::vector<PoseMeasurement>& measurements, bool with_orientation,
                         bool with_position) {
  std::vector<int> index;
  std::ostringstream text;
  text << std::setprecision(17);  // every double read back exactly
  for (int b = 1; b < model.nbodies; ++b) {
    const int i = independentIndex(model, b);
    if (i < 0) continue;
    if (model.nq_joint[b] != 1)
      throw InputError("joint '" + model.joint_names[b] +
                       "' has several coordinates; measurement files hold one-coordinate joints");
    text << (index.empty() ? "" : ",") << model.joint_names[b];
    index.push_back(i);
  }
  if (with_position) text << (with_orientation ? ",x,y,z,qx,qy,qz,qw" : ",x,y,z");
  text << '\n';
  for (const PoseMeasurement& m : measurements) {
    for (size_t k = 0; k < index.size(); ++k) text << (k > 0 ? "," : "") << m.q(index[k]);
    if (with_position) text << ',' << m.pose.p.x() << ',' << m.pose.p.y() << ',' << m.pose.p.z();
    if (with_orientation) {
      const Eigen::Quaterniond quat(m.pose.R);
      text << ',' << quat.x() << ',' << quat.y() << ',' << quat.z() << ',' << quat.w();
    }
    text << '\n';
  }
  std::ofstream out(path, std::ios::binary);
  out << text.str();
  if (!out) throw InputError("cannot write '" + path + "'");
}

}  // namespace modyn::cli
