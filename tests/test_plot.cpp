// The plot layer's SVG figures, read back with tinyxml2: title, axis labels
// with units, 1-2-5 ticks at the pixels their values map to, legend names,
// data at the pixels the axis ranges imply, colours in colour-bar order, heat
// map cells, equal aspect; and the errors for bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"
#include "support/expect_error.hpp"
#include "support/plot_svg.hpp"

using namespace modyn;
using namespace modyn::test;

namespace {

std::string plotTestPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("modyn_test_plot_" + name)).string();
}

// The ticks of a group ("x-ticks"): value (its label) and pixel (its line).
struct PlotTestTick {
  double value, x, y;
};
std::vector<PlotTestTick> plotTestTicks(const tinyxml2::XMLElement* root, const std::string& id) {
  const auto* g = svgById(root, id);
  EXPECT_NE(g, nullptr) << id;
  std::vector<PlotTestTick> ticks;
  if (!g) return ticks;
  const auto texts = svgAll(g, "text");
  const auto lines = svgAll(g, "line");
  EXPECT_EQ(texts.size(), lines.size()) << id;
  for (size_t k = 0; k < std::min(texts.size(), lines.size()); ++k) {
    const std::string label = texts[k]->GetText();
    size_t used = 0;
    const double v = std::stod(label, &used);
    EXPECT_EQ(used, label.size()) << "tick label '" << label << "'";
    ticks.push_back({v, svgNumber(lines[k], "x1"), svgNumber(lines[k], "y1")});
  }
  return ticks;
}

// Equally spaced by 1, 2 or 5 times a power of ten.
void expectNiceSteps(const std::vector<PlotTestTick>& ticks, const std::string& what) {
  ASSERT_GE(ticks.size(), 3u) << what;
  const double step = ticks[1].value - ticks[0].value;
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 ||
              std::abs(mantissa - 5) < 1e-6)
      << what << " step " << step;
  for (size_t k = 1; k < ticks.size(); ++k)
    EXPECT_NEAR(ticks[k].value - ticks[k - 1].value, step, 1e-9 * step) << what;
}

plot::Figure plotTestBasic() {
  plot::Figure f;
  f.title = "Reach & samples";
  f.x = {"x", "m", -1.0, 2.0};
  f.y = {"z", "m", 0.0, 1.0};
  f.lines.push_back({"reach", {-1.0, 0.0, 2.0}, {0.0, 1.0, 0.5}});
  f.scatters.push_back({"samples", {-0.5, 0.25, 1.5, 2.0}, {0.1, 0.9, 0.5, 0.0}, {}, 3.0});
  return f;
}

double plotTestDistance(const SvgColor& a, const SvgColor& b) {
  return std::hypot(a.r - b.r, a.g - b.g, a.b - b.b);
}

}  // namespace

