// Colour map and series palette (see colors.hpp).
#include "io/plot/colors.hpp"

#include <array>
#include <cmath>

namespace modyn::plot {

Rgb viridis(double t) {
  // viridis at t = 0, 1/8, ..., 1; nine samples keep the interpolated map within
  // a few levels of the full 256-entry table.
  static constexpr std::array<Rgb, 9> kSamples{{{0x44, 0x01, 0x54},
                                                {0x47, 0x2d, 0x7b},
                                                {0x3b, 0x52, 0x8b},
                                                {0x2c, 0x72, 0x8e},
                                                {0x21, 0x91, 0x8c},
                                                {0x28, 0xae, 0x80},
                                                {0x5e, 0xc9, 0x62},
                                                {0xad, 0xdc, 0x30},
                                                {0xfd, 0xe7, 0x25}}};
  if (!(t > 0)) return kSamples.front();
  if (t >= 1) return kSamples.back();
  const double s = t * (kSamples.size() - 1);
  const auto k = static_cast<std::size_t>(s);
  const double f = s - static_cast<double>(k);
  const Rgb& a = kSamples[k];
  const Rgb& b = kSamples[k + 1];
  auto mix = [f](std::uint8_t u, std::uint8_t v) {
    return static_cast<std::uint8_t>(std::lround(u + f * (v - u)));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Rgb seriesColor(std::size_t k) {
  static constexpr std::array<Rgb, 8> kPalette{{{0x1f, 0x77, 0xb4},
                                                {0xd6, 0x27, 0x28},
                                                {0x2c, 0xa0, 0x2c},
                                                {0x94, 0x67, 0xbd},
                                                {0xff, 0x7f, 0x0e},
                                                {0x8c, 0x56, 0x4b},
                                                {0xe3, 0x77, 0xc2},
                                                {0x17, 0xbe, 0xcf}}};
  return kPalette[k % kPalette.size()];
}

}  // namespace modyn::plot
