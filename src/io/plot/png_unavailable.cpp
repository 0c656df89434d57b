// writePng of a modyn built without cairo (CMakeLists.txt compiles this file
// instead of cairo_canvas.cpp): a clear error instead of a missing symbol.
#include "modyn/errors.hpp"
#include "modyn/io/plot.hpp"

namespace modyn::plot {

bool pngAvailable() {
  return false;
}

void writePng(const Figure&, const std::string& path, int, int) {
  throw Error("plot::writePng('" + path +
              "'): this modyn was built without cairo, which PNG files need (SVG works)");
}

}  // namespace modyn::plot
