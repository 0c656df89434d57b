// Typed reading of yaml-cpp nodes (see yaml_values.hpp): one rule per value type.
#include "yaml_values.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "modyn/math/inertia.hpp"

namespace modyn::yamlio {

int lineOf(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string describeNode(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing (null)";
  if (n.IsScalar()) {
    std::string s = n.Scalar();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return "'" + s + "'";
  }
  if (n.IsSequence())
    return "a list of " + std::to_string(n.size()) + (n.size() == 1 ? " item" : " items");
  return "a mapping";
}

std::string joinList(const std::vector<std::string>& items) {
  std::string s;
  const size_t shown = std::min(items.size(), kMaxListed);
  for (size_t k = 0; k < shown; ++k) s.append(k == 0 ? "" : ", ").append(items[k]);
  if (items.size() > shown) s.append(", ... (" + std::to_string(items.size() - shown) + " more)");
  return s;
}

bool isPlainScalar(const YAML::Node& n) {
  // yaml-cpp tags a quoted scalar without an explicit tag "!", a plain one "?".
  return n.IsScalar() && n.Tag() != "!";
}

namespace {

size_t editDistance(const std::string& a, const std::string& b) {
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

// The open block collections of nestingOf(): their column and kind.
struct Open {
  size_t column;
  char kind;  // '-' a list, ':' a mapping
};

// A new block entry of `kind` at `column`: close what it ends, open what it starts.
void blockEntry(std::vector<Open>& open, size_t column, char kind) {
  while (!open.empty()) {
    const Open& top = open.back();
    if (top.column > column || (top.column == column && top.kind == '-' && kind == ':')) {
      open.pop_back();  // deeper, or a list ended by a key at the list's column
      continue;
    }
    if (top.column == column && top.kind == kind) return;  // a sibling entry
    break;  // deeper than the top, or a list under a key at the key's column
  }
  open.push_back(Open{column, kind});
}

}  // namespace

std::string suggestion(const std::string& word, const std::vector<std::string>& valid) {
  if (word.size() > 64) return "";
  const std::string* best = nullptr;
  size_t best_d = 3;  // suggest at distance 1 or 2 only
  for (const auto& v : valid) {
    const size_t d = editDistance(word, v);
    if (d < best_d && d < std::max<size_t>(v.size(), 2)) {
      best_d = d;
      best = &v;
    }
  }
  return best != nullptr ? "did you mean '" + *best + "'? " : "";
}

// A line-by-line scan that over-counts rather than under-counts: block entries
// ("- " and "key:") by their indentation, flow collections by their brackets
// outside quotes and comments.
Nesting nestingOf(const std::string& text, int limit) {
  Nesting deepest;
  std::vector<Open> open;
  int flow = 0;
  char quote = 0;                  // inside a quoted scalar: its quote character
  size_t block_scalar = SIZE_MAX;  // inside a | or > scalar: lines deeper than this
  int line = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view s(text.data() + start, end - start);
    ++line;
    start = end + 1;
    const size_t col = s.find_first_not_of(" \t\r");
    if (col == std::string_view::npos) continue;  // blank
    if (block_scalar != SIZE_MAX) {
      if (col > block_scalar) continue;
      block_scalar = SIZE_MAX;
    }
    size_t i = col;
    if (flow == 0 && quote == 0) {
      if (s[col] == '#' || s[col] == '%') continue;
      if (s.substr(col, 3) == "---" || s.substr(col, 3) == "...") {
        open.clear();
        continue;
      }
      while (i < s.size() && s[i] == '-' && (i + 1 == s.size() || s[i + 1] == ' ')) {
        blockEntry(open, i, '-');
        i = s.find_first_not_of(' ', i + 1);
        if (i == std::string_view::npos) i = s.size();
      }
      // A key: a ':' followed by a space or the line end, before any quote,
      // bracket or comment.
      const size_t stop = std::min(s.find_first_of("\"'[{#", i), s.size());
      for (size_t k = i; k < stop; ++k)
        if (s[k] == ':' && (k + 1 == s.size() || s[k + 1] == ' ')) {
          blockEntry(open, i, ':');
          break;
        }
      const int depth = static_cast<int>(open.size());
      if (depth > deepest.depth) deepest = Nesting{depth, line};
      if (depth > limit) return deepest;
    }
    char prev = ' ';  // the last non-space character before s[k]
    for (size_t k = i; k < s.size(); ++k) {
      const char c = s[k];
      if (quote != 0) {
        // A backslash escape in "...", a doubled '' in '...': skip the next character.
        const bool escape = (c == '\\' && quote == '"') ||
                            (c == '\'' && quote == '\'' && k + 1 < s.size() && s[k + 1] == '\'');
        if (escape)
          ++k;
        else if (c == quote)
          quote = 0;
        continue;
      }
      if (c == '#' && (k == 0 || s[k - 1] == ' ' || s[k - 1] == '\t')) break;
      if ((c == '"' || c == '\'') &&
          std::string_view("[{,:-? ").find(prev) != std::string_view::npos) {
        quote = c;
      } else if (c == '[' || c == '{') {
        ++flow;
        const int depth = static_cast<int>(open.size()) + flow;
        if (depth > deepest.depth) deepest = Nesting{depth, line};
        if (depth > limit) return deepest;
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      }
      if (c != ' ' && c != '\t') prev = c;
    }
    // "key: |" or "- >-": the following deeper lines are text.
    if (flow == 0 && quote == 0 &&
        (prev == '|' || prev == '>' || prev == '-' || prev == '+' ||
         (prev >= '0' && prev <= '9'))) {
      const size_t last = s.find_last_of("|>");
      if (last != std::string_view::npos && last >= i &&
          s.find_first_not_of("+-0123456789 \t\r", last + 1) == std::string_view::npos &&
          (last == i || s[last - 1] == ' '))
        block_scalar = col;
    }
  }
  return deepest;
}

void parseYaml(const std::string& text, const std::string& source,
               const std::function<void(const YAML::Node&)>& read) {
  if (text.size() > kMaxInputBytes)
    throw ParseError(source, 0,
                     "the file has " + std::to_string(text.size()) + " bytes; at most " +
                         std::to_string(kMaxInputBytes) + " are read");
  const Nesting nesting = nestingOf(text, kMaxYamlDepth);
  if (nesting.depth > kMaxYamlDepth)
    throw ParseError(source, nesting.line,
                     "lists and mappings are nested more than " + std::to_string(kMaxYamlDepth) +
                         " levels deep here; at most " + std::to_string(kMaxYamlDepth) +
                         " levels are read");
  try {
    read(YAML::Load(text));
  } catch (const YAML::DeepRecursion& e) {
    // Not expected after the check above; yaml-cpp's own message is "bad file".
    throw ParseError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                     "lists and mappings are nested deeper than yaml-cpp reads (about 500 "
                     "levels); at most " +
                         std::to_string(kMaxYamlDepth) + " are read");
  } catch (const YAML::Exception& e) {
    throw ParseError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML error: " + e.msg);
  }
}

const Field* Fields::find(const std::string& key) const {
  for (const Field& f : items_)
    if (f.key == key) return &f;
  return nullptr;
}

void Reader::fail(int line, const std::string& what) const {
  throw ParseError(source_, line, what);
}

Fields Reader::fields(const YAML::Node& n, const std::string& what,
                      const std::vector<std::string>& allowed) const {
  if (!n.IsMap()) fail(n, what + " must be a mapping {key: value, ...}, got " + describeNode(n));
  Fields f;
  f.line_ = lineOf(n);
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node k = it->first;  // a copy: the iterator hands out a temporary pair
    if (!k.IsScalar()) fail(k, "keys of " + what + " must be plain words, got " + describeNode(k));
    std::string key = k.Scalar();
    if (const Field* prev = f.find(key))
      fail(k, "duplicate key '" + key + "' in " + what + " (first given at line " +
                  std::to_string(lineOf(prev->key_node)) + ")");
    f.items_.push_back(Field{std::move(key), k, it->second});
  }
  if (!allowed.empty()) checkKeys(f, what, allowed);
  return f;
}

