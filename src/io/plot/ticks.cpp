// Nice tick values and their labels (see ticks.hpp).
#include "io/plot/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace modyn::plot {

Ticks niceTicks(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * p;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw * (1 - 1e-9)) {
      step = m * p;
      break;
    }
  }
  Ticks t;
  t.step = step;
  // Integer multiples of step, so that 0.3 is written as 3 * 0.1 and not as
  // 0.1 + 0.1 + 0.1; the tolerance keeps a tick that falls on a bound.
  const double tol = 1e-9 * step;
  const double k0 = std::ceil((lo - tol) / step), k1 = std::floor((hi + tol) / step);
  // Counted, not stepped until past hi: over a range of a few ulps k0 is
  // beyond 2^53, where k0 + 1 == k0.
  const double n = std::min(k1 - k0 + 1, 1000.0);
  for (int i = 0; i < n; ++i) {
    const double v = (k0 + i) * step;
    t.values.push_back(v == 0 ? 0.0 : v);  // no "-0"
  }
  return t;
}

std::string formatTick(double v, double step) {
  if (std::abs(v) < 1e-12 * step) v = 0;
  const double mag = std::max(std::abs(v), step);
  char buf[64];
  if (step < 1e-4 || mag >= 1e7) {
    // As many significant digits as separate neighbouring ticks.
    const int digits = std::clamp(static_cast<int>(std::ceil(std::log10(mag / step))) + 1, 1, 15);
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  } else {
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  return buf;
}

}  // namespace modyn::plot
