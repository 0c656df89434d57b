// Time series as an SVG line plot, through the plot layer (modyn/io/plot.hpp).
#include "modyn/io/svg_plot.hpp"

#include <cmath>

#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"

namespace modyn {

void writeSvgPlot(const std::string& path, const std::string& title, const std::string& y_label,
                  const std::vector<double>& t, const std::vector<PlotSeries>& series) {
  if (t.size() < 2) throw Error("writeSvgPlot: need at least two time samples");
  if (series.empty()) throw Error("writeSvgPlot('" + path + "'): no series to plot");
  for (const auto& s : series) {
    if (s.values.size() != t.size())
      throw Error("writeSvgPlot: series '" + s.name + "' has " + std::to_string(s.values.size()) +
                  " samples, time has " + std::to_string(t.size()));
    for (double v : s.values)
      if (!std::isfinite(v))
        throw Error("writeSvgPlot: series '" + s.name + "' has a non-finite value");
  }
  plot::Figure f;
  f.title = title;
  // The time axis spans the samples exactly; the y label carries its own unit
  // ("q [rad]").
  f.x = {"t", "s", t.front(), t.back()};
  f.y.label = y_label;
  for (const auto& s : series) f.lines.push_back({s.name, t, s.values});
  plot::writeSvg(f, path, 800, 420);
}

}  // namespace modyn
