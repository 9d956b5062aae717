// What the paper tools (the reproduction and the scene evaluation) share in their reports:
// numbers in tables and the pictures of front views.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "render/projections.hpp"

namespace nlos {

// v with `digits` digits after the point, for Markdown tables.
inline std::string fixed_digits(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// The picture of a front view (max over depth, row-major n x n, x along the wall): x mirrored
// so that the image reads as seen from the wall.
inline RgbImage front_view_picture(const std::vector<double>& front, int n) {
  Image2d img;
  img.width = img.height = n;
  img.values.resize(front.size());
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) img.at(n - 1 - x, y) = static_cast<float>(front[static_cast<std::size_t>(y) * n + x]);
  RenderSettings r;
  r.min_size = 160;
  return render_intensity(img, r);
}

}  // namespace nlos
