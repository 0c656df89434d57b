#pragma once
// A Canvas that writes SVG text: real <text> elements (readable by a parser or
// a search), <g id> groups, clip paths for clipped groups.
#include <sstream>
#include <string>

#include "io/plot/canvas.hpp"

namespace modyn::plot {

class SvgCanvas final : public Canvas {
 public:
  SvgCanvas(int width, int height);
  // The finished document (closes the <svg> element; call once, at the end).
  std::string finish();

  void beginGroup(const std::string& id, const std::optional<Rect>& clip) override;
  void endGroup() override;
  void line(Point a, Point b, Rgb color, double width) override;
  void polyline(const std::vector<Point>& points, Rgb color, double width) override;
  void circle(Point centre, double radius, Rgb fill) override;
  void fillRect(const Rect& r, Rgb fill, const std::string& id) override;
  void text(Point at, const std::string& s, double size, Anchor anchor, double degrees,
            Rgb color) override;

 private:
  std::ostringstream out_;
  int clips_ = 0;  // clip paths written so far (their ids are clip0, clip1, ...)
};

}  // namespace modyn::plot
