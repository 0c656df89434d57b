#pragma once
// Private to the YAML model reader (included by src/io/yaml_model.cpp only):
// typed access to yaml-cpp nodes that reports every problem as a ParseError at
// the node's line ("file:line: what").
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "modyn/errors.hpp"
#include "modyn/math/transform.hpp"

namespace modyn::yamlio {

// 1-based line of a node, 0 if it has none.
int lineOf(const YAML::Node& n);
// "a list of 2 items", "'abc'", "a mapping", "nothing (null)" for messages.
std::string describeNode(const YAML::Node& n);
// "did you mean 'mass'? " when one of `valid` is within a small edit distance.
std::string suggestion(const std::string& word, const std::vector<std::string>& valid);
std::string joinList(const std::vector<std::string>& items);

// The keys of one mapping, in file order, each checked once.
struct Field {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};

class Fields {
 public:
  const Field* find(const std::string& key) const;
  bool has(const std::string& key) const { return find(key) != nullptr; }
  const std::vector<Field>& items() const { return items_; }
  int line() const { return line_; }

 private:
  friend class Reader;
  std::vector<Field> items_;
  int line_ = 0;
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(int line, const std::string& what) const;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const { fail(lineOf(n), what); }

  // A mapping with scalar, unique keys. With `allowed` non-empty, any other key is
  // an error naming `what` and listing the valid keys.
  Fields fields(const YAML::Node& n, const std::string& what,
                const std::vector<std::string>& allowed = {}) const;
  // Check that every key of `f` is one of `allowed` (for mappings whose valid
  // keys are known only after reading one of them, e.g. the component type).
  void checkKeys(const Fields& f, const std::string& what, const std::vector<std::string>& allowed) const;
  // The value of a required key.
  const YAML::Node& require(const Fields& f, const std::string& key, const std::string& what) const;

  std::string text(const YAML::Node& n, const std::string& what) const;
  // A component, port or assembly name: letters, digits, '_' and '-'.
  std::string identifier(const YAML::Node& n, const std::string& what) const;
  double number(const YAML::Node& n, const std::string& what, bool allow_infinite = false) const;
  Vector3 vector3(const YAML::Node& n, const std::string& what) const;
  // A sequence of `count` numbers.
  std::vector<double> numbers(const YAML::Node& n, size_t count, const std::string& what) const;
  // {xyz, rpy | rotation | quaternion}.
  Transform placement(const YAML::Node& n, const std::string& what) const;
  // {ixx, iyy, izz, ixy, ixz, iyz} or [ixx, ixy, ixz, iyy, iyz, izz].
  Matrix3 inertia(const YAML::Node& n, const std::string& what) const;

