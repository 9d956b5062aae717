// The measured data: one photon-count histogram (a transient) per scanned wall point.
//
// Layout: counts[(ix * ny + iy) * nt + t], so each transient is contiguous. x runs along the
// first index of a Stanford `rect_data`, y along the second; the scan grid covers
// [-wall_half_width_m, wall_half_width_m] on both axes. Bin 0 is the moment light leaves the
// wall point (pre-rectified data).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace nlos {

struct TransientCube {
  int nx = 0;
  int ny = 0;
  int nt = 0;
  double bin_width_s = 0.0;
  double wall_half_width_m = 0.0;
  bool confocal = true;
  std::vector<float> counts;

  TransientCube() = default;
  TransientCube(int nx, int ny, int nt, double bin_width_s, double wall_half_width_m);

  std::size_t index(int ix, int iy, int t) const {
    return (static_cast<std::size_t>(ix) * ny + iy) * nt + t;
  }
  float& at(int ix, int iy, int t) { return counts[index(ix, iy, t)]; }
  float at(int ix, int iy, int t) const { return counts[index(ix, iy, t)]; }
  float* transient(int ix, int iy) { return counts.data() + index(ix, iy, 0); }
  const float* transient(int ix, int iy) const { return counts.data() + index(ix, iy, 0); }

  std::size_t pixel_count() const { return static_cast<std::size_t>(nx) * ny; }
  double total_counts() const;
  // Sum over all pixels, one value per time bin.
  std::vector<double> temporal_profile() const;
  // Round-trip path length covered by the histogram: nt * c * bin width (the reference's
  // "range"); it does not change under temporal binning.
  double range_m() const;

  // Throws InputError naming the first problem: empty, sizes, NaN/Inf, negative counts,
  // no counts at all, bin width or wall width not positive. `what` names the data in messages.
  void validate(const std::string& what) const;
};

}  // namespace nlos
