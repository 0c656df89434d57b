#pragma once
// Input checks of a Figure, before anything is drawn or written.
#include <string>

#include "modyn/io/plot.hpp"

namespace modyn::plot {

// Throws modyn::Error, its message starting with `where` (the writer and the
// path), for a figure that cannot be drawn: see writeSvg in modyn/io/plot.hpp.
void checkFigure(const Figure& f, int width, int height, const std::string& where);

}  // namespace modyn::plot
