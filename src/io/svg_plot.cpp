#include "modyn/io/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "modyn/errors.hpp"

namespace modyn {

namespace {
std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}
}  // namespace

void writeSvgPlot(const std::string& path, const std::string& title, const std::string& y_label,
                  const std::vector<double>& t, const std::vector<PlotSeries>& series) {
  if (t.size() < 2) throw Error("writeSvgPlot: need at least two time samples");
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : series) {
    if (s.values.size() != t.size())
      throw Error("writeSvgPlot: series '" + s.name + "' has " + std::to_string(s.values.size()) +
                  " samples, time has " + std::to_string(t.size()));
    for (double v : s.values) {
      if (!std::isfinite(v))
        throw Error("writeSvgPlot: series '" + s.name + "' has a non-finite value");
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(hi > lo)) {
    lo -= 1.0;
    hi += 1.0;
  }
  const double W = 800, H = 420, L = 70, R = 170, T = 40, B = 50;
  const double t0 = t.front(), t1 = t.back();
  auto X = [&](double x) { return L + (x - t0) / (t1 - t0) * (W - L - R); };
  auto Y = [&](double y) { return T + (hi - y) / (hi - lo) * (H - T - B); };
  static const char* colors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                 "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
      << escape(title) << "</text>\n";
  for (int k = 0; k <= 5; ++k) {  // grid and tick labels
    const double yv = lo + (hi - lo) * k / 5.0, xv = t0 + (t1 - t0) * k / 5.0;
    svg << "<line x1=\"" << L << "\" x2=\"" << W - R << "\" y1=\"" << Y(yv) << "\" y2=\"" << Y(yv)
        << "\" stroke=\"#ddd\"/>\n<text x=\"" << L - 6 << "\" y=\"" << Y(yv) + 4
        << "\" text-anchor=\"end\">" << std::setprecision(3) << yv << "</text>\n"
        << "<text x=\"" << X(xv) << "\" y=\"" << H - B + 18 << "\" text-anchor=\"middle\">" << xv
        << "</text>\n";
  }
  svg << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\""
      << H - T - B << "\" fill=\"none\" stroke=\"black\"/>\n"
      << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12
      << "\" text-anchor=\"middle\">time [s]</text>\n"
      << "<text x=\"16\" y=\"" << (T + H - B) / 2 << "\" transform=\"rotate(-90 16 "
      << (T + H - B) / 2 << ")\" text-anchor=\"middle\">" << escape(y_label) << "</text>\n";
  for (size_t s = 0; s < series.size(); ++s) {
    const char* c = colors[s % 8];
    svg << "<polyline fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.5\" points=\"";
    const size_t stride = std::max<size_t>(1, t.size() / 2000);
    for (size_t i = 0; i < t.size(); i += stride)
      svg << X(t[i]) << ',' << Y(series[s].values[i]) << ' ';
    svg << "\"/>\n<line x1=\"" << W - R + 12 << "\" x2=\"" << W - R + 32 << "\" y1=\""
        << T + 12 + 18 * s << "\" y2=\"" << T + 12 + 18 * s << "\" stroke=\"" << c
        << "\" stroke-width=\"2\"/>\n<text x=\"" << W - R + 38 << "\" y=\"" << T + 16 + 18 * s
        << "\">" << escape(series[s].name) << "</text>\n";
  }
  svg << "</svg>\n";
  std::ofstream out(path);
  if (!out) throw Error("writeSvgPlot: cannot write '" + path + "'");
  out << svg.str();
}

}  // namespace modyn
