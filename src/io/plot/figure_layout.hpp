#pragma once
// The one layout of a figure: where the plot area, ticks, labels, legend and
// colour bar go, and how data coordinates map to pixels. Drawn on any Canvas.
#include <string>

#include "io/plot/canvas.hpp"
#include "modyn/io/plot.hpp"

namespace modyn::plot {

// Draws `f` (already checked by checkFigure) on `canvas`, width x height
// pixels. Throws modyn::Error, the message starting with `where`, when an axis
// range taken from the data and the given bounds is empty.
//
// The SVG groups (ids) a reader can rely on: "plot-area" (a rect: the data
// rectangle, x from the left of the x range, y from the top of the y range),
// "image-k", "scatter-k", "line-k", "markers", "axes", "x-ticks", "y-ticks"
// (a tick line and a text each), "title", "x-label", "y-label", "legend",
// "colorbar" (strips from the bottom, min, to the top, max), "colorbar-ticks",
// "colorbar-label".
void drawFigure(const Figure& f, Canvas& canvas, int width, int height, const std::string& where);

}  // namespace modyn::plot
