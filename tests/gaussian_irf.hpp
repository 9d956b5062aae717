// A sampled Gaussian IRF for the SBL tests that build their convolution model by hand (the
// decay and step atoms): unit sum, time zero at its centre, 16 ps bins.
#pragma once

#include <cmath>
#include <numeric>

#include "deconv/irf_model.hpp"

namespace nlos::test {

// 2 half_length + 1 taps of a Gaussian of sigma_bins bins (standard deviation).
inline PreparedIrf gaussian_irf(double sigma_bins, int half_length) {
  PreparedIrf irf;
  irf.h.resize(2 * half_length + 1);
  for (int i = 0; i <= 2 * half_length; ++i) irf.h[i] = std::exp(-0.5 * std::pow((i - half_length) / sigma_bins, 2));
  const double s = std::accumulate(irf.h.begin(), irf.h.end(), 0.0);
  for (double& v : irf.h) v /= s;
  irf.origin = half_length;
  irf.bin_width_s = 16e-12;
  irf.fwhm_bins = 2.3548200450309493 * sigma_bins;
  return irf;
}

}  // namespace nlos::test
