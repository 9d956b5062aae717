#include "preprocess/echo_window.hpp"

#include <algorithm>

namespace nlos {

EchoWindow find_echo_window(const std::vector<double>& profile, int first_bin, double rise) {
  EchoWindow w;
  const int n = static_cast<int>(profile.size());
  first_bin = std::clamp(first_bin, 0, n);
  if (first_bin >= n) return w;
  std::vector<double> tail(profile.begin() + first_bin, profile.end());
  std::nth_element(tail.begin(), tail.begin() + tail.size() / 2, tail.end());
  w.background = tail[tail.size() / 2];
  w.strongest = static_cast<int>(std::max_element(profile.begin() + first_bin, profile.end()) - profile.begin());
  w.peak = profile[w.strongest];
  if (!(w.peak > w.background)) return w;
  const double threshold = w.background + rise * (w.peak - w.background);
  // Backwards, grow from the strongest bin while the profile stays above the threshold (short
  // dips of up to 1/64 of the histogram allowed): this stops before the tail of the direct
  // return. Forwards, take the last bin above the threshold: farther surfaces often return
  // less light than the nearest one and are separated from it by a quiet gap.
  const int gap = std::max(2, n / 64);
  w.begin = w.end = w.strongest;
  for (int t = w.strongest, dip = 0; t >= first_bin && dip <= gap; --t) {
    if (profile[t] >= threshold) { w.begin = t; dip = 0; } else { ++dip; }
  }
  for (int t = n - 1; t >= w.strongest; --t)
    if (profile[t] >= threshold) { w.end = t + 1; break; }
  w.found = true;
  return w;
}

}  // namespace nlos
