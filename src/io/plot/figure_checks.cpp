// Input checks of a Figure (see figure_checks.hpp).
#include "io/plot/figure_checks.hpp"

#include <cmath>
#include <sstream>

#include "modyn/errors.hpp"

namespace modyn::plot {

namespace {

// "line 'q1' (lines[0])": the element as a user wrote it and where it sits.
std::string elementName(const char* kind, const char* list, size_t k, const std::string& name) {
  std::ostringstream s;
  s << kind << " '" << name << "' (" << list << '[' << k << "])";
  return s.str();
}

void checkPoints(const std::string& what, const std::vector<double>& x,
                 const std::vector<double>& y, const std::string& where) {
  if (x.size() != y.size()) {
    throw Error(where + ": " + what + " has " + std::to_string(x.size()) + " x values but " +
                std::to_string(y.size()) + " y values");
  }
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      std::ostringstream s;
      s << where << ": " << what << " point " << i << " is not finite (x = " << x[i]
        << ", y = " << y[i] << ")";
      throw Error(s.str());
    }
  }
}

// A bound is NaN (from the data) or finite.
void checkBound(const std::string& what, double v, const std::string& where) {
  if (std::isinf(v)) throw Error(where + ": " + what + " is infinite (NaN takes it from the data)");
}

void checkBounds(const std::string& what, double lo, double hi, const std::string& where) {
  checkBound(what + " min", lo, where);
  checkBound(what + " max", hi, where);
  if (!std::isnan(lo) && !std::isnan(hi) && !(lo < hi)) {
    std::ostringstream s;
    s << where << ": " << what << " range [" << lo << ", " << hi << "] is empty (min >= max)";
    throw Error(s.str());
  }
}

}  // namespace

void checkFigure(const Figure& f, int width, int height, const std::string& where) {
  // Below 200 x 150 the labels leave no room for a plot; above 16384 cairo
  // cannot make the surface.
  if (width < 200 || height < 150 || width > 16384 || height > 16384) {
    throw Error(where + ": a figure of " + std::to_string(width) + " x " + std::to_string(height) +
                " pixels (needs 200 x 150 to 16384 x 16384)");
  }
  checkBounds("x axis", f.x.min, f.x.max, where);
  checkBounds("y axis", f.y.min, f.y.max, where);
  checkBounds("colour bar", f.color.min, f.color.max, where);
  bool something = !f.images.empty() || !f.markers.empty();
  for (size_t k = 0; k < f.lines.size(); ++k) {
    const Line& l = f.lines[k];
    checkPoints(elementName("line", "lines", k, l.name), l.x, l.y, where);
    something = something || !l.x.empty();
  }
  for (size_t k = 0; k < f.scatters.size(); ++k) {
    const Scatter& s = f.scatters[k];
    const std::string what = elementName("scatter", "scatters", k, s.name);
    checkPoints(what, s.x, s.y, where);
    if (!s.value.empty() && s.value.size() != s.x.size()) {
      throw Error(where + ": " + what + " has " + std::to_string(s.x.size()) + " points but " +
                  std::to_string(s.value.size()) + " values (empty for one colour)");
    }
    for (size_t i = 0; i < s.value.size(); ++i) {
      if (!std::isfinite(s.value[i]))
        throw Error(where + ": " + what + " value " + std::to_string(i) + " is not finite");
    }
    if (!(s.radius > 0) || !std::isfinite(s.radius)) {
      std::ostringstream m;
      m << where << ": " << what << " has radius " << s.radius << " (needs > 0 pixels)";
      throw Error(m.str());
    }
    something = something || !s.x.empty();
  }
  for (size_t k = 0; k < f.markers.size(); ++k) {
    const Marker& m = f.markers[k];
    if (!std::isfinite(m.x) || !std::isfinite(m.y)) {
      std::ostringstream s;
      s << where << ": " << elementName("marker", "markers", k, m.label)
        << " is not finite (x = " << m.x << ", y = " << m.y << ")";
      throw Error(s.str());
    }
  }
  for (size_t k = 0; k < f.images.size(); ++k) {
    const Image& im = f.images[k];
    const std::string what = "image " + std::to_string(k);
    if (im.nx < 1 || im.ny < 1) {
      throw Error(where + ": " + what + " has a grid of " + std::to_string(im.nx) + " x " +
                  std::to_string(im.ny) + " cells (needs at least 1 x 1)");
    }
    const size_t cells = static_cast<size_t>(im.nx) * static_cast<size_t>(im.ny);
    if (im.values.size() != cells) {
      throw Error(where + ": " + what + " has " + std::to_string(im.values.size()) +
                  " values for its " + std::to_string(im.nx) + " x " + std::to_string(im.ny) +
                  " cells");
    }
    if (!std::isfinite(im.x0) || !std::isfinite(im.x1) || !std::isfinite(im.y0) ||
        !std::isfinite(im.y1) || !(im.x0 < im.x1) || !(im.y0 < im.y1)) {
      std::ostringstream s;
      s << where << ": " << what << " covers [" << im.x0 << ", " << im.x1 << "] x [" << im.y0
        << ", " << im.y1 << "] (needs finite x0 < x1 and y0 < y1)";
      throw Error(s.str());
    }
  }
  if (!something)
    throw Error(where + ": the figure has nothing to draw (no image, point or marker)");
}

}  // namespace modyn::plot