TEST(Plot, SvgHasTitleAxisLabelsTicksAndLegend) {
  const plot::Figure f = plotTestBasic();
  const std::string path = plotTestPath("basic.svg");
  plot::writeSvg(f, path, 700, 500);
  tinyxml2::XMLDocument doc;
  const auto* root = loadSvg(doc, path);
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(svgNumber(root, "width"), 700);
  EXPECT_EQ(svgNumber(root, "height"), 500);

  EXPECT_EQ(svgTexts(svgById(root, "title")), std::vector<std::string>{"Reach & samples"});
  EXPECT_EQ(svgTexts(svgById(root, "x-label")), std::vector<std::string>{"x [m]"});
  EXPECT_EQ(svgTexts(svgById(root, "y-label")), std::vector<std::string>{"z [m]"});
  const auto* ylabel = svgAll(svgById(root, "y-label"), "text").at(0);
  EXPECT_EQ(std::string(ylabel->Attribute("transform")).rfind("rotate(-90 ", 0), 0u);
  EXPECT_EQ(svgTexts(svgById(root, "legend")), (std::vector<std::string>{"reach", "samples"}));
  EXPECT_EQ(svgById(root, "colorbar"), nullptr);  // nothing is coloured

  // Ticks: nice values within the range, each at the pixel its value maps to,
  // the x ticks below the plot area, the y ticks left of it.
  const SvgPlotArea a = svgPlotArea(root, -1, 2, 0, 1);
  ASSERT_GT(a.w, 300);
  ASSERT_GT(a.h, 300);
  const auto xt = plotTestTicks(root, "x-ticks");
  expectNiceSteps(xt, "x");
  for (const auto& t : xt) {
    EXPECT_GE(t.value, -1 - 1e-12);
    EXPECT_LE(t.value, 2 + 1e-12);
    EXPECT_NEAR(t.x, a.px(t.value), 0.01) << t.value;
    EXPECT_GT(t.y, a.y + a.h);
  }
  EXPECT_EQ(xt.front().value, -1);  // the bounds are multiples of the step
  EXPECT_EQ(xt.back().value, 2);
  const auto yt = plotTestTicks(root, "y-ticks");
  expectNiceSteps(yt, "y");
  for (const auto& t : yt) {
    EXPECT_GE(t.value, -1e-12);
    EXPECT_LE(t.value, 1 + 1e-12);
    EXPECT_NEAR(t.y, a.py(t.value), 0.01) << t.value;
    EXPECT_LT(t.x, a.x);
  }

  // The line's vertices and the scatter's circles at their mapped pixels.
  const auto lines = svgAll(svgById(root, "line-0"), "polyline");
  ASSERT_EQ(lines.size(), 1u);
  const std::string points = lines[0]->Attribute("points");
  std::vector<double> xy;
  for (size_t at = 0; at < points.size();) {
    size_t used = 0;
    xy.push_back(std::stod(points.substr(at), &used));
    at += used + 1;  // the ',' or ' ' after each number
  }
  ASSERT_EQ(xy.size(), 6u) << points;
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(xy[2 * k], a.px(f.lines[0].x[k]), 0.006);
    EXPECT_NEAR(xy[2 * k + 1], a.py(f.lines[0].y[k]), 0.006);
  }
  const auto circles = svgAll(svgById(root, "scatter-0"), "circle");
  ASSERT_EQ(circles.size(), 4u);
  for (size_t k = 0; k < circles.size(); ++k) {
    const double cx = svgNumber(circles[k], "cx"), cy = svgNumber(circles[k], "cy");
    EXPECT_TRUE(a.inside(cx, cy)) << k;
    EXPECT_NEAR(cx, a.px(f.scatters[0].x[k]), 0.006) << k;
    EXPECT_NEAR(cy, a.py(f.scatters[0].y[k]), 0.006) << k;
    EXPECT_EQ(svgNumber(circles[k], "r"), 3.0);
  }
  // The line and the scatter have different colours, as their legend entries.
  const auto legend_circles = svgAll(svgById(root, "legend"), "circle");
  ASSERT_EQ(legend_circles.size(), 1u);
  EXPECT_EQ(std::string(legend_circles[0]->Attribute("fill")), circles[0]->Attribute("fill"));
  const auto legend_lines = svgAll(svgById(root, "legend"), "line");
  ASSERT_EQ(legend_lines.size(), 1u);
  EXPECT_EQ(std::string(legend_lines[0]->Attribute("stroke")), lines[0]->Attribute("stroke"));
  EXPECT_NE(std::string(lines[0]->Attribute("stroke")), circles[0]->Attribute("fill"));
  std::filesystem::remove(path);
}