void Reader::checkKeys(const Fields& f, const std::string& what,
                       const std::vector<std::string>& allowed) const {
  for (const Field& it : f.items())
    if (std::find(allowed.begin(), allowed.end(), it.key) == allowed.end())
      fail(it.key_node, "unknown key '" + it.key + "' in " + what + "; " +
                            suggestion(it.key, allowed) + "valid keys: " + joinList(allowed));
}

const YAML::Node& Reader::require(const Fields& f, const std::string& key,
                                  const std::string& what) const {
  const Field* it = f.find(key);
  if (it == nullptr) fail(f.line(), what + ": missing required key '" + key + "'");
  return it->value;
}

std::string Reader::text(const YAML::Node& n, const std::string& what) const {
  if (!n.IsScalar()) fail(n, what + " must be a word or string, got " + describeNode(n));
  return n.Scalar();
}

std::string Reader::identifier(const YAML::Node& n, const std::string& what) const {
  std::string s = text(n, what);
  const bool ok = !s.empty() && s.size() <= 128 && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
  if (!ok)
    fail(n, what + " " + describeNode(n) +
                " is not a valid name; use 1 to 128 letters, digits, '_' or '-' ('.' and '/' "
                "separate components, connectors and assemblies)");
  return s;
}

double Reader::number(const YAML::Node& n, const std::string& what, bool allow_infinite) const {
  if (n.IsScalar() && !isPlainScalar(n))
    fail(n, what + " must be a number, got the quoted text " + describeNode(n) +
                "; write numbers without quotes");
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v))
    fail(n, what + " must be a number, got " + describeNode(n));
  if (std::isnan(v) || (!allow_infinite && std::isinf(v)))
    fail(n, what + " must be a finite number, got " + describeNode(n));
  return v;
}

