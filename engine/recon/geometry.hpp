// What a reconstruction needs to know about a capture before it sees any counts: the scan
// grid, the number and width of the time bins and the wall size. Everything a stage
// prepares (operators, filters, FFT plans) depends on this alone, so one preparation serves
// every capture of the same geometry.
#pragma once

#include <string>

#include "core/constants.hpp"
#include "core/transient_cube.hpp"

namespace nlos {

struct ConfocalGeometry {
  int n = 0;   // scan points per side (square grid)
  int nt = 0;  // time bins, after binning
  double bin_width_s = 0;
  double wall_half_width_m = 0;

  // Round-trip path covered by the histogram: the reference's `range`.
  double range_m() const { return nt * kSpeedOfLight * bin_width_s; }
  // Depth covered by one time bin (half the round trip).
  double depth_per_bin_m() const { return kSpeedOfLight * bin_width_s / 2; }
  // Spacing of the scan grid over [-w, w].
  double scan_spacing_m() const { return n > 1 ? 2 * wall_half_width_m / (n - 1) : 2 * wall_half_width_m; }

  bool operator==(const ConfocalGeometry&) const = default;

  // Throws InputError if the cube cannot be reconstructed on a square confocal grid.
  static ConfocalGeometry of(const TransientCube& cube, const std::string& method);
};

}  // namespace nlos
