// The layout of a figure on a Canvas (see figure_layout.hpp).
#include "io/plot/figure_layout.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>

#include "io/plot/colors.hpp"
#include "io/plot/ticks.hpp"
#include "modyn/errors.hpp"

namespace modyn::plot {

namespace {

constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kWhite{255, 255, 255};
constexpr double kTitleSize = 16, kLabelSize = 13, kTickSize = 11, kLegendSize = 12;
constexpr double kTickLength = 5;
constexpr int kColorBarStrips = 64;

// About the width of `s` in DejaVu Sans (0.6 em a character on average): for
// margins only, the text itself is placed by its anchor.
double textWidth(const std::string& s, double size) {
  size_t chars = 0;
  for (unsigned char c : s) chars += (c & 0xC0) != 0x80;  // UTF-8 code points
  return 0.6 * size * static_cast<double>(chars);
}

std::string axisTitle(const std::string& label, const std::string& unit) {
  return unit.empty() ? label : label + " [" + unit + "]";
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

// Points padded by 5 % of their range (a single value, or values within 1e-12
// of each other relative to their size, by 10 % of itself, or 1), joined with
// the image extents; then the bounds given override.
Range axisRange(const Range& points, const Range& images, double given_lo, double given_hi,
                const std::string& what, const std::string& where) {
  Range r;
  if (!points.empty()) {
    double pad = 0.05 * (points.hi - points.lo);
    const double size = std::max(std::abs(points.lo), std::abs(points.hi));
    if (pad <= 1e-12 * size || pad == 0) pad = size != 0 ? 0.1 * size : 1.0;
    r = {points.lo - pad, points.hi + pad};
  }
  if (!images.empty()) {
    r.add(images.lo);
    r.add(images.hi);
  }
  if (r.empty()) r = {0, 1};  // only markers or images on the other axis
  if (!std::isnan(given_lo)) r.lo = given_lo;
  if (!std::isnan(given_hi)) r.hi = given_hi;
  if (!(r.lo < r.hi)) {
    std::ostringstream s;
    s << where << ": " << what << " range [" << r.lo << ", " << r.hi
      << "] is empty: a given bound is beyond the data on the other side";
    throw Error(s.str());
  }
  return r;
}

struct LegendEntry {
  std::string name;
  Rgb color;
  bool is_line;
};

// Everything placed before drawing.
struct Layout {
  double width = 0, height = 0;
  Rect plot;  // the data rectangle, integer pixel edges
  Range x, y, c;
  bool colored = false;
  std::vector<LegendEntry> legend;
  std::vector<Rgb> line_colors, scatter_colors;
  double legend_x = 0, legend_y = 0;  // top left of the legend
  Rect bar;                           // the colour bar
  double bar_label_x = 0;             // the baseline of its rotated label

  Point map(double u, double v) const {
    return {plot.x + (u - x.lo) / (x.hi - x.lo) * plot.w,
            plot.y + plot.h - (v - y.lo) / (y.hi - y.lo) * plot.h};
  }
  double colorT(double v) const { return (v - c.lo) / (c.hi - c.lo); }
};

Layout makeLayout(const Figure& f, int width, int height, const std::string& where) {
  Layout L;
  L.width = width;
  L.height = height;

  Range px, py, ix, iy, c;
  for (const Line& l : f.lines) {
    for (double v : l.x) px.add(v);
    for (double v : l.y) py.add(v);
  }
  for (const Scatter& s : f.scatters) {
    for (double v : s.x) px.add(v);
    for (double v : s.y) py.add(v);
    for (double v : s.value) c.add(v);
    L.colored = L.colored || !s.value.empty();
  }
  for (const Marker& m : f.markers) {
    px.add(m.x);
    py.add(m.y);
  }
  for (const Image& im : f.images) {
    ix.add(im.x0);
    ix.add(im.x1);
    iy.add(im.y0);
    iy.add(im.y1);
    for (double v : im.values)
      if (std::isfinite(v)) c.add(v);
    L.colored = true;
  }
  L.x = axisRange(px, ix, f.x.min, f.x.max, "x axis", where);
  L.y = axisRange(py, iy, f.y.min, f.y.max, "y axis", where);
  if (L.colored) {
    if (c.empty()) c = {0, 1};  // only empty cells
    if (c.lo == c.hi) c = {c.lo - 0.5, c.hi + 0.5};
    if (!std::isnan(f.color.min)) c.lo = f.color.min;
    if (!std::isnan(f.color.max)) c.hi = f.color.max;
    if (!(c.lo < c.hi)) {
      std::ostringstream s;
      s << where << ": colour bar range [" << c.lo << ", " << c.hi
        << "] is empty: a given bound is beyond the values on the other side";
      throw Error(s.str());
    }
    L.c = c;
  }

  // Colours and legend: lines, then one-colour scatters.
  size_t series = 0;
  for (const Line& l : f.lines) {
    L.line_colors.push_back(seriesColor(series++));
    if (!l.name.empty()) L.legend.push_back({l.name, L.line_colors.back(), true});
  }
  for (const Scatter& s : f.scatters) {
    L.scatter_colors.push_back(s.value.empty() ? seriesColor(series++) : Rgb{});
    if (s.value.empty() && !s.name.empty())
      L.legend.push_back({s.name, L.scatter_colors.back(), false});
  }

  // Margins from the labels they hold. The y tick labels are measured on the
  // range before an equal aspect widens it (a close estimate: same step).
  const double top = f.title.empty() ? 16 : 40;
  const double bottom = kTickLength + 4 + kTickSize + 10 + kLabelSize + 12;
  double y_labels = 0;
  const Ticks yt0 = niceTicks(L.y.lo, L.y.hi, std::max(2, (height - 100) / 60));
  for (double v : yt0.values)
    y_labels = std::max(y_labels, textWidth(formatTick(v, yt0.step), kTickSize));
  const double left = 10 + kLabelSize + 10 + y_labels + 4 + kTickLength;
  double legend_w = 0;
  for (const LegendEntry& e : L.legend)
    legend_w = std::max(legend_w, 12 + 24 + 6 + textWidth(e.name, kLegendSize) + 8);
  const double legend_h = L.legend.empty() ? 0 : 18.0 * L.legend.size() + 4;
  double bar_w = 0, bar_labels = 0;
  if (L.colored) {
    const Ticks ct = niceTicks(L.c.lo, L.c.hi, 5);
    for (double v : ct.values)
      bar_labels = std::max(bar_labels, textWidth(formatTick(v, ct.step), kTickSize));
    bar_w = 16 + 16 + kTickLength + 4 + bar_labels + 8 + kLabelSize + 8;
  }
  // The colour bar goes below the legend, or beside it when that leaves it
  // less than 80 pixels.
  const double plot_h_guess = height - top - bottom;
  const bool bar_beside = L.colored && !L.legend.empty() && plot_h_guess - legend_h - 16 < 80;
  const double right = std::max(20.0, bar_beside ? legend_w + bar_w : std::max(legend_w, bar_w));

  L.plot.x = std::round(left);
  L.plot.y = std::round(top);
  L.plot.w = std::round(width - right - left);
  L.plot.h = std::round(height - bottom - top);
  if (L.plot.w < 40 || L.plot.h < 40) {
    throw Error(where + ": a figure of " + std::to_string(width) + " x " + std::to_string(height) +
                " pixels leaves no room for the plot beside its labels and legend");
  }
  if (f.equal_aspect) {
    const double sx = L.plot.w / (L.x.hi - L.x.lo), sy = L.plot.h / (L.y.hi - L.y.lo);
    const double s = std::min(sx, sy);
    Range& wide = sx > sy ? L.x : L.y;
    const double half = 0.5 * (sx > sy ? L.plot.w : L.plot.h) / s, mid = 0.5 * (wide.lo + wide.hi);
    wide = {mid - half, mid + half};
  }
  const double right_x = L.plot.x + L.plot.w;
  L.legend_x = right_x + 12;
  L.legend_y = L.plot.y;
  if (L.colored) {
    const double bx = (bar_beside ? right_x + legend_w : right_x) + 16;
    const double by = bar_beside || L.legend.empty() ? L.plot.y : L.plot.y + legend_h + 16;
    L.bar = {bx, by, 16, L.plot.y + L.plot.h - by};
    L.bar_label_x = bx + 16 + kTickLength + 4 + bar_labels + 8 + 0.8 * kLabelSize;
  }
  return L;
}

void drawImages(const Figure& f, const Layout& L, Canvas& cv) {
  for (size_t k = 0; k < f.images.size(); ++k) {
    const Image& im = f.images[k];
    cv.beginGroup("image-" + std::to_string(k), L.plot);
    const double dx = (im.x1 - im.x0) / im.nx, dy = (im.y1 - im.y0) / im.ny;
    for (int j = 0; j < im.ny; ++j) {
      for (int i = 0; i < im.nx; ++i) {
        const double v = im.values[static_cast<size_t>(j) * im.nx + i];
        if (!std::isfinite(v)) continue;  // empty: the background shows
        const Point a = L.map(im.x0 + i * dx, im.y0 + (j + 1) * dy);
        const Point b = L.map(im.x0 + (i + 1) * dx, im.y0 + j * dy);
        cv.fillRect({a.x, a.y, b.x - a.x, b.y - a.y}, viridis(L.colorT(v)), "");
      }
    }
    cv.endGroup();
  }
}

void drawData(const Figure& f, const Layout& L, Canvas& cv) {
  for (size_t k = 0; k < f.scatters.size(); ++k) {
    const Scatter& s = f.scatters[k];
    cv.beginGroup("scatter-" + std::to_string(k), L.plot);
    for (size_t i = 0; i < s.x.size(); ++i) {
      const Rgb color = s.value.empty() ? L.scatter_colors[k] : viridis(L.colorT(s.value[i]));
      cv.circle(L.map(s.x[i], s.y[i]), s.radius, color);
    }
    cv.endGroup();
  }
  for (size_t k = 0; k < f.lines.size(); ++k) {
    const Line& l = f.lines[k];
    cv.beginGroup("line-" + std::to_string(k), L.plot);
    std::vector<Point> points(l.x.size());
    for (size_t i = 0; i < l.x.size(); ++i) points[i] = L.map(l.x[i], l.y[i]);
    if (!points.empty()) cv.polyline(points, L.line_colors[k], 1.5);
    cv.endGroup();
  }
  if (!f.markers.empty()) {
    cv.beginGroup("markers", L.plot);
    // Black on a white halo and the label on a white box: markers sit where
    // a heat map is darkest (a singular configuration at the colour bar's min).
    for (const Marker& m : f.markers) {
      const Point p = L.map(m.x, m.y);
      for (const auto& [color, width] : {std::pair{kWhite, 4.0}, std::pair{kBlack, 1.5}}) {
        cv.line({p.x - 5, p.y - 5}, {p.x + 5, p.y + 5}, color, width);
        cv.line({p.x - 5, p.y + 5}, {p.x + 5, p.y - 5}, color, width);
      }
      if (m.label.empty()) continue;
      cv.fillRect({p.x + 6, p.y - 8 - kTickSize, textWidth(m.label, kTickSize) + 4, kTickSize + 4},
                  kWhite, "");
      cv.text({p.x + 8, p.y - 7}, m.label, kTickSize, Anchor::Start, 0, kBlack);
    }
    cv.endGroup();
  }
}

void drawAxes(const Figure& f, const Layout& L, Canvas& cv) {
  const Rect& p = L.plot;
  // The frame just outside the data rectangle, on pixel centres: a crisp
  // one-pixel line that covers no data.
  const double x0 = p.x - 0.5, x1 = p.x + p.w + 0.5, y0 = p.y - 0.5, y1 = p.y + p.h + 0.5;
  cv.beginGroup("axes", std::nullopt);
  cv.line({x0, y1}, {x1, y1}, kBlack, 1);
  cv.line({x0, y0}, {x0, y1}, kBlack, 1);
  cv.line({x0, y0}, {x1, y0}, kBlack, 1);
  cv.line({x1, y0}, {x1, y1}, kBlack, 1);
  cv.endGroup();

  const Ticks xt = niceTicks(L.x.lo, L.x.hi, std::max(2, static_cast<int>(p.w / 90)));
  cv.beginGroup("x-ticks", std::nullopt);
  for (double v : xt.values) {
    const double x = L.map(v, 0).x;
    cv.line({x, y1}, {x, y1 + kTickLength}, kBlack, 1);
    cv.text({x, y1 + kTickLength + 3 + kTickSize}, formatTick(v, xt.step), kTickSize,
            Anchor::Middle, 0, kBlack);
  }
  cv.endGroup();
  const Ticks yt = niceTicks(L.y.lo, L.y.hi, std::max(2, static_cast<int>(p.h / 60)));
  cv.beginGroup("y-ticks", std::nullopt);
  for (double v : yt.values) {
    const double y = L.map(0, v).y;
    cv.line({x0 - kTickLength, y}, {x0, y}, kBlack, 1);
    cv.text({x0 - kTickLength - 3, y + 0.36 * kTickSize}, formatTick(v, yt.step), kTickSize,
            Anchor::End, 0, kBlack);
  }
  cv.endGroup();

  if (!f.title.empty()) {
    cv.beginGroup("title", std::nullopt);
    cv.text({L.width / 2, 26}, f.title, kTitleSize, Anchor::Middle, 0, kBlack);
    cv.endGroup();
  }
  cv.beginGroup("x-label", std::nullopt);
  cv.text({p.x + p.w / 2, L.height - 12}, axisTitle(f.x.label, f.x.unit), kLabelSize,
          Anchor::Middle, 0, kBlack);
  cv.endGroup();
  cv.beginGroup("y-label", std::nullopt);
  cv.text({10 + kLabelSize, p.y + p.h / 2}, axisTitle(f.y.label, f.y.unit), kLabelSize,
          Anchor::Middle, -90, kBlack);
  cv.endGroup();
}

void drawLegend(const Layout& L, Canvas& cv) {
  if (L.legend.empty()) return;
  cv.beginGroup("legend", std::nullopt);
  for (size_t k = 0; k < L.legend.size(); ++k) {
    const LegendEntry& e = L.legend[k];
    const double y = L.legend_y + 10 + 18.0 * k;
    if (e.is_line)
      cv.line({L.legend_x, y}, {L.legend_x + 24, y}, e.color, 2);
    else
      cv.circle({L.legend_x + 12, y}, 4, e.color);
    cv.text({L.legend_x + 30, y + 0.36 * kLegendSize}, e.name, kLegendSize, Anchor::Start, 0,
            kBlack);
  }
  cv.endGroup();
}

void drawColorBar(const Figure& f, const Layout& L, Canvas& cv) {
  if (!L.colored) return;
  const Rect& b = L.bar;
  // Strip k shows the colour of t = k / (n - 1) and covers the heights nearest
  // to it, so that the bottom is exactly the colour of min and the top of max.
  cv.beginGroup("colorbar", std::nullopt);
  const double n1 = kColorBarStrips - 1;
  for (int k = 0; k < kColorBarStrips; ++k) {
    const double t_lo = std::max(0.0, (k - 0.5) / n1), t_hi = std::min(1.0, (k + 0.5) / n1);
    const double y_top = b.y + b.h * (1 - t_hi), y_bottom = b.y + b.h * (1 - t_lo);
    cv.fillRect({b.x, y_top, b.w, y_bottom - y_top}, viridis(k / n1), "");
  }
  cv.endGroup();
  const Ticks ct = niceTicks(L.c.lo, L.c.hi, 5);
  cv.beginGroup("colorbar-ticks", std::nullopt);
  const double right = b.x + b.w;
  for (double v : ct.values) {
    const double y = b.y + b.h * (1 - L.colorT(v));
    cv.line({right, y}, {right + kTickLength, y}, kBlack, 1);
    cv.text({right + kTickLength + 3, y + 0.36 * kTickSize}, formatTick(v, ct.step), kTickSize,
            Anchor::Start, 0, kBlack);
  }
  cv.endGroup();
  cv.beginGroup("colorbar-label", std::nullopt);
  cv.text({L.bar_label_x, b.y + b.h / 2}, axisTitle(f.color.label, f.color.unit), kLabelSize,
          Anchor::Middle, -90, kBlack);
  cv.endGroup();
}

}  // namespace

void drawFigure(const Figure& f, Canvas& canvas, int width, int height, const std::string& where) {
  const Layout L = makeLayout(f, width, height, where);
  canvas.fillRect({0, 0, L.width, L.height}, kWhite, "background");
  canvas.fillRect(L.plot, kWhite, "plot-area");
  drawImages(f, L, canvas);
  drawData(f, L, canvas);
  drawAxes(f, L, canvas);
  drawLegend(L, canvas);
  drawColorBar(f, L, canvas);
}

}  // namespace modyn::plot
