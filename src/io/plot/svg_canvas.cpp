// SVG backend of the plot layer (see svg_canvas.hpp).
#include "io/plot/svg_canvas.hpp"

#include <cstdio>

namespace modyn::plot {

namespace {

std::string svgEscape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string hex(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

// Pixel coordinates to 1/100 pixel: finer than any screen, short files.
std::string pixels(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

}  // namespace

SvgCanvas::SvgCanvas(int width, int height) {
  out_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
       << "\" viewBox=\"0 0 " << width << ' ' << height
       << "\" font-family=\"DejaVu Sans, sans-serif\">\n";
}

std::string SvgCanvas::finish() {
  out_ << "</svg>\n";
  return out_.str();
}

void SvgCanvas::beginGroup(const std::string& id, const std::optional<Rect>& clip) {
  if (clip) {
    out_ << "<clipPath id=\"clip" << clips_ << "\"><rect x=\"" << pixels(clip->x) << "\" y=\""
         << pixels(clip->y) << "\" width=\"" << pixels(clip->w) << "\" height=\"" << pixels(clip->h)
         << "\"/></clipPath>\n";
  }
  out_ << "<g id=\"" << svgEscape(id) << '"';
  if (clip) out_ << " clip-path=\"url(#clip" << clips_++ << ")\"";
  out_ << ">\n";
}

void SvgCanvas::endGroup() {
  out_ << "</g>\n";
}

void SvgCanvas::line(Point a, Point b, Rgb color, double width) {
  out_ << "<line x1=\"" << pixels(a.x) << "\" y1=\"" << pixels(a.y) << "\" x2=\"" << pixels(b.x)
       << "\" y2=\"" << pixels(b.y) << "\" stroke=\"" << hex(color) << "\" stroke-width=\""
       << pixels(width) << "\"/>\n";
}

void SvgCanvas::polyline(const std::vector<Point>& points, Rgb color, double width) {
  out_ << "<polyline fill=\"none\" stroke=\"" << hex(color) << "\" stroke-width=\"" << pixels(width)
       << "\" stroke-linejoin=\"round\" points=\"";
  for (size_t k = 0; k < points.size(); ++k)
    out_ << (k ? " " : "") << pixels(points[k].x) << ',' << pixels(points[k].y);
  out_ << "\"/>\n";
}

void SvgCanvas::circle(Point centre, double radius, Rgb fill) {
  out_ << "<circle cx=\"" << pixels(centre.x) << "\" cy=\"" << pixels(centre.y) << "\" r=\""
       << pixels(radius) << "\" fill=\"" << hex(fill) << "\"/>\n";
}

void SvgCanvas::fillRect(const Rect& r, Rgb fill, const std::string& id) {
  out_ << "<rect";
  if (!id.empty()) out_ << " id=\"" << svgEscape(id) << '"';
  out_ << " x=\"" << pixels(r.x) << "\" y=\"" << pixels(r.y) << "\" width=\"" << pixels(r.w)
       << "\" height=\"" << pixels(r.h) << "\" fill=\"" << hex(fill)
       << "\" shape-rendering=\"crispEdges\"/>\n";
}

void SvgCanvas::text(Point at, const std::string& s, double size, Anchor anchor, double degrees,
                     Rgb color) {
  static constexpr const char* kAnchors[] = {"start", "middle", "end"};
  out_ << "<text x=\"" << pixels(at.x) << "\" y=\"" << pixels(at.y) << "\" font-size=\""
       << pixels(size) << "\" text-anchor=\"" << kAnchors[static_cast<int>(anchor)] << '"';
  if (color != Rgb{}) out_ << " fill=\"" << hex(color) << '"';
  if (degrees != 0)
    out_ << " transform=\"rotate(" << pixels(degrees) << ' ' << pixels(at.x) << ' ' << pixels(at.y)
         << ")\"";
  out_ << '>' << svgEscape(s) << "</text>\n";
}

}  // namespace modyn::plot
