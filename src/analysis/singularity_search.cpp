// Searches for singular configurations along a path and on a grid of joints
// (modyn/analysis/singularity.hpp). Each segment between two consecutive
// configurations is probed at its ends; sign changes are refined by a
// safeguarded secant (Illinois) method, closure boundaries by bisection and
// local minima of an unsigned distance by golden-section search, each to
// kParameterTolerance in the segment parameter.
#include <algorithm>
#include <cmath>
#include <functional>

#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/analysis/singularity.hpp"
#include "modyn/errors.hpp"

namespace modyn {

namespace {

constexpr double kParameterTolerance = 1e-10;
constexpr int kMaxRefineSteps = 200;

struct Probe {
  bool closes = false;
  double serial = 0.0;    // 0 at a type II (no serial measures)
  double parallel = 1.0;  //
  bool serial_valid = false;
};

// The configurations of a piecewise path, by a parameter p in [0, n - 1]:
// q(p) = q_k (+) (p - k) (q_{k+1} (-) q_k), k = floor(p).
class PathParam {
 public:
  PathParam(const Model& m, const std::vector<VectorX>& path) : model_(m), path_(path) {
    for (size_t k = 0; k + 1 < path.size(); ++k)
      steps_.push_back(difference(m, path[k], path[k + 1]));
    q_.resize(m.nq);
  }
  const VectorX& at(double p) {
    const int n = static_cast<int>(path_.size());
    int k = std::clamp(static_cast<int>(std::floor(p)), 0, std::max(0, n - 2));
    const double t = p - k;
    if (n == 1 || t <= 0.0) {
      q_ = path_[static_cast<size_t>(k)];
    } else if (t >= 1.0) {
      q_ = path_[static_cast<size_t>(k) + 1];
    } else {
      integrateInto(model_, path_[static_cast<size_t>(k)], steps_[static_cast<size_t>(k)], t, q_);
    }
    return q_;
  }

 private:
  const Model& model_;
  const std::vector<VectorX>& path_;
  std::vector<VectorX> steps_;
  VectorX q_;
};

class PathSearch {
 public:
  PathSearch(SingularityAnalyzer& a, const std::vector<VectorX>& path)
      : an_(a), path_(path), param_(a.model(), path), tol_(a.options().tolerance) {}

  std::vector<SingularPoint> run() {
    const int n = static_cast<int>(path_.size());
    std::vector<Probe> probes;
    probes.reserve(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) probes.push_back(probe(static_cast<double>(k)));
    for (int k = 0; k < n; ++k) {
      const Probe& p = probes[static_cast<size_t>(k)];
      if (p.closes &&
          (std::abs(p.parallel) < tol_ || (p.serial_valid && std::abs(p.serial) < tol_)))
        add(k, false);
    }
    for (int k = 0; k + 1 < n; ++k) {
      const Probe& a = probes[static_cast<size_t>(k)];
      const Probe& b = probes[static_cast<size_t>(k) + 1];
      const double pa = k, pb = k + 1;
      if (a.closes != b.closes) {
        boundary(a.closes ? pa : pb, a.closes ? pb : pa);
        continue;
      }
      if (!a.closes) continue;
      if (a.parallel * b.parallel < 0.0) signChange(pa, a.parallel, pb, b.parallel, false);
      if (a.serial_valid && b.serial_valid && an_.signedSerialDistance() &&
          a.serial * b.serial < 0.0)
        signChange(pa, a.serial, pb, b.serial, true);
    }
    // Unsigned serial distance: local minima at interior samples.
    if (!an_.signedSerialDistance())
      for (int k = 1; k + 1 < n; ++k) {
        const Probe& l = probes[static_cast<size_t>(k) - 1];
        const Probe& c = probes[static_cast<size_t>(k)];
        const Probe& r = probes[static_cast<size_t>(k) + 1];
        if (l.serial_valid && c.serial_valid && r.serial_valid && c.serial <= l.serial &&
            c.serial <= r.serial && c.serial < l.serial + r.serial)
          minimum(k - 1.0, k + 1.0);
      }
    std::sort(points_.begin(), points_.end(), [](const SingularPoint& x, const SingularPoint& y) {
      return x.parameter < y.parameter;
    });
    return std::move(points_);
  }