TEST(Plot, SvgRangesFromTheDataArePaddedByFivePercent) {
  plot::Figure f;
  f.x = {"q1", "rad"};
  f.y = {"q2", "rad"};
  f.scatters.push_back({"", {1.0, 3.0, 2.0}, {-2.0, 0.0, 6.0}, {}, 1.5});
  const std::string path = plotTestPath("auto.svg");
  plot::writeSvg(f, path);
  tinyxml2::XMLDocument doc;
  const auto* root = loadSvg(doc, path);
  ASSERT_NE(root, nullptr);
  // x: [1, 3] padded by 0.1; y: [-2, 6] by 0.4.
  const SvgPlotArea a = svgPlotArea(root, 0.9, 3.1, -2.4, 6.4);
  const auto circles = svgAll(svgById(root, "scatter-0"), "circle");
  ASSERT_EQ(circles.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(svgNumber(circles[k], "cx"), a.px(f.scatters[0].x[k]), 0.006);
    EXPECT_NEAR(svgNumber(circles[k], "cy"), a.py(f.scatters[0].y[k]), 0.006);
  }
  EXPECT_EQ(svgById(root, "legend"), nullptr);  // an unnamed scatter has no entry
  EXPECT_EQ(svgById(root, "title"), nullptr);
  std::filesystem::remove(path);
}

TEST(Plot, SvgColouredPointsFollowTheColourBar) {
  plot::Figure f;
  f.title = "Manipulability";
  f.x = {"x", "m"};
  f.y = {"y", "m"};
  f.color = {"w", "m^3"};
  const std::vector<double> values{3.0, 1.0, 2.5, 5.0, 4.0, 1.5};
  f.scatters.push_back({"samples", {0, 1, 2, 3, 4, 5}, {0, 1, 0, 1, 0, 1}, values, 4.0});
  const std::string path = plotTestPath("colour.svg");
  plot::writeSvg(f, path);
  tinyxml2::XMLDocument doc;
  const auto* root = loadSvg(doc, path);
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(svgTexts(svgById(root, "colorbar-label")), std::vector<std::string>{"w [m^3]"});
  EXPECT_EQ(svgById(root, "legend"), nullptr);  // the colour bar explains the colours

  // The strips, bottom (min) to top (max): stacked upwards, viridis' ends.
  const auto strips = svgAll(svgById(root, "colorbar"), "rect");
  ASSERT_GE(strips.size(), 16u);
  for (size_t k = 1; k < strips.size(); ++k)
    EXPECT_LT(svgNumber(strips[k], "y"), svgNumber(strips[k - 1], "y"));
  const SvgColor bottom = svgFill(strips.front()), top = svgFill(strips.back());
  EXPECT_EQ(plotTestDistance(bottom, {0x44, 0x01, 0x54}), 0);
  EXPECT_EQ(plotTestDistance(top, {0xfd, 0xe7, 0x25}), 0);

  // Each point's colour is nearest to the strip of its value's height.
  const auto circles = svgAll(svgById(root, "scatter-0"), "circle");
  ASSERT_EQ(circles.size(), values.size());
  std::vector<size_t> strip_of(values.size());
  for (size_t k = 0; k < circles.size(); ++k) {
    const SvgColor c = svgFill(circles[k]);
    double best = 1e9;
    for (size_t s = 0; s < strips.size(); ++s) {
      const double d = plotTestDistance(c, svgFill(strips[s]));
      if (d < best) best = d, strip_of[k] = s;
    }
    EXPECT_LT(best, 6) << "point " << k << " has a colour not on the bar";
    const double t = (values[k] - 1.0) / 4.0;  // the range is the values' [1, 5]
    EXPECT_NEAR(static_cast<double>(strip_of[k]), t * (strips.size() - 1), 1.0) << k;
  }
  EXPECT_EQ(plotTestDistance(svgFill(circles[3]), top), 0);     // 5, the largest
  EXPECT_EQ(plotTestDistance(svgFill(circles[1]), bottom), 0);  // 1, the smallest
  for (size_t i = 0; i < values.size(); ++i)
    for (size_t j = 0; j < values.size(); ++j)
      if (values[i] < values[j]) {
        EXPECT_LE(strip_of[i], strip_of[j]) << i << " " << j;
      }

  // The colour bar's ticks: nice values in [1, 5], higher values higher up.
  const auto ct = plotTestTicks(root, "colorbar-ticks");
  expectNiceSteps(ct, "colour bar");
  const double bar_top = svgNumber(strips.back(), "y");
  const double bar_bottom = svgNumber(strips.front(), "y") + svgNumber(strips.front(), "height");
  for (const auto& t : ct) {
    EXPECT_GE(t.value, 1 - 1e-12);
    EXPECT_LE(t.value, 5 + 1e-12);
    EXPECT_NEAR(t.y, bar_bottom - (t.value - 1) / 4 * (bar_bottom - bar_top), 0.02) << t.value;
  }
  std::filesystem::remove(path);
}

