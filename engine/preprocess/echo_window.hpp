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
  bool found = false;      // false when nothing rises above the background
};

// `rise` sets the threshold: background + rise * (peak - background).
EchoWindow find_echo_window(const std::vector<double>& profile, int first_bin, double rise = 0.05);

}  // namespace nlos
