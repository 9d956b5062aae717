#include "preprocess/echo_window.hpp"

#include <algorithm>
#include <cmath>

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
  const double threshold = w.threshold = w.background + rise * (w.peak - w.background);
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

std::vector<BinRange> split_echo_groups(const std::vector<double>& profile, const EchoWindow& w, int min_gap) {
  std::vector<BinRange> groups;
  if (!w.found) return groups;
  min_gap = std::max(1, min_gap);
  int group_begin = -1, last_above = -1;
  for (int t = w.begin; t < w.end; ++t) {
    if (profile[t] < w.threshold) continue;
    if (group_begin < 0) {
      group_begin = t;
    } else if (t - last_above - 1 >= min_gap) {
      groups.push_back({group_begin, last_above + 1});
      group_begin = t;
    }
    last_above = t;
  }
  if (group_begin >= 0) groups.push_back({group_begin, last_above + 1});
  return groups;
}

}  // namespace nlos

namespace nlos {

std::vector<BinRange> find_echo_groups(const std::vector<double>& profile, int first_bin, const EchoWindow& main,
                                       int smooth_bins, int min_gap, double sigmas) {
  std::vector<BinRange> groups;
  if (!main.found) return groups;
  const int n = static_cast<int>(profile.size());
  first_bin = std::clamp(first_bin, 0, n);
  smooth_bins = std::max(1, smooth_bins);
  const double noise = std::sqrt(std::max(main.background, 1.0) / smooth_bins);
  const double significant = main.background + std::max(sigmas * noise, 0.002 * (main.peak - main.background));
  // Box mean centred on each bin, from a running sum.
  std::vector<double> prefix(n + 1, 0.0);
  for (int t = 0; t < n; ++t) prefix[t + 1] = prefix[t] + profile[t];
  auto holds_signal = [&](int t) {
    if (t >= main.begin && t < main.end && profile[t] >= main.threshold) return true;
    const int a = std::max(0, t - smooth_bins / 2), b = std::min(n, a + smooth_bins);
    return (prefix[b] - prefix[a]) / (b - a) > significant;
  };
  auto keep = [&](BinRange g) {
    const bool has_strongest = main.strongest >= g.begin && main.strongest < g.end;
    // Before the strongest echo the main window's own backward search decides where the
    // echo starts: it stops at the direct return's tail, which merges with it here.
    if (has_strongest) g.begin = std::max(g.begin, main.begin);
    if (!has_strongest && (g.end - g.begin < smooth_bins || g.begin <= first_bin + smooth_bins)) return;
    if (!groups.empty() && g.begin - groups.back().end < min_gap)
      groups.back().end = g.end;
    else
      groups.push_back(g);
  };
  int run_begin = -1;
  for (int t = first_bin; t <= n; ++t) {
    const bool signal = t < n && holds_signal(t);
    if (signal && run_begin < 0) run_begin = t;
    if (!signal && run_begin >= 0) {
      keep({run_begin, t});
      run_begin = -1;
    }
  }
  return groups;
}

}  // namespace nlos
