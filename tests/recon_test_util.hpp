// Shared helpers for the reconstruction tests.
#pragma once

#include <cmath>
#include <vector>

#include "core/volume.hpp"
#include "io/npy.hpp"
#include "metrics/metrics.hpp"
#include "sim/confocal_forward.hpp"

namespace nlos::test {

// The geometry of the Stanford captures at half the lateral resolution: 0.7 m wall, 32 x 32
// scan points, 512 bins of 16 ps (1.23 m of depth).
inline ScanSettings stanford_like_scan(Falloff falloff) {
  ScanSettings scan;
  scan.n = 32;
  scan.nt = 512;
  scan.bin_width_s = 16e-12;
  scan.wall_half_width_m = 0.35;
  scan.falloff = falloff;
  return scan;
}

// A point on the scan grid's (ix, iy) line of sight whose first return falls in the middle
// of time bin `depth_bin`.
inline ScenePoint point_at_voxel(const ScanSettings& scan, int ix, int iy, int depth_bin) {
  const double dz = 3e8 * scan.bin_width_s / 2;
  return {wall_coordinate(ix, scan.n, scan.wall_half_width_m), wall_coordinate(iy, scan.n, scan.wall_half_width_m),
          (depth_bin + 0.5) * dz, 1.0};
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
