#pragma once
// What the figure layout draws on: pixel coordinates, y down, origin at the top
// left. One implementation a file format (svg_canvas, cairo_canvas); the layout
// (figure_layout.cpp) is written once against this interface.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace modyn::plot {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

struct Point {
  double x = 0, y = 0;
};

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
};

// Where a text's (x, y) is along its baseline.
enum class Anchor { Start, Middle, End };

class Canvas {
 public:
  virtual ~Canvas() = default;
  // Groups name what is drawn inside (the SVG writes <g id="...">, so that a
  // reader finds the plot area, a series or the legend); with `clip`, what is
  // drawn inside is cut to that rectangle. Groups nest.
  virtual void beginGroup(const std::string& id, const std::optional<Rect>& clip) = 0;
  virtual void endGroup() = 0;
  virtual void line(Point a, Point b, Rgb color, double width) = 0;
  virtual void polyline(const std::vector<Point>& points, Rgb color, double width) = 0;
  virtual void circle(Point centre, double radius, Rgb fill) = 0;
  // Filled, without outline and without anti-aliasing of its edges (heat map
  // cells and colour bar strips meet without seams).
  virtual void fillRect(const Rect& r, Rgb fill, const std::string& id) = 0;
  // `size` in pixels; rotated by `degrees` clockwise about (x, y).
  virtual void text(Point at, const std::string& s, double size, Anchor anchor, double degrees,
                    Rgb color) = 0;
};

}  // namespace modyn::plot
