#include "deconv/residual_smoothing.hpp"

#include <algorithm>
#include <cmath>

namespace nlos {

namespace {

constexpr double kFwhmPerSigma = 2.3548200450309493;

// out[i] = sum_j taps[j - i] v[j] / sum_j taps[j - i] over the window's bins j.
void smooth(const std::vector<double>& v, const std::vector<double>& taps, std::vector<double>& out) {
  const int t = static_cast<int>(v.size()), half_width = static_cast<int>(taps.size() / 2);
  out.assign(t, 0.0);
  for (int i = 0; i < t; ++i) {
    double sum = 0, weight = 0;
    for (int j = std::max(0, i - half_width); j <= std::min(t - 1, i + half_width); ++j) {
      sum += taps[j - i + half_width] * v[j];
      weight += taps[j - i + half_width];
    }
    out[i] = sum / weight;
  }
}

}  // namespace

double residual_smoothing_bins(double irf_fwhm_bins) { return std::max(2.0, irf_fwhm_bins / kFwhmPerSigma); }

double restoring_beam_bins(double requested_bins, double irf_fwhm_bins) {
  return std::max(0.0, std::min(requested_bins, irf_fwhm_bins / kFwhmPerSigma));
}

int residual_smoothing_half_width(double sigma_bins) { return static_cast<int>(std::ceil(3 * sigma_bins)); }

std::vector<double> residual_smoothing_taps(double sigma_bins) {
  if (!(sigma_bins > 0)) return {};
  const int half_width = residual_smoothing_half_width(sigma_bins);
  std::vector<double> taps(2 * half_width + 1);
  for (int d = -half_width; d <= half_width; ++d) taps[d + half_width] = std::exp(-0.5 * d * d / (sigma_bins * sigma_bins));
  return taps;
}

void render_restored_window(const ConvolutionModel& model, const double* tau, const std::vector<double>& beam_taps,
                            const std::vector<double>& residual_taps, bool nonnegative, double* y) {
  const int t = model.bins();
  std::vector<double> mu(y, y + t), components = mu, residual;
  if (!beam_taps.empty()) smooth(mu, beam_taps, components);
  if (!residual_taps.empty()) {
    std::vector<double> unexplained(t);
    model.forward(mu.data(), unexplained.data());
    for (int i = 0; i < t; ++i) unexplained[i] = tau[i] - unexplained[i];
    smooth(unexplained, residual_taps, residual);
  }
  for (int i = 0; i < t; ++i) {
    const double v = components[i] + (residual.empty() ? 0.0 : residual[i]);
    y[i] = nonnegative ? std::max(0.0, v) : v;
  }
}

}  // namespace nlos
