#pragma once
// Minimal line plots of time series as standalone SVG files (for examples and
// simulation output; no plotting dependency needed to look at a trajectory).
#include <string>
#include <vector>

namespace modyn {

struct PlotSeries {
  std::string name;
  std::vector<double> values;  // one per time sample
};

// Writes an SVG line plot of the series over t; throws Error if the file cannot
// be written or the series lengths differ from t.
void writeSvgPlot(const std::string& path, const std::string& title, const std::string& y_label,
                  const std::vector<double>& t, const std::vector<PlotSeries>& series);

}  // namespace modyn
