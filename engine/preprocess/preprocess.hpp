// Preparing a measured cube for reconstruction, in the reference code's order:
//   1. f-k layout: shift each transient earlier by floor(tofgrid / bin) bins (circularly, as
//      the reference does), so that bin 0 is the moment light reaches the wall;
//   2. optionally keep only the first `keep_bins` bins (the reference crops f-k data to 512);
//   3. temporal binning x2, k times (neighbouring bins summed); the trim count is halved and
//      rounded each time, as MATLAB's round() does;
//   4. zero the first `trim` bins (the direct, first-bounce return).
#pragma once

#include <optional>
#include <vector>

#include "core/transient_cube.hpp"

namespace nlos {

struct PreprocessSettings {
  int binning_log2 = 0;          // bins are summed in groups of 2^binning_log2
  int trim_native_bins = 0;      // bins zeroed at the start, counted in native bins
  std::optional<int> keep_bins;  // native bins kept after the tof shift (none = all)
};

struct PreprocessReport {
  int binning_factor = 1;
  int trimmed_bins = 0;  // after binning
  int tof_shift_min_bins = 0, tof_shift_max_bins = 0;
  bool tof_applied = false;
  double counts_after = 0;
};

// MATLAB's round() for non-negative halves: 0.5 rounds up.
int round_half_up(double v);

// Circularly shifts each transient earlier by floor(tof_ps / bin_ps) bins.
void shift_by_tofgrid(TransientCube& cube, const std::vector<double>& tof_ps,
                      PreprocessReport* report = nullptr);
void keep_leading_bins(TransientCube& cube, int n);
// Sums pairs of bins `times` times; an odd trailing bin is dropped.
void bin_time(TransientCube& cube, int times);
void zero_leading_bins(TransientCube& cube, int n);

TransientCube preprocess(const TransientCube& raw, const std::vector<double>& tof_ps,
                         const PreprocessSettings& settings, PreprocessReport* report = nullptr);

}  // namespace nlos