 private:
  std::string source_;
};

// ---------------------------------------------------------------------------
// Implementation

inline int lineOf(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

inline std::string describeNode(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing (null)";
  if (n.IsScalar()) {
    std::string s = n.Scalar();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return "'" + s + "'";
  }
  if (n.IsSequence()) return "a list of " + std::to_string(n.size()) + (n.size() == 1 ? " item" : " items");
  return "a mapping";
}

inline std::string joinList(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

namespace detail {
inline size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace detail

inline std::string suggestion(const std::string& word, const std::vector<std::string>& valid) {
  if (word.size() > 64) return "";
  const std::string* best = nullptr;
  size_t best_d = 3;  // suggest at distance 1 or 2 only
  for (const auto& v : valid) {
    const size_t d = detail::editDistance(word, v);
    if (d < best_d && d < std::max<size_t>(v.size(), 2)) {
      best_d = d;
      best = &v;
    }
  }
  return best != nullptr ? "did you mean '" + *best + "'? " : "";
}

inline const Field* Fields::find(const std::string& key) const {
  for (const Field& f : items_)
    if (f.key == key) return &f;
  return nullptr;
}

inline void Reader::fail(int line, const std::string& what) const { throw ParseError(source_, line, what); }

inline Fields Reader::fields(const YAML::Node& n, const std::string& what,
                             const std::vector<std::string>& allowed) const {
  if (!n.IsMap()) fail(n, what + " must be a mapping {key: value, ...}, got " + describeNode(n));
  Fields f;
  f.line_ = lineOf(n);
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node k = it->first;  // a copy: the iterator hands out a temporary pair
    if (!k.IsScalar()) fail(k, "keys of " + what + " must be plain words, got " + describeNode(k));
    const std::string key = k.Scalar();
    if (const Field* prev = f.find(key))
      fail(k, "duplicate key '" + key + "' in " + what + " (first given at line " +
                  std::to_string(lineOf(prev->key_node)) + ")");
    f.items_.push_back(Field{key, k, it->second});
  }
  if (!allowed.empty()) checkKeys(f, what, allowed);
  return f;
}

inline void Reader::checkKeys(const Fields& f, const std::string& what,
                              const std::vector<std::string>& allowed) const {
  for (const Field& it : f.items())
    if (std::find(allowed.begin(), allowed.end(), it.key) == allowed.end())
      fail(it.key_node, "unknown key '" + it.key + "' in " + what + "; " + suggestion(it.key, allowed) +
                            "valid keys: " + joinList(allowed));
}

inline const YAML::Node& Reader::require(const Fields& f, const std::string& key,
                                         const std::string& what) const {
  const Field* it = f.find(key);
  if (it == nullptr) fail(f.line(), what + ": missing required key '" + key + "'");
  return it->value;
}

inline std::string Reader::text(const YAML::Node& n, const std::string& what) const {
  if (!n.IsScalar()) fail(n, what + " must be a word or string, got " + describeNode(n));
  return n.Scalar();
}

inline std::string Reader::identifier(const YAML::Node& n, const std::string& what) const {
  const std::string s = text(n, what);
  const bool ok = !s.empty() && s.size() <= 128 && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!ok)
    fail(n, what + " " + describeNode(n) +
                " is not a valid name; use 1 to 128 letters, digits, '_' or '-' ('.' and '/' separate "
                "components, connectors and assemblies)");
  return s;
}

inline double Reader::number(const YAML::Node& n, const std::string& what, bool allow_infinite) const {
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v))
    fail(n, what + " must be a number, got " + describeNode(n));
  if (std::isnan(v) || (!allow_infinite && std::isinf(v)))
    fail(n, what + " must be a finite number, got " + describeNode(n));
  return v;
}

inline std::vector<double> Reader::numbers(const YAML::Node& n, size_t count, const std::string& what) const {
  if (!n.IsSequence() || n.size() != count)
    fail(n, what + " must be a list of " + std::to_string(count) + " numbers, got " + describeNode(n));
  std::vector<double> out;
  out.reserve(count);
  for (auto it = n.begin(); it != n.end(); ++it) out.push_back(number(*it, what + " entry"));
  return out;
}

inline Vector3 Reader::vector3(const YAML::Node& n, const std::string& what) const {
  if (!n.IsSequence() || n.size() != 3)
    fail(n, what + " must be a list of 3 numbers [x, y, z], got " + describeNode(n));
  const std::vector<double> v = numbers(n, 3, what);
  return Vector3(v[0], v[1], v[2]);
}

