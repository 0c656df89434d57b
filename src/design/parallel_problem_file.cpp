// The parallel design problem reader (docs/design.md#the-problem-file).
#include <cmath>
#include <numbers>

#include "../io/text_file.hpp"
#include "../io/yaml_values.hpp"
#include "modyn/design/parallel_problem.hpp"

namespace modyn::design {

int ParallelProblem::sampleCount() const {
  int n = 1;
  for (int k = 0; k < 3; ++k) n *= position_samples[static_cast<size_t>(k)];
  for (int k = 0; k < 3; ++k) n *= orientation_samples[static_cast<size_t>(k)];
  return n;
}

namespace {

using namespace yamlio;

constexpr double kPdDegree = std::numbers::pi / 180.0;
// The most samples of the workspace grid (positions times orientations).
constexpr int kPdMaxSamples = 1'000'000;

class ParallelProblemReader {
 public:
  explicit ParallelProblemReader(const std::string& source) : r_(source) {}

  ParallelProblem read(const YAML::Node& root) {
    ParallelProblem p;
    p.source = r_.source();
    const Fields top =
        r_.fields(root, "the problem",
                  {"family", "design", "actuators", "platform", "workspace", "limits", "search"});
    {
      const YAML::Node& f = r_.require(top, "family", "the problem");
      p.family = r_.text(f, "problem 'family'");
      p.family_line = lineOf(f);
      if (p.family != "stewart")
        r_.fail(f, "problem 'family' must be 'stewart' (a Gough-Stewart 6-UPS platform), got '" +
                       p.family + "'");
    }
    readDesign(p, r_.require(top, "design", "the problem"));
    r_.require(top, "actuators", "the problem");
    readActuators(p, *top.find("actuators"));
    if (const Field* f = top.find("platform")) {
      const Fields pl = r_.fields(f->value, "problem 'platform'", {"mass"});
      if (const Field* m = pl.find("mass"))
        p.platform_mass = r_.nonNegative(m->value, "problem 'platform' 'mass'", " kg");
    }
    r_.require(top, "workspace", "the problem");
    readWorkspace(p, *top.find("workspace"));
    if (const Field* f = top.find("limits")) {
      p.limits_line = lineOf(f->value);
      const Fields l =
          r_.fields(f->value, "problem 'limits'", {"max_condition", "joint_angle", "length_scale"});
      if (const Field* c = l.find("max_condition")) {
        p.max_condition = positive(c->value, "problem 'limits' 'max_condition'");
        if (!(p.max_condition >= 1.0))
          r_.fail(c->value,
                  "problem 'limits' 'max_condition' must be at least 1 (a condition "
                  "number is), got " +
                      describeNode(c->value));
      }
      if (const Field* a = l.find("joint_angle")) {
        p.max_joint_angle = positive(a->value, "problem 'limits' 'joint_angle'") * kPdDegree;
        if (!(p.max_joint_angle < std::numbers::pi / 2))
          r_.fail(a->value, "problem 'limits' 'joint_angle' must be below 90 deg, got " +
                                describeNode(a->value));
      }
      if (const Field* s = l.find("length_scale"))
        p.length_scale = positive(s->value, "problem 'limits' 'length_scale'");
    }
    if (const Field* f = top.find("search")) {
      const Fields s =
          r_.fields(f->value, "problem 'search'", {"grid", "starts", "iterations", "tolerance"});
      if (const Field* g = s.find("grid"))
        p.grid = atLeast(g->value, 2, 65, "problem 'search' 'grid'");
      if (const Field* st = s.find("starts"))
        p.starts = atLeast(st->value, 1, 100, "problem 'search' 'starts'");
      if (const Field* it = s.find("iterations"))
        p.iterations = atLeast(it->value, 0, 100000, "problem 'search' 'iterations'");
      if (const Field* t = s.find("tolerance")) {
        p.tolerance = positive(t->value, "problem 'search' 'tolerance'");
        if (!(p.tolerance < 1.0))
          r_.fail(t->value,
                  "problem 'search' 'tolerance' must be below 1 (a fraction of each "
                  "range), got " +
                      describeNode(t->value));
      }
    }
    return p;
  }

