// Design of a Gough-Stewart platform for a required workspace
// (docs/design.md#parallel-robots).
#include "modyn/design/parallel_design.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <numeric>
#include <sstream>

#include "math/parallel_chunks.hpp"
#include "modyn/analysis/singularity.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/yaml_model.hpp"
#include "modyn/math/lie.hpp"

namespace modyn::design {

namespace {

constexpr double kPsDeg = 180.0 / std::numbers::pi;
// The most designs the grid evaluates (grid points times modules).
constexpr double kPsMaxGrid = 2e6;

std::string psNumber(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// The shortest of 15 to 17 significant digits that reads back to v.
std::string psExact(double v) {
  char b[64];
  for (int digits = 15; digits < 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v) return b;
  }
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string psVector(const Vector3& v, double scale = 1.0) {
  std::string s = "[";
  for (int k = 0; k < 3; ++k) {
    if (k > 0) s += ", ";
    s += psNumber(v(k) * scale);
  }
  return s + "]";
}

std::string psPose(const WorkspaceSample& s) {
  std::string t = "pose ";
  t += std::to_string(s.index + 1);
  t += " (xyz ";
  t += psVector(s.pose.p);
  t += " m, rpy ";
  t += psVector(s.rpy, kPsDeg);
  t += " deg)";
  return t;
}

std::string psLeg(int k) {
  std::string s = "leg";
  s += std::to_string(k + 1);
  return s;
}

// -h .. h on n points (the centre for n == 1).
double psGridValue(double h, int n, int j) {
  return n <= 1 ? 0.0 : -h + 2.0 * h * double(j) / double(n - 1);
}

}  // namespace

StewartGeometry stewartGeometry(const StewartDesign& d) {
  StewartGeometry g;
  for (int k = 0; k < 6; ++k) {
    const int pair = k / 2;
    const double c = pair * 2.0 * std::numbers::pi / 3.0;
    const double sign = k % 2 == 0 ? -1.0 : 1.0;
    const double ta = c + sign * d.base_separation / 2.0;
    const double tb = c + sign * d.platform_separation / 2.0;
    g.a.emplace_back(d.base_radius * std::cos(ta), d.base_radius * std::sin(ta), 0.0);
    g.b.emplace_back(d.platform_radius * std::cos(tb), d.platform_radius * std::sin(tb), 0.0);
  }
  return g;
}

std::vector<WorkspaceSample> workspaceSamples(const ParallelProblem& p) {
  std::vector<WorkspaceSample> out;
  out.reserve(static_cast<size_t>(p.sampleCount()));
  const auto& ps = p.position_samples;
  const auto& os = p.orientation_samples;
  for (int c = 0; c < os[2]; ++c)
    for (int b = 0; b < os[1]; ++b)
      for (int a = 0; a < os[0]; ++a)
        for (int z = 0; z < ps[2]; ++z)
          for (int y = 0; y < ps[1]; ++y)
            for (int x = 0; x < ps[0]; ++x) {
              WorkspaceSample s;
              s.rpy = p.orientation_center + Vector3(psGridValue(p.orientation_half(0), os[0], a),
                                                     psGridValue(p.orientation_half(1), os[1], b),
                                                     psGridValue(p.orientation_half(2), os[2], c));
              const Vector3 xyz = p.center + Vector3(psGridValue(p.half_extents(0), ps[0], x),
                                                     psGridValue(p.half_extents(1), ps[1], y),
                                                     psGridValue(p.half_extents(2), ps[2], z));
              s.pose = Transform::FromXyzRpy(xyz, s.rpy);
              s.index = static_cast<int>(out.size());
              out.push_back(s);
            }
  return out;
}

void stewartLegLengths(const StewartGeometry& g, const Transform& pose, double lengths[6]) {
  for (size_t k = 0; k < 6; ++k) lengths[k] = (pose.p + pose.R * g.b[k] - g.a[k]).norm();
}

double stewartCondition(const StewartGeometry& g, const Transform& pose, double length_scale,
                        int* det_sign) {
  Eigen::Matrix<double, 6, 6> M;
  for (size_t k = 0; k < 6; ++k) {
    const Vector3 rb = pose.R * g.b[k];
    const Vector3 l = pose.p + rb - g.a[k];
    const double n = l.norm();
    const Vector3 d = n > 0.0 ? Vector3(l / n) : Vector3::Zero();
    const auto row = static_cast<Eigen::Index>(k);
    M.block<1, 3>(row, 0) = d.transpose();
    M.block<1, 3>(row, 3) = rb.cross(d).transpose() / length_scale;
  }
  if (det_sign != nullptr) {
    const double det = M.determinant();
    *det_sign = det > 0.0 ? 1 : (det < 0.0 ? -1 : 0);
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(M);
  const auto& s = svd.singularValues();
  if (!(s(5) > 0.0)) return std::numeric_limits<double>::infinity();
  return s(0) / s(5);
}

ParallelEvaluation evaluateStewart(const ParallelProblem& p,
                                   const std::vector<WorkspaceSample>& samples,
                                   const StewartDesign& d) {
  ParallelEvaluation e;
  const StewartGeometry g = stewartGeometry(d);
  const ActuatorModule& act = p.actuators.at(static_cast<size_t>(d.actuator));
  e.size = d.base_radius + d.platform_radius + act.max_length;
  const auto fail = [&](const WorkspaceSample& s, const std::string& why) {
    if (!e.reason.empty()) return;
    e.reason = psPose(s) + ": " + why;
    e.failed_sample = s.index;
  };
  std::vector<int> signs(samples.size(), 0);
  double sum = 0.0;
  int finite = 0;
  for (const WorkspaceSample& s : samples) {
    bool ok = true;
    double L[6];
    stewartLegLengths(g, s.pose, L);
    for (int k = 0; k < 6; ++k) {
      const double l = L[static_cast<size_t>(k)];
      if (l < act.min_length || l > act.max_length) {
        ok = false;
        e.violation += l < act.min_length ? act.min_length - l : l - act.max_length;
        fail(s, psLeg(k) + " needs " + psNumber(l, 5) + " m, " +
                    (l < act.min_length ? "shorter than the min " : "longer than the max ") +
                    psNumber(l < act.min_length ? act.min_length : act.max_length, 5) +
                    " m of module '" + act.name + "'");
      }
      if (p.max_joint_angle > 0.0 && L[static_cast<size_t>(k)] > 0.0) {
        const Vector3 dir =
            (s.pose.p + s.pose.R * g.b[static_cast<size_t>(k)] - g.a[static_cast<size_t>(k)]) / l;
        const double at_base = std::acos(std::clamp(dir.z(), -1.0, 1.0));
        const double at_platform = std::acos(std::clamp(dir.dot(s.pose.R.col(2)), -1.0, 1.0));
        const double worst = std::max(at_base, at_platform);
        if (worst > p.max_joint_angle) {
          ok = false;
          e.violation += worst - p.max_joint_angle;
          fail(s, psLeg(k) + "'s " + (at_base >= at_platform ? "base" : "platform") +
                      " joint turns " + psNumber(worst * kPsDeg) + " deg, more than the limit " +
                      psNumber(p.max_joint_angle * kPsDeg) + " deg");
        }
      }
    }
    int sign = 0;
    const double cond = stewartCondition(g, s.pose, p.length_scale, &sign);
    signs[static_cast<size_t>(s.index)] = sign;
    if (!(cond <= p.max_condition)) {
      ok = false;
      e.violation += std::isfinite(cond) ? std::log(cond / p.max_condition) : 50.0;
      fail(s, "the condition number is " + psNumber(cond) + ", above the limit " +
                  psNumber(p.max_condition) +
                  (std::isfinite(cond) ? "" : " (a type II singularity)"));
    }
    if (std::isfinite(cond)) {
      sum += cond;
      ++finite;
    }
    if (!(cond <= e.worst_condition)) {
      e.worst_condition = cond;
      e.worst_sample = s.index;
    }
    if (ok) ++e.good;
  }
  e.mean_condition = finite > 0 ? sum / finite : std::numeric_limits<double>::infinity();
  // A box across a singular surface: the determinant's sign differs between
  // samples though none is exactly singular. The minority sign's samples fail.
  const auto pos = std::count(signs.begin(), signs.end(), 1);
  const auto neg = std::count(signs.begin(), signs.end(), -1);
  e.det_sign = neg == 0 ? 1 : (pos == 0 ? -1 : 0);
  if (pos > 0 && neg > 0) {
    const int minority = pos >= neg ? -1 : 1;
    const size_t first =
        static_cast<size_t>(std::find(signs.begin(), signs.end(), -minority) - signs.begin());
    for (const WorkspaceSample& s : samples)
      if (signs[static_cast<size_t>(s.index)] == minority) {
        e.violation += 1.0;
        --e.good;
        fail(s, "across a type II singularity from pose " + std::to_string(first + 1) +
                    ": the inverse Jacobian's determinant changes sign between them (the box "
                    "crosses a singular surface)");
      }
    e.good = std::max(e.good, 0);
  }
  e.feasible = e.reason.empty();
  return e;
}

bool betterParallel(const ParallelEvaluation& a, const ParallelEvaluation& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (!a.feasible) {
    if (a.good != b.good) return a.good > b.good;
    if (a.violation != b.violation) return a.violation < b.violation;
  }
  const double w = std::max(std::abs(a.worst_condition), std::abs(b.worst_condition));
  if (std::abs(a.worst_condition - b.worst_condition) > 1e-9 * w)
    return a.worst_condition < b.worst_condition;
  return a.size < b.size - 1e-12;
}

std::string ParallelDesignResult::failureMessage(const ParallelProblem& p) const {
  if (ok()) return "";
  const ActuatorModule& act = p.actuators.at(static_cast<size_t>(best.actuator));
  std::ostringstream s;
  s << p.source << ':' << p.workspace_line
    << ": no design within the ranges and modules has the required workspace; the nearest (base "
       "radius "
    << psNumber(best.base_radius) << " m, platform radius " << psNumber(best.platform_radius)
    << " m, separations " << psNumber(best.base_separation * kPsDeg) << " and "
    << psNumber(best.platform_separation * kPsDeg) << " deg, module '" << act.name << "') fails "
    << samples - evaluation.good << " of " << samples << " samples, first at " << evaluation.reason;
  return s.str();
}

namespace {

// The free design variables, as fractions u in [0, 1] of their ranges.
class PsSpace {
 public:
  explicit PsSpace(const ParallelProblem& p) : p_(p) {
    const VariableRange* all[4] = {&p.base_radius, &p.platform_radius, &p.base_separation,
                                   &p.platform_separation};
    for (int k = 0; k < 4; ++k)
      if (!all[k]->fixed()) free_.push_back(k);
  }
  int dimension() const { return static_cast<int>(free_.size()); }
  StewartDesign design(const std::vector<double>& u, int actuator) const {
    const VariableRange* all[4] = {&p_.base_radius, &p_.platform_radius, &p_.base_separation,
                                   &p_.platform_separation};
    double v[4];
    for (int k = 0; k < 4; ++k) v[k] = all[k]->lower;
    for (size_t j = 0; j < free_.size(); ++j) {
      const VariableRange& r = *all[free_[j]];
      v[free_[j]] = r.lower + u[j] * (r.upper - r.lower);
    }
    return StewartDesign{v[0], v[1], v[2], v[3], actuator};
  }

 private:
  const ParallelProblem& p_;
  std::vector<int> free_;
};

struct PsPoint {
  std::vector<double> u;
  int actuator = 0;
  ParallelEvaluation eval;
  double step = 0.0;
};

std::vector<ParallelEvaluation> psEvaluateAll(const ParallelProblem& p,
                                              const std::vector<WorkspaceSample>& samples,
                                              const std::vector<StewartDesign>& ds,
                                              const ParallelDesignOptions& o) {
  std::vector<ParallelEvaluation> out(ds.size());
  // Each result depends on its design alone: the same for any thread count.
  detail::runChunks(
      ds.size(), detail::threadCount(o.threads, ds.size()),
      [&](std::size_t i, int) { out[i] = evaluateStewart(p, samples, ds[i]); }, o.progress);
  return out;
}

}  // namespace

ParallelDesignResult runParallelDesign(const ParallelProblem& p,
                                       const ParallelDesignOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (p.actuators.empty()) throw ArgumentError("the problem has no actuator modules");
  if (!(p.length_scale > 0.0)) throw ArgumentError("the problem's length_scale must be > 0");
  const PsSpace space(p);
  const std::vector<WorkspaceSample> samples = workspaceSamples(p);
  const int n = space.dimension();
  const int modules = static_cast<int>(p.actuators.size());
  const double per_module = std::pow(double(p.grid), n);
  if (per_module * modules > kPsMaxGrid)
    throw ArgumentError(p.source + ": the search grid has " + psNumber(per_module * modules, 6) +
                        " designs (" + std::to_string(p.grid) + " points per free variable, " +
                        std::to_string(modules) + " modules); at most " + psNumber(kPsMaxGrid) +
                        ": make 'search' 'grid' smaller");
  ParallelDesignResult r;
  r.samples = static_cast<int>(samples.size());

  // The grid.
  std::vector<PsPoint> points;
  std::vector<StewartDesign> designs;
  const auto count = static_cast<std::size_t>(per_module);
  for (int a = 0; a < modules; ++a)
    for (std::size_t idx = 0; idx < count; ++idx) {
      PsPoint pt;
      pt.actuator = a;
      pt.u.resize(static_cast<size_t>(n));
      std::size_t rest = idx;
      for (int j = 0; j < n; ++j) {
        pt.u[static_cast<size_t>(j)] =
            double(rest % static_cast<std::size_t>(p.grid)) / double(p.grid - 1);
        rest /= static_cast<std::size_t>(p.grid);
      }
      designs.push_back(space.design(pt.u, a));
      points.push_back(std::move(pt));
    }
  {
    std::vector<ParallelEvaluation> ev = psEvaluateAll(p, samples, designs, options);
    for (size_t i = 0; i < points.size(); ++i) {
      points[i].eval = std::move(ev[i]);
      if (points[i].eval.feasible) ++r.grid_feasible;
    }
  }
  r.evaluations = points.size();
  std::vector<size_t> order(points.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    return betterParallel(points[i].eval, points[j].eval);
  });

  // Pattern searches from the best grid points, run side by side: each
  // iteration evaluates every active search's 2n neighbours as one batch.
  std::vector<PsPoint> searches;
  for (size_t k = 0; k < order.size() && k < static_cast<size_t>(p.starts); ++k) {
    searches.push_back(points[order[k]]);
    searches.back().step = 0.5 / double(p.grid - 1);
  }
  for (int it = 0; it < p.iterations && n > 0; ++it) {
    std::vector<StewartDesign> trial;
    std::vector<std::pair<size_t, std::vector<double>>> owner;
    for (size_t s = 0; s < searches.size(); ++s) {
      if (searches[s].step < p.tolerance) continue;
      for (int j = 0; j < n; ++j)
        for (const double sign : {-1.0, 1.0}) {
          std::vector<double> u = searches[s].u;
          double& x = u[static_cast<size_t>(j)];
          x = std::clamp(x + sign * searches[s].step, 0.0, 1.0);
          if (x == searches[s].u[static_cast<size_t>(j)]) continue;
          trial.push_back(space.design(u, searches[s].actuator));
          owner.emplace_back(s, std::move(u));
        }
    }
    if (trial.empty()) break;
    const std::vector<ParallelEvaluation> ev = psEvaluateAll(p, samples, trial, options);
    r.evaluations += trial.size();
    std::vector<int> best(searches.size(), -1);
    for (size_t t = 0; t < trial.size(); ++t) {
      const size_t s = owner[t].first;
      const ParallelEvaluation& cur =
          best[s] < 0 ? searches[s].eval : ev[static_cast<size_t>(best[s])];
      if (betterParallel(ev[t], cur)) best[s] = static_cast<int>(t);
    }
    for (size_t s = 0; s < searches.size(); ++s) {
      if (searches[s].step < p.tolerance) continue;
      if (best[s] < 0) {
        searches[s].step /= 2.0;
      } else {
        searches[s].u = owner[static_cast<size_t>(best[s])].second;
        searches[s].eval = ev[static_cast<size_t>(best[s])];
      }
    }
  }
  const PsPoint* winner = &points[order.front()];
  for (const PsPoint& s : searches)
    if (betterParallel(s.eval, winner->eval)) winner = &s;
  r.best = space.design(winner->u, winner->actuator);
  r.evaluation = winner->eval;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {

void psMass(std::ostringstream& s, const char* key, double mass, double com_z, double radius,
            double length) {
  if (!(mass > 0.0)) return;
  const double ixx = mass * (3.0 * radius * radius + length * length) / 12.0;
  const double izz = mass * radius * radius / 2.0;
  s << "    " << key << ": {mass: " << psExact(mass) << ", com: [0, 0, " << psExact(com_z)
    << "], inertia: {ixx: " << psExact(ixx) << ", iyy: " << psExact(ixx)
    << ", izz: " << psExact(izz) << "}}\n";
}

}  // namespace

std::string stewartModelYaml(const ParallelProblem& p, const StewartDesign& d,
                             const std::string& name) {
  const StewartGeometry g = stewartGeometry(d);
  const ActuatorModule& act = p.actuators.at(static_cast<size_t>(d.actuator));
  std::ostringstream s;
  s << "# A 6-UPS (Gough-Stewart) platform designed by modyn design-parallel from " << p.source
    << "\n# (docs/design.md#parallel-robots): base radius " << psNumber(d.base_radius, 6)
    << " m, platform radius " << psNumber(d.platform_radius, 6) << " m, pair separations "
    << psNumber(d.base_separation * kPsDeg, 6) << " and "
    << psNumber(d.platform_separation * kPsDeg, 6) << " deg, legs of module '" << act.name << "' ("
    << psNumber(act.min_length, 6) << " to " << psNumber(act.max_length, 6)
    << " m).\n# Home (the assembly): the platform at the workspace centre, axes parallel to "
       "the base's.\n";
  s << "name: " << name << "\ncomponents:\n  - {name: base, type: base}\n";
  const double h = act.min_length / 2.0;  // each half of a leg, for its inertia
  for (size_t k = 0; k < 6; ++k) {
    const Vector3 l = p.center + g.b[k] - g.a[k];
    const double len = l.norm();
    const Vector3 dz = l / len;
    Vector3 u1 = Vector3::UnitZ().cross(dz);
    if (u1.norm() < 1e-9) u1 = Vector3::UnitX();
    u1.normalize();
    const Vector3 u2 = dz.cross(u1);
    Matrix3 R;
    R.col(0) = u1;
    R.col(1) = u2;
    R.col(2) = dz;
    const std::string leg = psLeg(static_cast<int>(k));
    s << "  - {name: " << leg << "_mount, type: fixed, placement: {xyz: [" << psExact(g.a[k].x())
      << ", " << psExact(g.a[k].y()) << ", 0], rotation: [";
    for (int r = 0; r < 3; ++r) {
      s << (r > 0 ? ", [" : "[");
      for (int c = 0; c < 3; ++c) s << (c > 0 ? ", " : "") << psExact(R(r, c));
      s << "]";
    }
    s << "]}}\n  - name: " << leg << "\n    type: actuated_rod\n    assembly: " << psExact(len)
      << "\n    limits: {lower: " << psExact(act.min_length)
      << ", upper: " << psExact(act.max_length) << "}\n";
    psMass(s, "cylinder", act.cylinder_mass, h / 2.0, 0.02, h);
    psMass(s, "piston", act.piston_mass, -h / 2.0, 0.015, h);
  }
  const double pm = p.platform_mass > 0.0 ? p.platform_mass : 1.0;
  const double t = 0.02;
  const double pr = d.platform_radius;
  s << "  - {name: platform_mount, type: fixed, placement: {xyz: [" << psExact(p.center.x()) << ", "
    << psExact(p.center.y()) << ", " << psExact(p.center.z()) << "]}}\n"
    << "  - {name: platform_joint, type: free_flyer, mode: dependent}\n"
    << "  - name: platform\n    type: link\n    mass: " << psExact(pm)
    << "\n    inertia: {ixx: " << psExact(pm * (3 * pr * pr + t * t) / 12.0)
    << ", iyy: " << psExact(pm * (3 * pr * pr + t * t) / 12.0)
    << ", izz: " << psExact(pm * pr * pr / 2.0) << "}\n    ports:\n";
  for (size_t k = 0; k < 6; ++k)
    s << "      joint" << k + 1 << ": {xyz: [" << psExact(g.b[k].x()) << ", " << psExact(g.b[k].y())
      << ", 0]}\n";
  s << "connect:\n";
  for (size_t k = 0; k < 6; ++k) {
    const std::string leg = psLeg(static_cast<int>(k));
    s << "  - [base, " << leg << "_mount, " << leg << ".frame_a1]\n";
  }
  s << "  - [base, platform_mount, platform_joint, platform]\n";
  for (size_t k = 0; k < 6; ++k)
    s << "  - [platform.joint" << k + 1 << ", " << psLeg(static_cast<int>(k)) << ".frame_a2]\n";
  return s.str();
}

ParallelVerification verifyParallelDesign(const ParallelProblem& p, const StewartDesign& d,
                                          const std::string& model_yaml) {
  const std::unique_ptr<Manipulator> robot = loadYamlString(model_yaml, {}, "design model");
  const Model& m = robot->model();
  SingularityOptions so;
  so.length_scale = p.length_scale;
  SingularityAnalyzer an(m, "platform", so);
  int legs[6];
  for (int k = 0; k < 6; ++k) {
    const int j = m.jointId(psLeg(k));
    legs[k] = m.idx_q[static_cast<size_t>(j)];
    if (legs[k] >= m.nq)
      throw ArgumentError("verifyParallelDesign: " + psLeg(k) + " is not driven");
  }
  const StewartGeometry g = stewartGeometry(d);
  ParallelVerification v;
  v.min_parallel_distance = std::numeric_limits<double>::infinity();
  VectorX q = m.assembly_q_tree.head(m.nq);
  SingularityMeasures meas;
  int sign0 = 0;
  for (const WorkspaceSample& s : workspaceSamples(p)) {
    ++v.samples;
    double L[6];
    stewartLegLengths(g, s.pose, L);
    for (int k = 0; k < 6; ++k) q(legs[k]) = L[static_cast<size_t>(k)];
    if (!an.measure(q, meas)) continue;
    ++v.closed;
    const Transform& T = an.data().oMf[static_cast<size_t>(an.frame())];
    v.position_error = std::max(v.position_error, (T.p - s.pose.p).norm());
    v.orientation_error = std::max(v.orientation_error, logSO3(s.pose.R.transpose() * T.R).norm());
    const double cf = stewartCondition(g, s.pose, p.length_scale);
    v.condition_error = std::max(v.condition_error, std::abs(meas.condition - cf) / cf);
    v.worst_condition = std::max(v.worst_condition, meas.condition);
    const int sign = meas.parallel_distance > 0 ? 1 : -1;
    if (sign0 == 0) sign0 = sign;
    if (sign != sign0) v.parallel_sign_constant = false;
    if (std::abs(meas.parallel_distance) < so.tolerance) ++v.type2;
    v.min_parallel_distance = std::min(v.min_parallel_distance, std::abs(meas.parallel_distance));
  }
  return v;
}

}  // namespace modyn::design