TEST(Plot, SvgHeatMapCellsAtTheirPlaceInTheirColour) {
  plot::Figure f;
  f.title = "Singularity map";
  f.x = {"q2", "rad"};
  f.y = {"q3", "rad"};
  f.color = {"condition", "", 0.0, 1.0};
  plot::Image im;
  im.nx = 3;
  im.ny = 2;
  im.x0 = -1;
  im.x1 = 2;
  im.y0 = 0;
  im.y1 = 1;
  im.values = {0.0, 0.5, 1.0, NAN, 2.0, -1.0};  // beyond the bar's range: its end colours
  f.images.push_back(im);
  f.markers.push_back({0.5, 0.75, "singular"});
  const std::string path = plotTestPath("image.svg");
  plot::writeSvg(f, path);
  tinyxml2::XMLDocument doc;
  const auto* root = loadSvg(doc, path);
  ASSERT_NE(root, nullptr);
  // Only an image: the axes span its extent, unpadded.
  const SvgPlotArea a = svgPlotArea(root, -1, 2, 0, 1);
  const auto cells = svgAll(svgById(root, "image-0"), "rect");
  ASSERT_EQ(cells.size(), 5u);  // the NaN cell is not drawn
  const std::vector<std::pair<int, int>> drawn{{0, 0}, {1, 0}, {2, 0}, {1, 1}, {2, 1}};
  const std::vector<SvgColor> colors{{0x44, 0x01, 0x54},
                                     {0x21, 0x91, 0x8c},
                                     {0xfd, 0xe7, 0x25},
                                     {0xfd, 0xe7, 0x25},
                                     {0x44, 0x01, 0x54}};
  for (size_t k = 0; k < cells.size(); ++k) {
    const auto [i, j] = drawn[k];
    const double x = svgNumber(cells[k], "x"), y = svgNumber(cells[k], "y");
    const double w = svgNumber(cells[k], "width"), h = svgNumber(cells[k], "height");
    EXPECT_NEAR(x + w / 2, a.px(-1 + i + 0.5), 0.01) << k;
    EXPECT_NEAR(y + h / 2, a.py(0 + (j + 0.5) * 0.5), 0.01) << k;
    EXPECT_NEAR(w, a.w / 3, 0.01);
    EXPECT_NEAR(h, a.h / 2, 0.01);
    EXPECT_EQ(plotTestDistance(svgFill(cells[k]), colors[k]), 0) << k;
  }
  // The marker: a cross centred on its point and its label.
  const auto* markers = svgById(root, "markers");
  EXPECT_EQ(svgTexts(markers), std::vector<std::string>{"singular"});
  const auto cross = svgAll(markers, "line");
  ASSERT_EQ(cross.size(), 4u);  // a white halo and the black cross
  for (const auto* l : cross) {
    EXPECT_NEAR((svgNumber(l, "x1") + svgNumber(l, "x2")) / 2, a.px(0.5), 0.01);
    EXPECT_NEAR((svgNumber(l, "y1") + svgNumber(l, "y2")) / 2, a.py(0.75), 0.01);
  }
  EXPECT_EQ(svgTexts(svgById(root, "colorbar-label")), std::vector<std::string>{"condition"});
  std::filesystem::remove(path);
}

