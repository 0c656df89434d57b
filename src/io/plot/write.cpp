// The plot layer's entry points for SVG and for choosing by extension
// (modyn/io/plot.hpp); PNG is in cairo_canvas.cpp (png_unavailable.cpp
// without cairo).
#include <algorithm>
#include <cctype>
#include <fstream>

#include "io/plot/figure_checks.hpp"
#include "io/plot/figure_layout.hpp"
#include "io/plot/svg_canvas.hpp"
#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"

namespace modyn::plot {

void writeSvg(const Figure& f, const std::string& path, int width, int height) {
  const std::string where = "plot::writeSvg('" + path + "')";
  checkFigure(f, width, height, where);
  SvgCanvas canvas(width, height);
  drawFigure(f, canvas, width, height, where);
  const std::string svg = canvas.finish();
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(where + ": cannot open the file for writing");
  out << svg;
  out.close();
  if (!out) throw Error(where + ": writing the file failed");
}

void write(const Figure& f, const std::string& path, int width, int height) {
  const size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".svg") return writeSvg(f, path, width, height);
  if (ext == ".png") return writePng(f, path, width, height);
  throw Error("plot::write('" + path + "'): unknown file type (the name must end in .svg or .png)");
}

void writeSvgAndPng(const Figure& f, const std::string& stem, std::vector<std::string>& written,
                    int width, int height) {
  writeSvg(f, stem + ".svg", width, height);
  written.push_back(stem + ".svg");
  if (pngAvailable()) {
    writePng(f, stem + ".png", width, height);
    written.push_back(stem + ".png");
  }
}

}  // namespace modyn::plot
