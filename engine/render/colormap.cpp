#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace nlos {
namespace {

using Rgb = std::array<double, 3>;

// Anchor colours sampled at equal steps from the perceptually uniform matplotlib maps;
// linear interpolation between them is indistinguishable at 8 bits per channel for images
// of this kind.
constexpr Rgb kViridis[] = {{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530},
                            {0.207, 0.372, 0.553}, {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551},
                            {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441}, {0.478, 0.821, 0.318},
                            {0.741, 0.873, 0.150}, {0.993, 0.906, 0.144}};
constexpr Rgb kMagma[] = {{0.001, 0.000, 0.014}, {0.082, 0.060, 0.224}, {0.232, 0.060, 0.437},
                          {0.390, 0.100, 0.502}, {0.550, 0.161, 0.506}, {0.716, 0.215, 0.475},
                          {0.868, 0.288, 0.409}, {0.967, 0.439, 0.360}, {0.994, 0.624, 0.427},
                          {0.995, 0.812, 0.573}, {0.987, 0.991, 0.750}};

template <std::size_t N>
Rgb interpolate(const Rgb (&table)[N], double v) {
  const double pos = v * (N - 1);
  const std::size_t i = std::min<std::size_t>(N - 2, static_cast<std::size_t>(pos));
  const double f = pos - i;
  return {table[i][0] + f * (table[i + 1][0] - table[i][0]), table[i][1] + f * (table[i + 1][1] - table[i][1]),
          table[i][2] + f * (table[i + 1][2] - table[i][2])};
}

}  // namespace

Colormap parse_colormap(const std::string& name) {
  if (name == "gray" || name == "grey") return Colormap::Gray;
  if (name == "hot") return Colormap::Hot;
  if (name == "viridis") return Colormap::Viridis;
  if (name == "magma") return Colormap::Magma;
  throw InputError("unknown --colormap '" + name + "' (expected gray, hot, viridis or magma)");
}

const char* colormap_name(Colormap map) {
  switch (map) {
    case Colormap::Gray: return "gray";
    case Colormap::Hot: return "hot";
    case Colormap::Viridis: return "viridis";
    case Colormap::Magma: return "magma";
  }
  return "gray";
}

std::array<std::uint8_t, 3> apply_colormap(Colormap map, double v) {
  v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
  Rgb c{};
  switch (map) {
    case Colormap::Gray: c = {v, v, v}; break;
    case Colormap::Hot: c = {std::min(1.0, 3 * v), std::clamp(3 * v - 1, 0.0, 1.0), std::clamp(3 * v - 2, 0.0, 1.0)}; break;
    case Colormap::Viridis: c = interpolate(kViridis, v); break;
    case Colormap::Magma: c = interpolate(kMagma, v); break;
  }
  return {static_cast<std::uint8_t>(std::lround(c[0] * 255)), static_cast<std::uint8_t>(std::lround(c[1] * 255)),
          static_cast<std::uint8_t>(std::lround(c[2] * 255))};
}

}  // namespace nlos