TEST(Plot, SvgEqualAspectHasOneScaleOnBothAxes) {
  plot::Figure f;
  f.x = {"x", "m"};
  f.y = {"z", "m"};
  f.equal_aspect = true;
  // A wide slice (4 m by 1 m) in a 4:3 figure: y is widened about its centre.
  f.scatters.push_back({"reachable", {0, 4, 2}, {0, 1, 0.5}, {}, 2});
  const std::string path = plotTestPath("aspect.svg");
  plot::writeSvg(f, path);
  tinyxml2::XMLDocument doc;
  const auto* root = loadSvg(doc, path);
  ASSERT_NE(root, nullptr);
  const auto xt = plotTestTicks(root, "x-ticks"), yt = plotTestTicks(root, "y-ticks");
  ASSERT_GE(xt.size(), 2u);
  ASSERT_GE(yt.size(), 2u);
  const double sx = (xt.back().x - xt.front().x) / (xt.back().value - xt.front().value);
  const double sy = (yt.front().y - yt.back().y) / (yt.back().value - yt.front().value);
  EXPECT_NEAR(sx, sy, 1e-3 * sx);
  // x keeps its padded range [-0.2, 4.2]: the points map by that scale and the
  // y range is centred on the data's 0.5.
  const SvgPlotArea a0 = svgPlotArea(root, -0.2, 4.2, 0, 1);
  const double half_h = 0.5 * a0.h / sx;
  const SvgPlotArea a = svgPlotArea(root, -0.2, 4.2, 0.5 - half_h, 0.5 + half_h);
  const auto circles = svgAll(svgById(root, "scatter-0"), "circle");
  ASSERT_EQ(circles.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(svgNumber(circles[k], "cx"), a.px(f.scatters[0].x[k]), 0.006);
    EXPECT_NEAR(svgNumber(circles[k], "cy"), a.py(f.scatters[0].y[k]), 0.006);
  }
  std::filesystem::remove(path);
}

TEST(Plot, SvgDegenerateRangesStillDraw) {
  // A constant series: padded by 10 % of its value (or 1 about zero); values a
  // few ulps apart count as constant.
  const double one_up = std::nextafter(2.0, 3.0);
  for (const auto& [y, lo, hi] :
       {std::tuple{2.0, 1.8, 2.2}, std::tuple{0.0, -1.0, 1.0}, std::tuple{one_up, 1.8, 2.2}}) {
    plot::Figure f;
    f.x = {"t", "s", 0.0, 1.0};
    f.y = {"q", "rad"};
    const double first = y == one_up ? 2.0 : y;  // two points an ulp apart
    f.scatters.push_back({"", {0.25, 0.75}, {first, y}, {}, 2});
    const std::string path = plotTestPath("constant.svg");
    plot::writeSvg(f, path);
    tinyxml2::XMLDocument doc;
    const auto* root = loadSvg(doc, path);
    ASSERT_NE(root, nullptr);
    const auto yt = plotTestTicks(root, "y-ticks");
    expectNiceSteps(yt, "y");
    const SvgPlotArea a = svgPlotArea(root, 0, 1, lo, hi);
    const auto circles = svgAll(svgById(root, "scatter-0"), "circle");
    ASSERT_EQ(circles.size(), 2u);
    EXPECT_NEAR(svgNumber(circles[1], "cy"), a.py(y), 0.006) << y;
    EXPECT_NEAR(svgNumber(circles[1], "cy"), a.y + a.h / 2, 0.006) << y;  // centred
    std::filesystem::remove(path);
  }
  // An axis range given as one ulp wide still ends (ticks counted, not
  // stepped) and draws its points.
  plot::Figure f;
  f.x = {"x", "m", 1.0, std::nextafter(1.0, 2.0)};
  f.y = {"y", "m"};
  f.scatters.push_back({"", {1.0}, {0.0}, {}, 2});
  const std::string path = plotTestPath("ulp.svg");
  plot::writeSvg(f, path);
  tinyxml2::XMLDocument doc;
  const auto* root = loadSvg(doc, path);
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(svgAll(svgById(root, "scatter-0"), "circle").size(), 1u);
  EXPECT_LE(svgAll(svgById(root, "x-ticks"), "text").size(), 1000u);
  std::filesystem::remove(path);
}

