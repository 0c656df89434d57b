#pragma once
// Figures as SVG or PNG files: line plots, scatter plots (one colour or coloured
// by a value), heat maps on a regular grid and labelled markers, with a title,
// axes with ticks and "label [unit]", a legend and a colour bar. One layout
// drawn by two backends (SVG written by modyn, PNG by cairo), so both files
// show the same picture. docs/user-guide.md ("Plots") describes it.
#include <limits>
#include <string>
#include <vector>

namespace modyn::plot {

inline constexpr double kAuto = std::numeric_limits<double>::quiet_NaN();

// An axis; a NaN bound is taken from the data (points padded by 5 % of the
// range, image extents as they are).
struct Axis {
  std::string label;
  std::string unit;  // drawn as "label [unit]"; empty: the label alone
  double min = kAuto, max = kAuto;
};

// A polyline through (x[k], y[k]), in a colour of its own and with a legend
// entry when named.
struct Line {
  std::string name;
  std::vector<double> x, y;
};

// Points as filled circles. With `value` empty they take a colour of their own
// (and a legend entry when named); else point k is coloured by value[k] on the
// colour bar and has no legend entry.
struct Scatter {
  std::string name;
  std::vector<double> x, y;
  std::vector<double> value;
  double radius = 1.5;  // pixels
};

// A cross with a label (e.g. a singular configuration).
struct Marker {
  double x = 0, y = 0;
  std::string label;
};

// A heat map on a regular grid: cell (i, j) covers [x0 + i dx, x0 + (i + 1) dx]
// x [y0 + j dy, y0 + (j + 1) dy] with dx = (x1 - x0) / nx, dy = (y1 - y0) / ny,
// and its value is values[j * nx + i]. A non-finite value is an empty cell
// (drawn as the background).
struct Image {
  int nx = 0, ny = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  std::vector<double> values;
};

// The scale of Scatter::value and Image::values: viridis, from #440154 at min
// to #fde725 at max (values beyond are drawn in the end colours). A NaN bound
// is taken from the data. Drawn when anything is coloured.
struct ColorBar {
  std::string label;
  std::string unit;
  double min = kAuto, max = kAuto;
};

// Drawn in this order: images, scatters, lines, markers (each clipped to the
// plot area), then axes, legend and colour bar.
struct Figure {
  std::string title;
  Axis x, y;
  ColorBar color;
  // Same metres (units) per pixel on both axes: the axis with room to spare is
  // widened about its centre.
  bool equal_aspect = false;
  std::vector<Image> images;
  std::vector<Scatter> scatters;
  std::vector<Line> lines;
  std::vector<Marker> markers;
};

// Write the figure, width x height pixels. Throws modyn::Error for bad input
// (a non-finite coordinate, x, y and value of different lengths, an empty
// figure, an empty or inverted axis range, a bad image grid) or a file that
// cannot be written; the message names the element and the path.
void writeSvg(const Figure& f, const std::string& path, int width = 800, int height = 600);
// PNG needs modyn built with cairo; without it this throws modyn::Error.
// pngAvailable() says which: outputs that write both formats skip PNG when false.
bool pngAvailable();
void writePng(const Figure& f, const std::string& path, int width = 800, int height = 600);
// By the path's extension: .svg or .png (any case), else modyn::Error.
void write(const Figure& f, const std::string& path, int width = 800, int height = 600);
// stem + ".svg" and, when pngAvailable(), stem + ".png" (for outputs that
// offer both and work without cairo); appends the paths written to `written`.
void writeSvgAndPng(const Figure& f, const std::string& stem, std::vector<std::string>& written,
                    int width = 800, int height = 600);

}  // namespace modyn::plot
