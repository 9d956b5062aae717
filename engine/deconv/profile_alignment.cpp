#include "deconv/profile_alignment.hpp"

#include <algorithm>

namespace nlos {

int window_onset_bin(const double* values, int n) {
  double total = 0;
  for (int t = 0; t < n; ++t) total += std::max(0.0, values[t]);
  if (!(total > 0)) return 0;
  double gathered = 0;
  for (int t = 0; t < n; ++t) {
    gathered += std::max(0.0, values[t]);
    if (gathered >= kOnsetFraction * total) return t;
  }
  return n - 1;
}

int onset_lag(int own_onset, const double* other, int n, int max_lag) {
  return std::clamp(window_onset_bin(other, n) - own_onset, -max_lag, max_lag);
}

void shift_window(std::vector<double>& values, int lag) {
  if (lag == 0) return;
  const int n = static_cast<int>(values.size());
  std::vector<double> shifted(values.size(), 0.0);
  for (int t = std::max(0, -lag); t < std::min(n, n - lag); ++t) shifted[t] = values[t + lag];
  values.swap(shifted);
}

}  // namespace nlos
