// Shared helpers for the reconstruction tests.
#pragma once

#include <cmath>
#include <vector>

#include "core/volume.hpp"
#include "io/npy.hpp"

namespace nlos::test {

inline double relative_l2(const std::vector<float>& ours, const std::vector<double>& ref) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    num += (ours[i] - ref[i]) * (ours[i] - ref[i]);
    den += ref[i] * ref[i];
  }
  return std::sqrt(num / den);
}

// Depth profile: the maximum of each z slice.
inline std::vector<double> slice_maxima(const Volume& v) {
  std::vector<double> p(v.nz, 0.0);
  for (int z = 0; z < v.nz; ++z)
    for (int y = 0; y < v.ny; ++y)
      for (int x = 0; x < v.nx; ++x) p[z] = std::max<double>(p[z], v.at(z, y, x));
  return p;
}

// Depth of the strongest slice whose depth is at least `min_separation_m` away from each of `exclude_m`.
inline double strongest_depth(const Volume& v, const std::vector<double>& exclude_m, double min_separation_m) {
  const auto p = slice_maxima(v);
  int best = -1;
  for (int z = 0; z < v.nz; ++z) {
    bool far = true;
    for (double e : exclude_m) far = far && std::abs(v.depth_of_slice(z) - e) >= min_separation_m;
    if (far && (best < 0 || p[z] > p[best])) best = z;
  }
  return v.depth_of_slice(best);
}

}  // namespace nlos::test