TEST(Plot, BadInputIsAnErrorNamingTheElement) {
  const std::string path = plotTestPath("bad.svg");
  plot::Figure f = plotTestBasic();
  f.lines[0].y.pop_back();
  EXPECT_ERROR(plot::writeSvg(f, path), Error, "line 'reach' (lines[0]) has 3 x values but 2 y");
  f = plotTestBasic();
  f.scatters[0].x[2] = NAN;
  EXPECT_ERROR(plot::writeSvg(f, path), Error,
               "scatter 'samples' (scatters[0]) point 2 is not finite");
  f = plotTestBasic();
  f.scatters[0].value = {1.0, 2.0};
  EXPECT_ERROR(plot::writeSvg(f, path), Error, "has 4 points but 2 values");
  f = plotTestBasic();
  f.scatters[0].radius = 0;
  EXPECT_ERROR(plot::writeSvg(f, path), Error, "radius 0");
  f = plotTestBasic();
  f.x.min = 3;  // above x.max = 2
  EXPECT_ERROR(plot::writeSvg(f, path), Error, "x axis range [3, 2] is empty");
  f = plotTestBasic();
  f.y.max = NAN;
  f.y.min = 5;  // above all the data
  EXPECT_ERROR(plot::writeSvg(f, path), Error, "y axis range [5, ");
  f = plotTestBasic();
  f.markers.push_back({INFINITY, 0, "far"});
  EXPECT_ERROR(plot::writeSvg(f, path), Error, "marker 'far' (markers[0]) is not finite");
  f = plotTestBasic();
  f.images.push_back({2, 2, 0, 1, 0, 1, {1.0, 2.0, 3.0}});
  EXPECT_ERROR(plot::writeSvg(f, path), Error, "image 0 has 3 values for its 2 x 2 cells");
  f.images[0] = {0, 2, 0, 1, 0, 1, {}};
  EXPECT_ERROR(plot::writeSvg(f, path), Error, "image 0 has a grid of 0 x 2 cells");
  f.images[0] = {1, 1, 1, 1, 0, 1, {1.0}};
  EXPECT_ERROR(plot::writeSvg(f, path), Error, "image 0 covers [1, 1]");
  EXPECT_ERROR(plot::writeSvg(plot::Figure{}, path), Error, "nothing to draw");
  plot::Figure empty_line;
  empty_line.lines.push_back({"none", {}, {}});
  EXPECT_ERROR(plot::writeSvg(empty_line, path), Error, "nothing to draw");
  EXPECT_ERROR(plot::writeSvg(plotTestBasic(), path, 50, 50), Error, "50 x 50 pixels");
  // Every message names the writer and the file.
  EXPECT_ERROR(plot::writeSvg(plot::Figure{}, path), Error, "plot::writeSvg('" + path + "')");
  EXPECT_ERROR(plot::writeSvg(plotTestBasic(), "/nonexistent/dir/p.svg"), Error,
               "plot::writeSvg('/nonexistent/dir/p.svg'): cannot open");
  EXPECT_ERROR(plot::write(plotTestBasic(), "/tmp/p.pdf"), Error,
               "plot::write('/tmp/p.pdf'): unknown file type");
  EXPECT_FALSE(std::filesystem::exists(path));  // nothing is written for bad input
}

TEST(Plot, WriteChoosesTheFormatByExtension) {
  const std::string path = plotTestPath("by_extension.SVG");
  plot::write(plotTestBasic(), path);
  tinyxml2::XMLDocument doc;
  const auto* root = loadSvg(doc, path);
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(svgNumber(root, "width"), 800);  // the default size
  EXPECT_EQ(svgNumber(root, "height"), 600);
  std::filesystem::remove(path);
}
