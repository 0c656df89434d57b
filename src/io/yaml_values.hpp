#pragma once
// Internal to modyn (not installed): typed reading of yaml-cpp nodes, shared by
// every YAML reader — the model reader (src/io/yaml_model_*.cpp) and the modular
// catalogue and assembly readers (src/modular/). Every problem is a ParseError at
// the node's line ("file:line: what"). Each value type has one rule here, so the
// formats agree on what an axis, a gear or a mass is.
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "modyn/errors.hpp"
#include "modyn/math/transform.hpp"
#include "modyn/model/bodies.hpp"
#include "modyn/model/joints.hpp"

namespace modyn::yamlio {

// Largest YAML text read (8 MiB).
inline constexpr size_t kMaxInputBytes = size_t{8} << 20;
// Deepest nesting of collections (lists and mappings within each other) read.
// yaml-cpp 0.7 stops near 500 levels with the message "bad file"; modyn checks
// first so the message says what is wrong. Model files need fewer than 10.
inline constexpr int kMaxYamlDepth = 400;

// 1-based line of a node, 0 if it has none.
int lineOf(const YAML::Node& n);
// "a list of 2 items", "'abc'", "a mapping", "nothing (null)" for messages.
std::string describeNode(const YAML::Node& n);
// "did you mean 'mass'? " when one of `valid` is within a small edit distance.
std::string suggestion(const std::string& word, const std::vector<std::string>& valid);
std::string joinList(const std::vector<std::string>& items);
// joinList shows at most this many items, then "... (N more)": a message about
// a 10,000-component model stays one readable line.
inline constexpr size_t kMaxListed = 20;
// A scalar written without quotes (a quoted "1" is text, not a number).
bool isPlainScalar(const YAML::Node& n);
// The deepest nesting of collections in `text` and its 1-based line, or the
// first place deeper than `limit`. Never less than yaml-cpp's count (a bracket
// inside a block scalar counts too).
struct Nesting {
  int depth = 0;
  int line = 0;
};
Nesting nestingOf(const std::string& text, int limit);

// Parse `text` (at most kMaxInputBytes, nested at most kMaxYamlDepth deep) and
// run read(root); yaml-cpp's own errors (syntax, or found while walking the
// nodes) become ParseErrors at their line.
void parseYaml(const std::string& text, const std::string& source,
               const std::function<void(const YAML::Node&)>& read);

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
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    fail(lineOf(n), what);
  }

  // A mapping with scalar, unique keys. With `allowed` non-empty, any other key is
  // an error naming `what` and listing the valid keys.
  Fields fields(const YAML::Node& n, const std::string& what,
                const std::vector<std::string>& allowed = {}) const;
  // Check that every key of `f` is one of `allowed` (for mappings whose valid
  // keys are known only after reading one of them, e.g. the component type).
  void checkKeys(const Fields& f, const std::string& what,
                 const std::vector<std::string>& allowed) const;
  // The value of a required key.
  const YAML::Node& require(const Fields& f, const std::string& key, const std::string& what) const;

  // In the value readers, `what` names the value ("revolute 'r1' 'axis'").
  std::string text(const YAML::Node& n, const std::string& what) const;
  // A component, port or assembly name: letters, digits, '_' and '-'.
  std::string identifier(const YAML::Node& n, const std::string& what) const;
  // An unquoted number; `allow_infinite` admits .inf and -.inf.
  double number(const YAML::Node& n, const std::string& what, bool allow_infinite = false) const;
  // An unquoted number >= 0 (finite).
  double nonNegative(const YAML::Node& n, const std::string& what, const char* unit = "") const;
  // An unquoted whole number that fits an int.
  int integer(const YAML::Node& n, const std::string& what) const;
  Vector3 vector3(const YAML::Node& n, const std::string& what) const;
  // A sequence of `count` numbers.
  std::vector<double> numbers(const YAML::Node& n, size_t count, const std::string& what) const;
  // {xyz, rpy | rotation | quaternion}.
  Transform placement(const YAML::Node& n, const std::string& what) const;
  // {ixx, iyy, izz, ixy, ixz, iyz} or [ixx, ixy, ixz, iyy, iyz, izz].
  Matrix3 inertia(const YAML::Node& n, const std::string& what) const;

  // A joint axis: x, y, z, +x, ..., -z or [x, y, z] longer than 1e-9 (as given,
  // not normalised).
  Vector3 axis(const YAML::Node& n, const std::string& what) const;
  // {lower, upper, velocity, effort}: lower <= upper, lower < +inf, upper > -inf,
  // velocity and effort >= 0; missing entries unbounded.
  JointLimits limits(const YAML::Node& n, const std::string& what) const;
  // {ratio, rotor_inertia, viscous, coulomb}: ratio non-zero, the others >= 0.
  Gear gear(const YAML::Node& n, const std::string& what) const;
  // The mass keys of `f` (mass >= 0, com, inertia), `what` names their owner.
  // With `physical`, an inertia that no rigid body has is an error at its line.
  MassProperties massProperties(const Fields& f, const std::string& what, bool physical) const;

 private:
  std::string source_;
};

}  // namespace modyn::yamlio
