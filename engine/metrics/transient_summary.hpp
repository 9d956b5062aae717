// Transient metrics averaged over many pixels. One pixel's peak shift is at the mercy of its
// noise (the return of an extended surface is a run of bins of similar height, and the noise
// decides which of them peaks), so restorations are compared over the K pixels whose truth
// holds the most light. Shared by `nlos metrics --brightest K`, the paper's reproduction
// and the scene evaluation. Cubes are pixel-major: pixel p holds values[p * nt .. p * nt + nt).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

#include "metrics/metrics.hpp"

namespace nlos {

// The pixels sorted by their summed counts, largest first (ties: lower index first); at most k.
template <typename T>
std::vector<std::size_t> brightest_pixels(const std::vector<T>& cube, std::size_t nt, std::size_t k) {
  const std::size_t n = nt ? cube.size() / nt : 0;
  std::vector<double> sums(n, 0.0);
  for (std::size_t p = 0; p < n; ++p)
    for (std::size_t t = 0; t < nt; ++t) sums[p] += cube[p * nt + t];
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return sums[a] > sums[b]; });
  order.resize(std::min(k, n));
  return order;
}

struct TransientSummary {
  std::size_t pixels = 0;
  double mean_abs_shift = 0;  // bins
  double mean_fwhm = 0;       // bins
  // |FWHM - the truth's FWHM| per pixel, averaged (bins). A return from an extended surface
  // is a run of bins, so a restoration can be narrower than the truth: this counts that as
  // an error where mean_fwhm counts it as a gain.
  double mean_abs_fwhm_error = 0;
  double mean_ssim = 0;
};

// transient_metrics of `cube` against `truth` (same layout) at each of `pixels`, over bins
// start .. start + length - 1, averaged.
template <typename T, typename U>
TransientSummary summarise_transients(const std::vector<T>& cube, const std::vector<U>& truth, std::size_t nt,
                                      const std::vector<std::size_t>& pixels, int start, int length) {
  TransientSummary s;
  for (std::size_t p : pixels) {
    const std::size_t at = p * nt + static_cast<std::size_t>(start);
    const std::vector<double> trace(cube.begin() + at, cube.begin() + at + length);
    const std::vector<double> gt(truth.begin() + at, truth.begin() + at + length);
    const TransientMetrics m = transient_metrics(trace, &gt);
    s.mean_abs_shift += std::abs(*m.shift);
    s.mean_fwhm += m.fwhm;
    s.mean_abs_fwhm_error += std::abs(m.fwhm - transient_metrics(gt, nullptr).fwhm);
    s.mean_ssim += *m.ssim;
    ++s.pixels;
  }
  if (s.pixels) {
    const double k = static_cast<double>(s.pixels);
    s.mean_abs_shift /= k;
    s.mean_fwhm /= k;
    s.mean_abs_fwhm_error /= k;
    s.mean_ssim /= k;
  }
  return s;
}

}  // namespace nlos