 private:
  void readDesign(ParallelProblem& p, const YAML::Node& n) const {
    const Fields f =
        r_.fields(n, "problem 'design'",
                  {"base_radius", "platform_radius", "base_separation", "platform_separation"});
    p.base_radius = range(r_.require(f, "base_radius", "problem 'design'"),
                          "problem 'design' 'base_radius'", 1.0);
    p.platform_radius = range(r_.require(f, "platform_radius", "problem 'design'"),
                              "problem 'design' 'platform_radius'", 1.0);
    p.base_separation = range(r_.require(f, "base_separation", "problem 'design'"),
                              "problem 'design' 'base_separation'", kPdDegree);
    p.platform_separation = range(r_.require(f, "platform_separation", "problem 'design'"),
                                  "problem 'design' 'platform_separation'", kPdDegree);
    for (const VariableRange* v : {&p.base_radius, &p.platform_radius})
      if (!(v->lower > 0.0))
        r_.fail(v->line, std::string("problem 'design' '") +
                             (v == &p.base_radius ? "base_radius" : "platform_radius") +
                             "' must be > 0 m");
    for (const VariableRange* v : {&p.base_separation, &p.platform_separation})
      if (!(v->lower >= 0.0) || !(v->upper < 120.0 * kPdDegree))
        r_.fail(v->line, std::string("problem 'design' '") +
                             (v == &p.base_separation ? "base_separation" : "platform_separation") +
                             "' must be within 0 to 120 deg (the angle between the two joints of "
                             "a pair)");
  }

  // A number (the variable fixed) or [lower, upper], times `unit`.
  VariableRange range(const YAML::Node& n, const std::string& what, double unit) const {
    VariableRange v;
    v.line = lineOf(n);
    if (n.IsSequence()) {
      const std::vector<double> b = r_.numbers(n, 2, what);
      v.lower = b[0];
      v.upper = b[1];
    } else if (n.IsScalar()) {
      v.lower = v.upper = r_.number(n, what);
    } else {
      r_.fail(n, what + " must be a number or a range [lower, upper], got " + describeNode(n));
    }
    if (!(v.lower <= v.upper))
      r_.fail(n,
              what + " must be a range [lower, upper] with lower <= upper, got " + describeNode(n));
    v.lower *= unit;
    v.upper *= unit;
    return v;
  }

  void readActuators(ParallelProblem& p, const Field& field) const {
    const YAML::Node& n = field.value;
    p.actuators_line = lineOf(field.key_node);
    if (!n.IsSequence() || n.size() == 0)
      r_.fail(n.IsNull() ? lineOf(field.key_node) : lineOf(n),
              "problem 'actuators' must be a non-empty list of {name: N, min: m, max: m} (the "
              "leg modules' shortest and longest lengths), got " +
                  describeNode(n));
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string what = "problem actuator";
      const Fields f = r_.fields(*it, what, {"name", "min", "max", "cylinder_mass", "piston_mass"});
      ActuatorModule a;
      a.line = f.line();
      a.name = r_.identifier(r_.require(f, "name", what), what + " 'name'");
      const std::string named = what + " '" + a.name + "'";
      for (const ActuatorModule& other : p.actuators)
        if (other.name == a.name)
          r_.fail(a.line,
                  named + " is given twice (also at line " + std::to_string(other.line) + ")");
      a.min_length = positive(r_.require(f, "min", what), named + " 'min'");
      const YAML::Node& mx = r_.require(f, "max", what);
      a.max_length = positive(mx, named + " 'max'");
      if (!(a.max_length > a.min_length))
        r_.fail(mx, named + " 'max' must be above its 'min' (" +
                        describeNode(f.find("min")->value) + "), got " + describeNode(mx));
      if (const Field* c = f.find("cylinder_mass"))
        a.cylinder_mass = r_.nonNegative(c->value, named + " 'cylinder_mass'", " kg");
      if (const Field* c = f.find("piston_mass"))
        a.piston_mass = r_.nonNegative(c->value, named + " 'piston_mass'", " kg");
      p.actuators.push_back(a);
    }
  }