inline Transform Reader::placement(const YAML::Node& n, const std::string& what) const {
  const Fields f = fields(n, what, {"xyz", "rpy", "rotation", "quaternion"});
  Transform T;
  if (const Field* xyz = f.find("xyz")) T.p = vector3(xyz->value, what + " 'xyz'");
  int orientations = 0;
  for (const char* k : {"rpy", "rotation", "quaternion"}) orientations += f.has(k) ? 1 : 0;
  if (orientations > 1)
    fail(f.line(), what + ": give at most one of 'rpy', 'rotation' and 'quaternion'");
  if (const Field* rpy = f.find("rpy")) {
    T.R = Transform::FromXyzRpy(Vector3::Zero(), vector3(rpy->value, what + " 'rpy'")).R;
  } else if (const Field* rot = f.find("rotation")) {
    const YAML::Node& r = rot->value;
    std::vector<double> e;
    if (r.IsSequence() && r.size() == 3) {
      for (auto row = r.begin(); row != r.end(); ++row) {
        const std::vector<double> v = numbers(*row, 3, what + " 'rotation' row");
        e.insert(e.end(), v.begin(), v.end());
      }
    } else if (r.IsSequence() && r.size() == 9) {
      e = numbers(r, 9, what + " 'rotation'");
    } else {
      fail(r, what + " 'rotation' must be a 3x3 matrix, row-major: [[r11, r12, r13], [r21, r22, r23], "
                     "[r31, r32, r33]] or a flat list of 9 numbers, got " + describeNode(r));
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) T.R(i, j) = e[static_cast<size_t>(3 * i + j)];
    const double err = (T.R * T.R.transpose() - Matrix3::Identity()).cwiseAbs().maxCoeff();
    if (!(err <= 1e-9) || !(T.R.determinant() > 0.0))
      fail(r, what + " 'rotation' is not a rotation matrix (it must be orthonormal with determinant +1; "
                     "|R R^T - I| = " + std::to_string(err) + ")");
  } else if (const Field* quat = f.find("quaternion")) {
    const YAML::Node& q = quat->value;
    double x = 0, y = 0, z = 0, w = 1;
    if (q.IsMap()) {
      const Fields qf = fields(q, what + " 'quaternion'", {"x", "y", "z", "w"});
      x = number(require(qf, "x", what + " 'quaternion'"), what + " quaternion 'x'");
      y = number(require(qf, "y", what + " 'quaternion'"), what + " quaternion 'y'");
      z = number(require(qf, "z", what + " 'quaternion'"), what + " quaternion 'z'");
      w = number(require(qf, "w", what + " 'quaternion'"), what + " quaternion 'w'");
    } else if (q.IsSequence() && q.size() == 4) {
      const std::vector<double> v = numbers(q, 4, what + " 'quaternion'");
      x = v[0], y = v[1], z = v[2], w = v[3];
    } else {
      fail(q, what + " 'quaternion' must be {x: .., y: .., z: .., w: ..} or [x, y, z, w], got " +
                  describeNode(q));
    }
    const double norm = std::sqrt(x * x + y * y + z * z + w * w);
    if (!(std::abs(norm - 1.0) <= 1e-6))
      fail(q, what + " 'quaternion' must have unit norm (within 1e-6), its norm is " + std::to_string(norm));
    T.R = Eigen::Quaterniond(w / norm, x / norm, y / norm, z / norm).toRotationMatrix();
  }
  return T;
}

inline Matrix3 Reader::inertia(const YAML::Node& n, const std::string& what) const {
  double ixx = 0, iyy = 0, izz = 0, ixy = 0, ixz = 0, iyz = 0;
  if (n.IsSequence()) {
    if (n.size() != 6)
      fail(n, what + " as a list must have 6 numbers [ixx, ixy, ixz, iyy, iyz, izz], got " + describeNode(n));
    const std::vector<double> v = numbers(n, 6, what);
    ixx = v[0], ixy = v[1], ixz = v[2], iyy = v[3], iyz = v[4], izz = v[5];
  } else if (n.IsMap()) {
    const Fields f = fields(n, what, {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"});
    ixx = number(require(f, "ixx", what), what + " 'ixx'");
    iyy = number(require(f, "iyy", what), what + " 'iyy'");
    izz = number(require(f, "izz", what), what + " 'izz'");
    if (const Field* e = f.find("ixy")) ixy = number(e->value, what + " 'ixy'");
    if (const Field* e = f.find("ixz")) ixz = number(e->value, what + " 'ixz'");
    if (const Field* e = f.find("iyz")) iyz = number(e->value, what + " 'iyz'");
  } else {
    fail(n, what + " must be {ixx, iyy, izz, ixy, ixz, iyz} or [ixx, ixy, ixz, iyy, iyz, izz], got " +
                describeNode(n));
  }
  Matrix3 I;
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return I;
}

}  // namespace modyn::yamlio
