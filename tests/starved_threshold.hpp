// A threshold for SBL's photon-starved windows (SblSettings::starved_photons) that splits a
// capture's restored pixels in two, for the tests of the CPU rule and its device twin: the
// median over the pixels `restored` did not leave empty of the photons in their five-pixel
// profile (the pixel and its four grid neighbours, over the whole transient, which holds
// nearly all of a letter's light in its window).
#pragma once

#include <algorithm>
#include <vector>

#include "core/transient_cube.hpp"
#include "deconv/restoration.hpp"

namespace nlos::test {

inline double median_profile_photons(const TransientCube& c, const RestorationResult& restored) {
  auto pixel_counts = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= c.nx || y >= c.ny) return 0.0;
    double sum = 0;
    for (int t = 0; t < c.nt; ++t) sum += c.at(x, y, t);
    return sum;
  };
  std::vector<double> profile_counts;
  for (int x = 0; x < c.nx; ++x)
    for (int y = 0; y < c.ny; ++y)
      if (restored.pixels[static_cast<std::size_t>(x) * c.ny + y].state != PixelState::Empty)
        profile_counts.push_back(pixel_counts(x, y) + pixel_counts(x - 1, y) + pixel_counts(x + 1, y) +
                                 pixel_counts(x, y - 1) + pixel_counts(x, y + 1));
  if (profile_counts.empty()) return 0.0;
  std::nth_element(profile_counts.begin(), profile_counts.begin() + profile_counts.size() / 2, profile_counts.end());
  return profile_counts[profile_counts.size() / 2];
}

}  // namespace nlos::test
