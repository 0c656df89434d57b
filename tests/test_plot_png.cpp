// The plot layer's PNG figures, read back with cairo: a valid file of the
// requested size, data points and heat map cells in their colours at the
// pixels the axis ranges imply (the data rectangle read from the SVG of the
// same figure, whose layout is the same), background for empty cells, dark
// axis lines, rendered text.
#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>

#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"
#include "support/expect_error.hpp"
#include "support/plot_svg.hpp"

using namespace modyn;
using namespace modyn::test;

namespace {

std::string pngTestPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("modyn_test_plot_png_" + name)).string();
}

// A PNG file read back by cairo.
class PngTestImage {
 public:
  explicit PngTestImage(const std::string& path)
      : surface_(cairo_image_surface_create_from_png(path.c_str()), cairo_surface_destroy) {
    cairo_surface_flush(surface_.get());
  }
  bool valid() const { return cairo_surface_status(surface_.get()) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_.get()); }
  int height() const { return cairo_image_surface_get_height(surface_.get()); }
  // The pixel that contains the point (x, y).
  SvgColor at(double x, double y) const {
    const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    EXPECT_TRUE(i >= 0 && j >= 0 && i < width() && j < height()) << x << ", " << y;
    const auto* row =
        cairo_image_surface_get_data(surface_.get()) +
        static_cast<std::ptrdiff_t>(j) * cairo_image_surface_get_stride(surface_.get());
    // RGB24 and ARGB32 alike: a native-endian 32-bit word 0x(AA)RRGGBB.
    const std::uint32_t p = reinterpret_cast<const std::uint32_t*>(row)[i];
    return {static_cast<int>((p >> 16) & 0xff), static_cast<int>((p >> 8) & 0xff),
            static_cast<int>(p & 0xff)};
  }

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
};

void expectPngColor(const SvgColor& got, const SvgColor& want, int tolerance,
                    const std::string& what) {
  EXPECT_LE(std::abs(got.r - want.r), tolerance) << what << ": r " << got.r << " vs " << want.r;
  EXPECT_LE(std::abs(got.g - want.g), tolerance) << what << ": g " << got.g << " vs " << want.g;
  EXPECT_LE(std::abs(got.b - want.b), tolerance) << what << ": b " << got.b << " vs " << want.b;
}

double plotTestPngDistance(const SvgColor& a, const SvgColor& b) {
  return std::hypot(a.r - b.r, a.g - b.g, a.b - b.b);
}

constexpr SvgColor kPngWhite{255, 255, 255};
constexpr SvgColor kViridisLow{0x44, 0x01, 0x54}, kViridisMid{0x21, 0x91, 0x8c},
    kViridisHigh{0xfd, 0xe7, 0x25};

}  // namespace

TEST(PlotPng, PointsAxesAndTextAtTheirPixels) {
  plot::Figure f;
  f.title = "Workspace slice";
  f.x = {"x", "m", 0.0, 1.0};
  f.y = {"z", "m", 0.0, 2.0};
  f.color = {"w", "", 0.0, 1.0};
  // Big points so that their centre pixels are not anti-aliased.
  f.scatters.push_back({"reachable", {0.2, 0.8}, {0.5, 1.5}, {}, 8});
  f.scatters.push_back({"", {0.5, 0.7}, {1.0, 0.4}, {0.0, 1.0}, 8});
  const int width = 640, height = 480;
  const std::string png = pngTestPath("points.png"), svg = pngTestPath("points.svg");
  plot::write(f, png, width, height);
  plot::writeSvg(f, svg, width, height);

  PngTestImage image(png);
  ASSERT_TRUE(image.valid());
  EXPECT_EQ(image.width(), width);
  EXPECT_EQ(image.height(), height);
  tinyxml2::XMLDocument doc;
  const auto* root = loadSvg(doc, svg);
  ASSERT_NE(root, nullptr);
  const SvgPlotArea a = svgPlotArea(root, 0, 1, 0, 2);
  ASSERT_GT(a.w, 200);

  // The one-colour points in their legend colour, the coloured ones in the
  // colour bar's ends.
  const SvgColor series = svgFill(svgAll(svgById(root, "legend"), "circle").at(0));
  EXPECT_GT(plotTestPngDistance(series, kPngWhite), 100);
  for (size_t k = 0; k < 2; ++k) {
    const double x = a.px(f.scatters[0].x[k]), y = a.py(f.scatters[0].y[k]);
    // Radius 8: filled 6 pixels from the centre, white 10 pixels away.
    const std::string what = "point " + std::to_string(k);
    expectPngColor(image.at(x, y), series, 2, what);
    for (const auto& [dx, dy] : {std::pair{6.0, 0.0}, {-6.0, 0.0}, {0.0, 6.0}, {0.0, -6.0}}) {
      expectPngColor(image.at(x + dx, y + dy), series, 2, what + " inside");
      expectPngColor(image.at(x + dx * 10 / 6, y + dy * 10 / 6), kPngWhite, 0, what + " beside");
    }
  }
  expectPngColor(image.at(a.px(0.5), a.py(1.0)), kViridisLow, 2, "value 0");
  expectPngColor(image.at(a.px(0.7), a.py(0.4)), kViridisHigh, 2, "value 1");
  expectPngColor(image.at(a.px(0.35), a.py(1.8)), kPngWhite, 0, "empty plot area");

  // The frame: one-pixel dark lines just outside the data rectangle.
  for (double t : {0.1, 0.33, 0.5, 0.77, 0.9}) {
    const SvgColor left = image.at(a.x - 0.5, a.y + t * a.h);
    const SvgColor bottom = image.at(a.x + t * a.w, a.y + a.h + 0.5);
    EXPECT_LT(std::max({left.r, left.g, left.b}), 40) << "left axis at " << t;
    EXPECT_LT(std::max({bottom.r, bottom.g, bottom.b}), 40) << "bottom axis at " << t;
    expectPngColor(image.at(a.x + 0.5, a.y + t * a.h), kPngWhite, 0, "inside the left axis");
  }
  // Text is drawn: the title's box has dark pixels (the font was found), the
  // space above the plot beside it has none.
  int dark = 0, stray = 0;
  for (int y = 10; y < 32; ++y) {
    for (int x = width / 2 - 60; x < width / 2 + 60; ++x) dark += image.at(x, y).r < 100;
    for (int x = 2; x < 40; ++x) stray += image.at(x, y).r < 100;
  }
  EXPECT_GT(dark, 50);
  EXPECT_EQ(stray, 0);
  std::filesystem::remove(png);
  std::filesystem::remove(svg);
}