 private:
  Probe probe(double p) {
    Probe r;
    r.closes = an_.measure(param_.at(p), m_);
    if (!r.closes) return r;
    r.parallel = m_.parallel_distance;
    r.serial_valid = m_.count > 0;
    r.serial = m_.serial_distance;
    return r;
  }

  // The boundary of the domain where the loops close, between p_in (closes)
  // and p_out (does not): a type II singularity, reported on the closing side.
  void boundary(double p_in, double p_out) {
    while (std::abs(p_out - p_in) > kParameterTolerance) {
      const double mid = 0.5 * (p_in + p_out);
      (an_.measure(param_.at(mid), m_) ? p_in : p_out) = mid;
    }
    add(p_in, true);
  }

  // A root of the serial (serial = true) or parallel distance between pa and pb.
  void signChange(double pa, double fa, double pb, double fb, bool serial) {
    double lo = pa, flo = fa, hi = pb, fhi = fb;
    int stuck = 0;  // the Illinois modification: halve the end that stays
    double width = hi - lo;
    for (int it = 0; it < kMaxRefineSteps && hi - lo > kParameterTolerance; ++it) {
      double p = (lo * fhi - hi * flo) / (fhi - flo);
      // Safeguard: bisect when the secant leaves the bracket or stalls.
      if (!(p > lo && p < hi) || hi - lo > 0.5 * width) p = 0.5 * (lo + hi);
      width = hi - lo;
      const Probe pr = probe(p);
      if (!pr.closes) {  // the loops stop closing inside the bracket
        boundary(lo, p);
        return;
      }
      if (serial && !pr.serial_valid) return;  // a type II inside: reported by its own search
      const double f = serial ? pr.serial : pr.parallel;
      if (f == 0.0) {
        lo = hi = p;
        break;
      }
      if ((f < 0.0) == (flo < 0.0)) {
        lo = p;
        flo = f;
        if (stuck == 1) fhi *= 0.5;
        stuck = 1;
      } else {
        hi = p;
        fhi = f;
        if (stuck == -1) flo *= 0.5;
        stuck = -1;
      }
    }
    const double p = std::abs(flo) <= std::abs(fhi) ? lo : hi;
    const Probe pr = probe(p);
    // A sign change through a pole (the serial distance of a loop model across
    // a type II) refines to a point that is not singular: not reported.
    const double f = serial ? pr.serial : pr.parallel;
    if (pr.closes && std::abs(f) < tol_) add(p, false);
  }

  // Golden-section search of the unsigned serial distance's minimum on [a, b].
  void minimum(double a, double b) {
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    Probe p1 = probe(x1), p2 = probe(x2);
    for (int it = 0; it < kMaxRefineSteps && b - a > kParameterTolerance; ++it) {
      if (!p1.closes || !p2.closes || !p1.serial_valid || !p2.serial_valid) return;
      if (p1.serial <= p2.serial) {
        b = x2;
        x2 = x1;
        p2 = p1;
        x1 = b - g * (b - a);
        p1 = probe(x1);
      } else {
        a = x1;
        x1 = x2;
        p1 = p2;
        x2 = a + g * (b - a);
        p2 = probe(x2);
      }
    }
    const double p = 0.5 * (a + b);
    const Probe pr = probe(p);
    if (pr.closes && pr.serial_valid && pr.serial < tol_) add(p, false);
  }

  void add(double p, bool closure_boundary) {
    const VectorX q = param_.at(p);
    for (const SingularPoint& s : points_)
      if ((s.q - q).cwiseAbs().maxCoeff() < 1e-8) return;  // found twice (a sample and a bracket)
    SingularPoint sp;
    sp.q = q;
    sp.parameter = p;
    sp.segment = std::min(static_cast<int>(std::floor(p)), static_cast<int>(path_.size()) - 2);
    sp.segment = std::max(sp.segment, 0);
    sp.report = an_.analyze(q);
    if (closure_boundary) {
      // The edge of the actuated domain is a type II singularity, whatever
      // distance the last closing configuration, 1e-10 inside, still shows.
      sp.report.type = SingularityType::Parallel;
    }
    sp.type = sp.report.type;
    sp.distance = sp.type == SingularityType::Serial ? sp.report.serial_distance
                                                     : sp.report.parallel_distance;
    points_.push_back(std::move(sp));
  }

