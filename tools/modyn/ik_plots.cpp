// modyn ik --plot DIR (ik_plots.hpp).
#include "ik_plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"

namespace modyn::cli {

namespace {

// log10 of an error, an exact 0 drawn at 1e-16 (the plot layer has no log axis).
double log10Error(double e) {
  return std::log10(std::max(e, 1e-16));
}

}  // namespace

std::vector<std::string> writeIkPlots(const std::string& dir, const std::string& title,
                                      const std::vector<IkOutcome>& outcomes) {
  if (outcomes.empty()) throw Error("ik --plot: no targets to plot");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("ik --plot: cannot create directory '" + dir + "': " + ec.message());
  const std::filesystem::path base(dir);
  std::vector<std::string> written;
  const double n = static_cast<double>(outcomes.size());

  // Fraction solved within t: a step curve through the sorted success times.
  std::vector<double> times;
  for (const IkOutcome& o : outcomes)
    if (o.success) times.push_back(o.time_us);
  std::sort(times.begin(), times.end());
  plot::Figure cdf;
  cdf.title = title + ": targets solved within a time";
  cdf.x = {"solve time", "us", 0.0, plot::kAuto};
  cdf.y = {"fraction of targets solved", "", 0.0, 1.0};
  plot::Line curve{
      "solved (" + std::to_string(times.size()) + " of " + std::to_string(outcomes.size()) + ")",
      {0.0},
      {0.0}};
  for (std::size_t k = 0; k < times.size(); ++k) {
    curve.x.push_back(times[k]);
    curve.y.push_back(static_cast<double>(k) / n);
    curve.x.push_back(times[k]);
    curve.y.push_back(static_cast<double>(k + 1) / n);
  }
  if (times.empty()) {  // nothing solved: a flat line at 0 over the slowest attempt
    double slowest = 1.0;
    for (const IkOutcome& o : outcomes) slowest = std::max(slowest, o.time_us);
    curve.x.push_back(slowest);
    curve.y.push_back(0.0);
  }
  cdf.lines.push_back(curve);
  plot::writeSvgAndPng(cdf, (base / "ik_solved_within").string(), written);

  plot::Figure per;
  per.title = title + ": solve time per target";
  per.x = {"target", "", plot::kAuto, plot::kAuto};
  per.y = {"solve time", "us", plot::kAuto, plot::kAuto};
  plot::Scatter ok{"solved", {}, {}, {}, 3.0}, failed{"not solved", {}, {}, {}, 3.0};
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    plot::Scatter& s = outcomes[k].success ? ok : failed;
    s.x.push_back(static_cast<double>(k));
    s.y.push_back(outcomes[k].time_us);
  }
  for (plot::Scatter* s : {&ok, &failed})
    if (!s->x.empty()) per.scatters.push_back(*s);
  plot::writeSvgAndPng(per, (base / "ik_time").string(), written);

  plot::Figure err;
  err.title = title + ": error of the returned configuration";
  err.x = {"target", "", plot::kAuto, plot::kAuto};
  err.y = {"log10 of error", "log10 m or log10 rad", plot::kAuto, plot::kAuto};
  plot::Scatter pos{"position error (m)", {}, {}, {}, 3.0},
      ori{"orientation error (rad)", {}, {}, {}, 3.0};
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    pos.x.push_back(static_cast<double>(k));
    pos.y.push_back(log10Error(outcomes[k].position_error));
    if (outcomes[k].position_only) continue;
    ori.x.push_back(static_cast<double>(k));
    ori.y.push_back(log10Error(outcomes[k].orientation_error));
  }
  err.scatters.push_back(pos);
  if (!ori.x.empty()) err.scatters.push_back(ori);
  plot::writeSvgAndPng(err, (base / "ik_errors").string(), written);
  return written;
}

}  // namespace modyn::cli
