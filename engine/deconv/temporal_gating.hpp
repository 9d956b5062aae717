// Temporal gating: which bins of a cube hold its echoes, and where each pixel's background is
// measured.
//
// Windows of bins around the cube's echo energy, chosen from the temporal profile unless
// given. The paper deconvolves one 256-bin window around the dominant return; we do the same
// whenever the echoes fit such a window. When they span more (surfaces at very different
// depths) and the profile falls quiet between them for longer than the IRF, each echo group
// gets a window of its own, so the empty bins between them cost nothing. Every window's start
// leaves room for the IRF's rise and its end for the IRF's tail.
// Background: per pixel, the mean of the bins between the trimmed direct return and the
// first window (or after the last window when there is no room before the first).
#pragma once

#include <string>
#include <vector>

#include "core/transient_cube.hpp"
#include "deconv/irf_model.hpp"

namespace nlos {

struct TemporalWindow {
  int start = 0;
  int length = 0;
};
TemporalWindow parse_window(const std::string& start_colon_length);  // "START:LEN", throws InputError
// "START:LEN[,START:LEN...]", throws InputError.
std::vector<TemporalWindow> parse_windows(const std::string& list);

// The windows of `cube` (sorted, disjoint): `given` checked against the cube when not empty,
// else chosen from its temporal profile, one window of at least `default_window_bins` when the
// echoes fit it. `chosen_by` says how.
std::vector<TemporalWindow> choose_windows(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                                           const std::vector<TemporalWindow>& given, int default_window_bins,
                                           std::string* chosen_by = nullptr);

// Where each pixel's background is measured: between the trimmed direct return and the first
// window, or after the last window when there is no room before it; `valid` is false when
// neither leaves kMinBackgroundBins (the background is then taken as 0).
struct BackgroundBins {
  int begin = 0, end = 0;
  bool valid = false;
};
BackgroundBins background_bins(const std::vector<TemporalWindow>& windows, int first_valid_bin, int nt);

}  // namespace nlos