  SingularityAnalyzer& an_;
  const std::vector<VectorX>& path_;
  PathParam param_;
  double tol_;
  SingularityMeasures m_;
  std::vector<SingularPoint> points_;
};

}  // namespace

std::vector<SingularPoint> findSingularitiesAlongPath(SingularityAnalyzer& analyzer,
                                                      const std::vector<VectorX>& path) {
  const Model& m = analyzer.model();
  for (size_t k = 0; k < path.size(); ++k)
    if (path[k].size() != m.nq)
      throw ArgumentError("findSingularitiesAlongPath: configuration " + std::to_string(k) +
                          " has " + std::to_string(path[k].size()) + " entries; model '" + m.name +
                          "' takes " + std::to_string(m.nq));
  if (path.empty()) return {};
  return PathSearch(analyzer, path).run();
}

std::vector<SingularPoint> findSingularitiesOnGrid(SingularityAnalyzer& analyzer, ConstVectorRef q0,
                                                   const std::vector<int>& joints,
                                                   const VectorX& lower, const VectorX& upper,
                                                   const std::vector<int>& counts) {
  const Model& m = analyzer.model();
  const std::string who = "findSingularitiesOnGrid: ";
  checkConfiguration(m, q0);
  const size_t dims = joints.size();
  if (dims == 0) throw ArgumentError(who + "no joint to grid over");
  if (static_cast<size_t>(lower.size()) != dims || static_cast<size_t>(upper.size()) != dims ||
      counts.size() != dims)
    throw ArgumentError(who + "joints, lower, upper and counts must have the same size (" +
                        std::to_string(dims) + ")");
  std::vector<char> scalar(static_cast<size_t>(m.nq), 0);
  for (int b = 1; b < m.nbodies; ++b)
    if (!m.isCoupled(b) && m.nq_joint[b] == 1 && m.nv_joint[b] == 1)
      scalar[static_cast<size_t>(m.idx_q[b])] = 1;
  for (size_t d = 0; d < dims; ++d) {
    const std::string j = "joint entry " + std::to_string(joints[d]);
    if (joints[d] < 0 || joints[d] >= m.nq || scalar[static_cast<size_t>(joints[d])] == 0)
      throw ArgumentError(who + j + " is not the q entry of a one-coordinate independent joint");
    if (!std::isfinite(lower(d)) || !std::isfinite(upper(d)) || !(lower(d) < upper(d)))
      throw ArgumentError(who + j + ": the range must be finite with lower < upper");
    if (counts[d] < 2) throw ArgumentError(who + j + ": a grid needs at least 2 points per joint");
    for (size_t e = 0; e < d; ++e)
      if (joints[e] == joints[d]) throw ArgumentError(who + j + " is listed twice");
  }
  auto value = [&](size_t d, int i) {
    return lower(d) + (upper(d) - lower(d)) * static_cast<double>(i) / (counts[d] - 1);
  };
  std::vector<SingularPoint> out;
  int line = 0;
  std::vector<int> idx(dims, 0);
  // Every grid line along each axis in turn: the path search does the rest.
  for (size_t axis = 0; axis < dims; ++axis) {
    std::fill(idx.begin(), idx.end(), 0);
    for (bool more = true; more; ++line) {
      std::vector<VectorX> path;
      for (int i = 0; i < counts[axis]; ++i) {
        VectorX q = q0;
        for (size_t d = 0; d < dims; ++d) q(joints[d]) = value(d, d == axis ? i : idx[d]);
        path.push_back(std::move(q));
      }
      for (SingularPoint& p : findSingularitiesAlongPath(analyzer, path)) {
        bool seen = false;
        for (const SingularPoint& s : out)
          if ((s.q - p.q).cwiseAbs().maxCoeff() < 1e-8) seen = true;
        if (seen) continue;
        p.segment = line;
        out.push_back(std::move(p));
      }
      // The next combination of the other axes' indices.
      more = false;
      for (size_t d = 0; d < dims; ++d) {
        if (d == axis) continue;
        if (++idx[d] < counts[d]) {
          more = true;
          break;
        }
        idx[d] = 0;
      }
    }
  }
  return out;
}

}  // namespace modyn