  void readWorkspace(ParallelProblem& p, const Field& field) const {
    const YAML::Node& n = field.value;
    p.workspace_line = lineOf(field.key_node);
    const std::string what = "problem 'workspace'";
    const Fields f = r_.fields(n, what, {"center", "half_extents", "samples", "orientation"});
    p.center = r_.vector3(r_.require(f, "center", what), what + " 'center'");
    if (const Field* h = f.find("half_extents")) {
      p.half_extents = r_.vector3(h->value, what + " 'half_extents'");
      if (!(p.half_extents.minCoeff() >= 0.0))
        r_.fail(h->value,
                what + " 'half_extents' must be three lengths >= 0, got " + describeNode(h->value));
    }
    // Without 'samples': 3 points along an axis with a range, 1 without.
    for (int k = 0; k < 3; ++k)
      p.position_samples[static_cast<size_t>(k)] = p.half_extents(k) > 0.0 ? 3 : 1;
    if (const Field* s = f.find("samples")) {
      p.position_samples = counts(s->value, what + " 'samples'");
      repeatsNothing(s->value, p.position_samples, p.half_extents, what + " 'samples'",
                     "half extent");
    }
    if (const Field* o = f.find("orientation")) {
      const std::string ow = what + " 'orientation'";
      const Fields of = r_.fields(o->value, ow, {"center", "half_angles", "samples"});
      if (const Field* c = of.find("center"))
        p.orientation_center = r_.vector3(c->value, ow + " 'center'") * kPdDegree;
      const YAML::Node& h = r_.require(of, "half_angles", ow);
      p.orientation_half = r_.vector3(h, ow + " 'half_angles'") * kPdDegree;
      if (!(p.orientation_half.minCoeff() >= 0.0) ||
          !(p.orientation_half.maxCoeff() <= 90.0 * kPdDegree))
        r_.fail(h, ow +
                       " 'half_angles' must be three angles (roll, pitch, yaw) within 0 to 90 "
                       "deg, got " +
                       describeNode(h));
      for (int k = 0; k < 3; ++k)
        p.orientation_samples[static_cast<size_t>(k)] = p.orientation_half(k) > 0.0 ? 3 : 1;
      if (const Field* s = of.find("samples")) {
        p.orientation_samples = counts(s->value, ow + " 'samples'");
        repeatsNothing(s->value, p.orientation_samples, p.orientation_half, ow + " 'samples'",
                       "half angle");
      }
    }
    for (int k = 0; k < 3; ++k) {
      // An axis with a range needs two samples (its ends) at least.
      if (p.half_extents(k) > 0.0 && p.position_samples[static_cast<size_t>(k)] < 2)
        r_.fail(n, what + " 'samples' along " + "xyz"[k] +
                       " must be at least 2 (the box's two sides) when its half extent is > 0");
      if (p.orientation_half(k) > 0.0 && p.orientation_samples[static_cast<size_t>(k)] < 2)
        r_.fail(n, what +
                       " 'orientation' 'samples' must be at least 2 for an angle with a "
                       "range (its two ends)");
    }
    double total = 1.0;
    for (int k = 0; k < 3; ++k)
      total *= double(p.position_samples[static_cast<size_t>(k)]) *
               double(p.orientation_samples[static_cast<size_t>(k)]);
    if (total > kPdMaxSamples)
      r_.fail(n, what + " has " + std::to_string(static_cast<long long>(total)) +
                     " samples (positions times orientations); at most " +
                     std::to_string(kPdMaxSamples));
  }

  // More than one point along an axis without a range would repeat a pose.
  void repeatsNothing(const YAML::Node& n, const std::array<int, 3>& c, const Vector3& half,
                      const std::string& what, const char* range) const {
    for (int k = 0; k < 3; ++k)
      if (half(k) == 0.0 && c[static_cast<size_t>(k)] > 1) {
        std::string m = what;
        m += " must be 1 where the ";
        m += range;
        m += " is 0 (more points repeat the same pose), got ";
        m += std::to_string(c[static_cast<size_t>(k)]);
        m += " for the ";
        m += k == 0 ? "first" : (k == 1 ? "second" : "third");
        m += " of the three";
        r_.fail(n, m);
      }
  }

  std::array<int, 3> counts(const YAML::Node& n, const std::string& what) const {
    std::array<int, 3> c{{1, 1, 1}};
    if (!n.IsSequence() || n.size() != 3)
      r_.fail(n, what + " must be three counts [nx, ny, nz], got " + describeNode(n));
    for (size_t k = 0; k < 3; ++k) c[k] = atLeast(n[k], 1, 1000, what);
    return c;
  }

  double positive(const YAML::Node& n, const std::string& what) const {
    const double v = r_.number(n, what);
    if (!(v > 0.0)) r_.fail(n, what + " must be > 0, got " + describeNode(n));
    return v;
  }

  int atLeast(const YAML::Node& n, int low, int high, const std::string& what) const {
    const int v = r_.integer(n, what);
    if (v < low || v > high)
      r_.fail(n, what + " must be within " + std::to_string(low) + " to " + std::to_string(high) +
                     ", got " + std::to_string(v));
    return v;
  }

  Reader r_;
};

}  // namespace

ParallelProblem loadParallelProblemString(const std::string& text, const std::string& source_name) {
  ParallelProblem p;
  parseYaml(text, source_name,
            [&](const YAML::Node& root) { p = ParallelProblemReader(source_name).read(root); });
  return p;
}

ParallelProblem loadParallelProblem(const std::string& path) {
  return loadParallelProblemString(io::readTextFile(path), path);
}

}  // namespace modyn::design
