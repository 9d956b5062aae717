// Where the echoes of a capture are: from the temporal profile (all pixels summed), the
// strongest bin after the direct return and the contiguous run of bins around it that rise
// clearly above the background level (median of the profile). Used by `nlos info`, by the
// pictures' automatic depth window, and as the starting point of temporal gating.
#pragma once

#include <vector>

namespace nlos {

struct EchoWindow {
  int strongest = 0;       // bin of the profile's maximum at or after `first_bin`
  int begin = 0, end = 0;  // [begin, end) holds the bins above the threshold around it
  double background = 0;   // median of the profile after `first_bin`
  double peak = 0;
  double threshold = 0;    // background + rise * (peak - background)
  bool found = false;      // false when nothing rises above the background
};

struct BinRange {
  int begin = 0, end = 0;  // [begin, end)
};

// `rise` sets the threshold: background + rise * (peak - background).
EchoWindow find_echo_window(const std::vector<double>& profile, int first_bin, double rise = 0.05);

// The echo groups inside a found window: the window split wherever the profile stays below
// the window's threshold for at least `min_gap` consecutive bins (separate surfaces, or a
// near object and a far wall). Each group starts and ends on a bin above the threshold; a
// window without such a gap is one group.
std::vector<BinRange> split_echo_groups(const std::vector<double>& profile, const EchoWindow& window, int min_gap);

// Every echo of the capture, not only those near the strongest: runs of bins that hold
// signal, where a bin holds signal when it is above the main window's relative threshold or
// when the profile, averaged over `smooth_bins`, stands `sigmas` Poisson standard deviations
// above the background (and above 0.2 % of the peak, for captures that are not photon
// counts). A far surface returns 1/r^4 less light and easily stays below the relative
// threshold while being plainly above the noise. Runs shorter than `smooth_bins` are noise;
// runs closer than `min_gap` bins are joined. A run that starts at `first_bin` is the tail
// (within `smooth_bins`) of the trimmed direct return, not a hidden surface, and is left out unless it holds the
// strongest bin. Sorted by bin; empty when `main` found nothing.
std::vector<BinRange> find_echo_groups(const std::vector<double>& profile, int first_bin, const EchoWindow& main,
                                       int smooth_bins, int min_gap, double sigmas = 5.0);

}  // namespace nlos