double Reader::nonNegative(const YAML::Node& n, const std::string& what, const char* unit) const {
  const double v = number(n, what);
  if (v < 0.0) fail(n, what + " must be >= 0" + unit + ", got " + describeNode(n));
  return v;
}

int Reader::integer(const YAML::Node& n, const std::string& what) const {
  int v = 0;
  if (!isPlainScalar(n) || !YAML::convert<int>::decode(n, v) ||
      v == std::numeric_limits<int>::min())
    fail(n, what + " must be a whole number, got " + describeNode(n));
  return v;
}

std::vector<double> Reader::numbers(const YAML::Node& n, size_t count,
                                    const std::string& what) const {
  if (!n.IsSequence() || n.size() != count)
    fail(n,
         what + " must be a list of " + std::to_string(count) + " numbers, got " + describeNode(n));
  std::vector<double> out;
  out.reserve(count);
  for (auto it = n.begin(); it != n.end(); ++it) out.push_back(number(*it, what + " entry"));
  return out;
}

Vector3 Reader::vector3(const YAML::Node& n, const std::string& what) const {
  if (!n.IsSequence() || n.size() != 3)
    fail(n, what + " must be a list of 3 numbers [x, y, z], got " + describeNode(n));
  const std::vector<double> v = numbers(n, 3, what);
  return {v[0], v[1], v[2]};
}

Transform Reader::placement(const YAML::Node& n, const std::string& what) const {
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
      fail(r, what +
                  " 'rotation' must be a 3x3 matrix, row-major: [[r11, r12, r13], [r21, r22, "
                  "r23], [r31, r32, r33]] or a flat list of 9 numbers, got " +
                  describeNode(r));
    }
    for (size_t i = 0; i < 3; ++i)
      for (size_t j = 0; j < 3; ++j)
        T.R(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = e[3 * i + j];
    const double err = (T.R * T.R.transpose() - Matrix3::Identity()).cwiseAbs().maxCoeff();
    if (!(err <= 1e-9))
      fail(r, what +
                  " 'rotation' is not a rotation matrix (it must be orthonormal with determinant "
                  "+1; |R R^T - I| = " +
                  std::to_string(err) + ")");
    // Orthonormal, so the determinant is +1 or -1.
    if (!(T.R.determinant() > 0.0))
      fail(r, what +
                  " 'rotation' is not a rotation matrix: it is orthonormal, but its determinant "
                  "is -1 (a mirror); a rotation has determinant +1");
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
      fail(q, what + " 'quaternion' must have unit norm (within 1e-6), its norm is " +
                  std::to_string(norm));
    T.R = Eigen::Quaterniond(w / norm, x / norm, y / norm, z / norm).toRotationMatrix();
  }
  return T;
}

