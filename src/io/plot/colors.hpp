#pragma once
// The colours of figures: a perceptually ordered colour map for values and a
// palette of distinct colours for series.
#include <cstddef>

#include "io/plot/canvas.hpp"

namespace modyn::plot {

// Viridis at t in [0, 1] (clamped; NaN gives t = 0): linear interpolation in
// sRGB between nine samples of matplotlib's viridis, #440154 at 0 to #fde725
// at 1.
Rgb viridis(double t);

// The colour of series k (lines and one-colour scatters, counted together).
Rgb seriesColor(std::size_t k);

}  // namespace modyn::plot
