// SVG plots: a valid file with one polyline per series; bad input is an error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "modyn/errors.hpp"
#include "modyn/io/svg_plot.hpp"
#include "support/plot_svg.hpp"

using namespace modyn;

TEST(SvgPlot, WritesOnePolylinePerSeries) {
  const auto path = (std::filesystem::temp_directory_path() / "modyn_test_plot.svg").string();
  writeSvgPlot(path, "t<1>", "y", {0.0, 0.5, 1.0},
               {{"a", {0.0, 1.0, 0.0}}, {"b", {1.0, 2.0, 3.0}}});
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string svg = ss.str();
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  size_t count = 0;
  for (size_t p = svg.find("<polyline"); p != std::string::npos; p = svg.find("<polyline", p + 1))
    ++count;
  EXPECT_EQ(count, 2u);
  EXPECT_NE(svg.find("t&lt;1&gt;"), std::string::npos);  // the title is escaped

  // Drawn by the plot layer: the time axis spans the samples, each series is
  // in the legend, the y label is as given.
  tinyxml2::XMLDocument doc;
  const auto* root = test::loadSvg(doc, path);
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(test::svgTexts(test::svgById(root, "x-label")), std::vector<std::string>{"t [s]"});
  EXPECT_EQ(test::svgTexts(test::svgById(root, "y-label")), std::vector<std::string>{"y"});
  EXPECT_EQ(test::svgTexts(test::svgById(root, "legend")), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(test::svgTexts(test::svgById(root, "title")), std::vector<std::string>{"t<1>"});
  const auto area = test::svgPlotArea(root, 0.0, 1.0, 0.0, 1.0);
  const auto b = test::svgAll(test::svgById(root, "line-1"), "polyline");
  ASSERT_EQ(b.size(), 1u);
  const std::string points = b[0]->Attribute("points");  // starts at t = 0 on the left edge
  EXPECT_NEAR(std::stod(points), area.x, 0.006) << points;
  std::filesystem::remove(path);
}

TEST(SvgPlot, RejectsMismatchedOrNonFiniteSeries) {
  EXPECT_THROW(writeSvgPlot("/tmp/x.svg", "", "", {0.0, 1.0}, {{"a", {1.0}}}), Error);
  EXPECT_THROW(writeSvgPlot("/tmp/x.svg", "", "", {0.0, 1.0}, {{"a", {1.0, NAN}}}), Error);
  EXPECT_THROW(writeSvgPlot("/nonexistent/dir/x.svg", "", "", {0.0, 1.0}, {{"a", {1.0, 2.0}}}),
               Error);
  EXPECT_THROW(writeSvgPlot("/tmp/x.svg", "", "", {0.0, 1.0}, {}), Error);  // no series
  EXPECT_THROW(writeSvgPlot("/tmp/x.svg", "", "", {1.0, 0.0}, {{"a", {1.0, 2.0}}}),
               Error);  // t falls
}
