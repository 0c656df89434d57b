// PNG through cairo: a Canvas on a cairo image surface, and writePng.
#include <cairo.h>

#include <memory>
#include <numbers>

#include "io/plot/canvas.hpp"
#include "io/plot/figure_checks.hpp"
#include "io/plot/figure_layout.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"

namespace modyn::plot {

namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

class CairoCanvas final : public Canvas {
 public:
  explicit CairoCanvas(cairo_t* cr) : cr_(cr) {
    // The toy text API finds the font through fontconfig (fonts-dejavu-core).
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  }

  void beginGroup(const std::string&, const std::optional<Rect>& clip) override {
    cairo_save(cr_);
    if (clip) {
      cairo_rectangle(cr_, clip->x, clip->y, clip->w, clip->h);
      cairo_clip(cr_);
    }
  }
  void endGroup() override { cairo_restore(cr_); }

  void line(Point a, Point b, Rgb color, double width) override {
    setColor(color);
    cairo_set_line_width(cr_, width);
    cairo_move_to(cr_, a.x, a.y);
    cairo_line_to(cr_, b.x, b.y);
    cairo_stroke(cr_);
  }
  void polyline(const std::vector<Point>& points, Rgb color, double width) override {
    if (points.empty()) return;
    setColor(color);
    cairo_set_line_width(cr_, width);
    cairo_move_to(cr_, points.front().x, points.front().y);
    for (size_t k = 1; k < points.size(); ++k) cairo_line_to(cr_, points[k].x, points[k].y);
    cairo_stroke(cr_);
  }
  void circle(Point centre, double radius, Rgb fill) override {
    setColor(fill);
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, centre.x, centre.y, radius, 0, 2 * std::numbers::pi);
    cairo_fill(cr_);
  }
  void fillRect(const Rect& r, Rgb fill, const std::string&) override {
    setColor(fill);
    cairo_save(cr_);
    cairo_set_antialias(cr_, CAIRO_ANTIALIAS_NONE);
    cairo_rectangle(cr_, r.x, r.y, r.w, r.h);
    cairo_fill(cr_);
    cairo_restore(cr_);
  }
  void text(Point at, const std::string& s, double size, Anchor anchor, double degrees,
            Rgb color) override {
    setColor(color);
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    const double shift = anchor == Anchor::Start    ? 0
                         : anchor == Anchor::Middle ? -0.5 * e.x_advance
                                                    : -e.x_advance;
    cairo_save(cr_);
    cairo_translate(cr_, at.x, at.y);
    cairo_rotate(cr_, degrees * std::numbers::pi / 180);
    cairo_move_to(cr_, shift, 0);
    cairo_show_text(cr_, s.c_str());
    cairo_restore(cr_);
  }

 private:
  void setColor(Rgb c) { cairo_set_source_rgb(cr_, c.r / 255.0, c.g / 255.0, c.b / 255.0); }
  cairo_t* cr_;
};

}  // namespace

bool pngAvailable() {
  return true;
}

void writePng(const Figure& f, const std::string& path, int width, int height) {
  const std::string where = "plot::writePng('" + path + "')";
  checkFigure(f, width, height, where);
  const std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw Error(where + ": cairo cannot make the image surface: " +
                cairo_status_to_string(cairo_surface_status(surface.get())));
  {
    const std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    CairoCanvas canvas(cr.get());
    drawFigure(f, canvas, width, height, where);
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
      throw Error(where +
                  ": cairo failed to draw: " + cairo_status_to_string(cairo_status(cr.get())));
  }
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), path.c_str());
  if (st != CAIRO_STATUS_SUCCESS)
    throw Error(where + ": cannot write the file (" + cairo_status_to_string(st) + ")");
}

}  // namespace modyn::plot
