#include "deconv/residual_smoothing.hpp"

#include <algorithm>
#include <cmath>

namespace nlos {

double residual_smoothing_bins(double irf_fwhm_bins) { return std::max(2.0, irf_fwhm_bins / 2.3548200450309493); }

int residual_smoothing_half_width(double sigma_bins) { return static_cast<int>(std::ceil(3 * sigma_bins)); }

std::vector<double> residual_smoothing_taps(double sigma_bins) {
  const int half_width = residual_smoothing_half_width(sigma_bins);
  std::vector<double> taps(2 * half_width + 1);
  for (int d = -half_width; d <= half_width; ++d) taps[d + half_width] = std::exp(-0.5 * d * d / (sigma_bins * sigma_bins));
  return taps;
}

void add_smoothed_residual(const ConvolutionModel& model, const double* tau, const std::vector<double>& taps,
                           bool nonnegative, double* y) {
  const int t = model.bins();
  std::vector<double> residual(t);
  model.forward(y, residual.data());
  for (int i = 0; i < t; ++i) residual[i] = tau[i] - residual[i];
  const int half_width = static_cast<int>(taps.size() / 2);
  for (int i = 0; i < t; ++i) {
    double sum = 0, weight = 0;
    for (int j = std::max(0, i - half_width); j <= std::min(t - 1, i + half_width); ++j) {
      sum += taps[j - i + half_width] * residual[j];
      weight += taps[j - i + half_width];
    }
    const double v = y[i] + sum / weight;
    y[i] = nonnegative ? std::max(0.0, v) : v;
  }
}

}  // namespace nlos