TEST(PlotPng, HeatMapCellsInTheirColoursAndEmptyCellsBackground) {
  plot::Figure f;
  f.title = "Singularity map";
  f.x = {"q2", "rad"};
  f.y = {"q3", "rad"};
  f.color = {"margin", "", 0.0, 1.0};
  plot::Image im;
  im.nx = 3;
  im.ny = 2;
  im.x0 = -1.5;
  im.x1 = 1.5;
  im.y0 = -1;
  im.y1 = 1;
  im.values = {0.0, 0.5, 1.0, NAN, 1.0, 0.0};
  f.images.push_back(im);
  const std::string png = pngTestPath("image.png"), svg = pngTestPath("image.svg");
  plot::writePng(f, png, 500, 400);
  plot::writeSvg(f, svg, 500, 400);
  PngTestImage image(png);
  ASSERT_TRUE(image.valid());
  EXPECT_EQ(image.width(), 500);
  EXPECT_EQ(image.height(), 400);
  tinyxml2::XMLDocument doc;
  const auto* root = loadSvg(doc, svg);
  ASSERT_NE(root, nullptr);
  const SvgPlotArea a = svgPlotArea(root, -1.5, 1.5, -1, 1);
  const SvgColor want[2][3] = {{kViridisLow, kViridisMid, kViridisHigh},
                               {kPngWhite, kViridisHigh, kViridisLow}};
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 3; ++i) {
      const std::string cell = "cell (" + std::to_string(i) + ", " + std::to_string(j) + ")";
      const double x = a.px(-1.5 + i + 0.5), y = a.py(-1 + j + 0.5);
      expectPngColor(image.at(x, y), want[j][i], 1, cell);
      // Anywhere well inside the cell, not only its centre.
      expectPngColor(image.at(x - 0.4 * a.w / 3, y + 0.4 * a.h / 2), want[j][i], 1, cell);
    }
  }
  // The colour bar: the bottom is the colour of min, the top of max.
  const auto strips = svgAll(svgById(root, "colorbar"), "rect");
  ASSERT_GE(strips.size(), 2u);
  const double bx = svgNumber(strips.front(), "x") + 8;
  expectPngColor(image.at(bx, svgNumber(strips.front(), "y") + 1), kViridisLow, 1, "bar bottom");
  expectPngColor(image.at(bx, svgNumber(strips.back(), "y") + 1), kViridisHigh, 1, "bar top");
  std::filesystem::remove(png);
  std::filesystem::remove(svg);
}

TEST(PlotPng, BadInputAndUnwritableFilesAreErrors) {
  plot::Figure f;
  f.lines.push_back({"q", {0.0, 1.0}, {0.0, NAN}});
  EXPECT_ERROR(plot::writePng(f, pngTestPath("bad.png")), Error,
               "line 'q' (lines[0]) point 1 is not finite");
  f.lines[0].y[1] = 1;
  EXPECT_ERROR(plot::writePng(f, "/nonexistent/dir/p.png"), Error,
               "plot::writePng('/nonexistent/dir/p.png'): cannot write the file");
  EXPECT_FALSE(std::filesystem::exists(pngTestPath("bad.png")));
}
