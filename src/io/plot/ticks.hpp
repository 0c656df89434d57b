#pragma once
// Axis ticks at "nice" values: multiples of 1, 2 or 5 times a power of ten.
#include <string>
#include <vector>

namespace modyn::plot {

struct Ticks {
  double step = 0;
  std::vector<double> values;  // the multiples of step within [lo, hi], ascending
};

// About `target` ticks over [lo, hi] (lo < hi, both finite, target >= 1).
Ticks niceTicks(double lo, double hi, int target);

// `v` written with as many decimals as the step needs ("0.25" for step 0.05,
// "-3" for step 1; exponent notation for very large or small steps).
std::string formatTick(double v, double step);

}  // namespace modyn::plot
