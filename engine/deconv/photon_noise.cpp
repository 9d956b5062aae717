#include "deconv/photon_noise.hpp"

#include <algorithm>

namespace nlos {

int smoothing_half_width(double irf_fwhm_bins) { return std::max(0, static_cast<int>(irf_fwhm_bins / 2)); }
int variance_half_width(double irf_fwhm_bins) {
  return std::max(smoothing_half_width(irf_fwhm_bins), kMinVarianceHalfWidth);
}

double photon_noise_variance(const double* c, int length, int half_width, double background) {
  double counts = 0, weighted = 0, running = 0;
  int lo = 0, hi = -1;  // the bins [lo, hi] summed in `running`
  for (int t = 0; t < length; ++t) {
    counts += c[t];
    while (hi < std::min(length - 1, t + half_width)) running += c[++hi];
    while (lo < t - half_width) running -= c[lo++];
    if (c[t] != 0) weighted += c[t] * running / (hi - lo + 1);
  }
  if (!(counts > 0)) return 1.0;
  return std::max({weighted / counts, background, 1e-12});
}

void photon_bin_variance(const double* tau, int length, int half_width, double background, double window_variance,
                         double floor_ratio, double* variance) {
  // One photon in the 2h + 1 bins averaged: below that the counts do not know the mean.
  const double one_photon = 1.0 / (2 * half_width + 1);
  const double floor = std::max({background, floor_ratio * window_variance, one_photon});
  for (int t = 0; t < length; ++t) {
    // Summed afresh per bin (2h + 1 terms), as the device does, so both round alike.
    const int lo = std::max(0, t - half_width), hi = std::min(length - 1, t + half_width);
    double sum = 0;
    for (int u = lo; u <= hi; ++u) sum += tau[u];
    variance[t] = std::max(sum / (hi - lo + 1) + background, floor);
  }
}

}  // namespace nlos