Matrix3 Reader::inertia(const YAML::Node& n, const std::string& what) const {
  double ixx = 0, iyy = 0, izz = 0, ixy = 0, ixz = 0, iyz = 0;
  if (n.IsSequence()) {
    if (n.size() != 6)
      fail(n, what + " as a list must have 6 numbers [ixx, ixy, ixz, iyy, iyz, izz], got " +
                  describeNode(n));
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
    fail(n, what +
                " must be {ixx, iyy, izz, ixy, ixz, iyz} or [ixx, ixy, ixz, iyy, iyz, izz], got " +
                describeNode(n));
  }
  Matrix3 I;
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return I;
}

Vector3 Reader::axis(const YAML::Node& n, const std::string& what) const {
  if (n.IsScalar()) {
    static const std::vector<std::pair<std::string, Vector3>> named{
        {"x", Vector3::UnitX()},   {"y", Vector3::UnitY()},   {"z", Vector3::UnitZ()},
        {"+x", Vector3::UnitX()},  {"+y", Vector3::UnitY()},  {"+z", Vector3::UnitZ()},
        {"-x", -Vector3::UnitX()}, {"-y", -Vector3::UnitY()}, {"-z", -Vector3::UnitZ()}};
    for (const auto& [k, v] : named)
      if (n.Scalar() == k) return v;
    fail(n,
         what + " must be one of x, y, z, -x, -y, -z or a list [x, y, z], got " + describeNode(n));
  }
  Vector3 a = vector3(n, what);
  if (!(a.norm() > 1e-9)) fail(n, what + " has zero length; give a non-zero direction");
  return a;
}

JointLimits Reader::limits(const YAML::Node& n, const std::string& what) const {
  const Fields f = fields(n, what, {"lower", "upper", "velocity", "effort"});
  JointLimits l;
  if (const Field* e = f.find("lower")) l.lower = number(e->value, what + " 'lower'", true);
  if (const Field* e = f.find("upper")) l.upper = number(e->value, what + " 'upper'", true);
  if (const Field* e = f.find("velocity"))
    l.velocity = number(e->value, what + " 'velocity'", true);
  if (const Field* e = f.find("effort")) l.effort = number(e->value, what + " 'effort'", true);
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (l.lower == inf || l.upper == -inf)
    fail(f.line(), what + ": the lower limit must be below +inf and the upper limit above -inf");
  if (l.lower > l.upper)
    fail(f.line(), what + ": lower limit " + describeNode(f.find("lower")->value) +
                       " is above upper limit " + describeNode(f.find("upper")->value));
  for (const char* k : {"velocity", "effort"})
    if (const Field* e = f.find(k))
      if (number(e->value, what, true) < 0.0)
        fail(e->value, what + " '" + k + "' must be >= 0, got " + describeNode(e->value));
  return l;
}

Gear Reader::gear(const YAML::Node& n, const std::string& what) const {
  const Fields f = fields(n, what, {"ratio", "rotor_inertia", "viscous", "coulomb"});
  Gear g;
  if (const Field* e = f.find("ratio")) {
    g.ratio = number(e->value, what + " 'ratio'");
    if (g.ratio == 0.0) fail(e->value, what + " 'ratio' must be non-zero");
  }
  if (const Field* e = f.find("rotor_inertia"))
    g.rotor_inertia = nonNegative(e->value, what + " 'rotor_inertia'");
  if (const Field* e = f.find("viscous")) g.viscous = nonNegative(e->value, what + " 'viscous'");
  if (const Field* e = f.find("coulomb")) g.coulomb = nonNegative(e->value, what + " 'coulomb'");
  return g;
}

MassProperties Reader::massProperties(const Fields& f, const std::string& what,
                                      bool physical) const {
  MassProperties mp;
  if (const Field* m = f.find("mass")) mp.mass = nonNegative(m->value, what + " 'mass'", " kg");
  if (const Field* c = f.find("com")) mp.com = vector3(c->value, what + " 'com'");
  const Field* i = f.find("inertia");
  if (i != nullptr) mp.inertia = inertia(i->value, what + " 'inertia'");
  if (physical) {
    const std::string bad = checkInertia(mp.mass, mp.inertia);
    if (!bad.empty()) fail(i != nullptr ? lineOf(i->value) : f.line(), what + ": " + bad);
  }
  return mp;
}

}  // namespace modyn::yamlio
