#include "metrics/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "metrics/signal_stats.hpp"

namespace nlos {
namespace {

constexpr double kC1 = 0.01 * 0.01, kC2 = 0.03 * 0.03;  // (K L)^2 with L = 1

double ssim_of_window(const double* a, const double* b, const std::vector<std::size_t>& idx) {
  const double n = static_cast<double>(idx.size());
  double ma = 0, mb = 0;
  for (std::size_t i : idx) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double va = 0, vb = 0, cov = 0;
  for (std::size_t i : idx) {
    va += (a[i] - ma) * (a[i] - ma);
    vb += (b[i] - mb) * (b[i] - mb);
    cov += (a[i] - ma) * (b[i] - mb);
  }
  const double norm = n > 1 ? n - 1 : 1;  // sample covariances
  va /= norm;
  vb /= norm;
  cov /= norm;
  return ((2 * ma * mb + kC1) * (2 * cov + kC2)) / ((ma * ma + mb * mb + kC1) * (va + vb + kC2));
}

std::vector<double> by_max(const std::vector<double>& v) {
  const double m = *std::max_element(v.begin(), v.end());
  std::vector<double> out(v);
  if (m > 0)
    for (double& x : out) x /= m;
  return out;
}

}  // namespace

std::vector<double> normalise_to_unit_range(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  std::vector<double> out(v.size(), 0.0);
  if (*hi > *lo)
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = (v[i] - *lo) / (*hi - *lo);
  return out;
}

double ssim_1d(const std::vector<double>& a, const std::vector<double>& b, int window) {
  const int n = static_cast<int>(a.size());
  window = std::min(window, n);
  double sum = 0;
  int count = 0;
  std::vector<std::size_t> idx(window);
  for (int s = 0; s + window <= n; ++s) {
    for (int k = 0; k < window; ++k) idx[k] = s + k;
    sum += ssim_of_window(a.data(), b.data(), idx);
    ++count;
  }
  return count ? sum / count : 1.0;
}

double ssim_2d(const std::vector<double>& a, const std::vector<double>& b, int width, int height, int window) {
  window = std::min({window, width, height});
  double sum = 0;
  int count = 0;
  std::vector<std::size_t> idx(static_cast<std::size_t>(window) * window);
  for (int y = 0; y + window <= height; ++y)
    for (int x = 0; x + window <= width; ++x) {
      std::size_t k = 0;
      for (int dy = 0; dy < window; ++dy)
        for (int dx = 0; dx < window; ++dx) idx[k++] = static_cast<std::size_t>(y + dy) * width + x + dx;
      sum += ssim_of_window(a.data(), b.data(), idx);
      ++count;
    }
  return count ? sum / count : 1.0;
}

double relative_l2(const std::vector<float>& ours, const std::vector<double>& ref) {
  if (ours.size() != ref.size()) throw InputError("relative L2: the volumes differ in size");
  double num = 0, den = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    num += (ours[i] - ref[i]) * (ours[i] - ref[i]);
    den += ref[i] * ref[i];
  }
  return std::sqrt(num / den);
}

double psnr_db(const std::vector<double>& a, const std::vector<double>& b) {
  double mse = 0;
  for (std::size_t i = 0; i < a.size(); ++i) mse += (a[i] - b[i]) * (a[i] - b[i]);
  mse /= a.size();
  return mse > 0 ? 10 * std::log10(1.0 / mse) : 300.0;
}

double shannon_entropy_bits(const std::vector<double>& v, int bins) {
  std::vector<double> hist(bins, 0.0);
  for (double x : v) hist[std::clamp(static_cast<int>(x * bins), 0, bins - 1)] += 1;
  double h = 0;
  for (double c : hist)
    if (c > 0) {
      const double p = c / v.size();
      h -= p * std::log2(p);
    }
  return h;
}

TransientMetrics transient_metrics(const std::vector<double>& trace, const std::vector<double>* truth) {
  if (trace.empty()) throw InputError("transient metrics need a non-empty trace");
  if (truth && truth->size() != trace.size()) throw InputError("trace and truth differ in length");
  TransientMetrics m;
  const std::vector<double> t = by_max(trace);
  m.peak = static_cast<int>(argmax(t.data(), t.size()));
  m.fwhm = fwhm_samples(t.data(), t.size());
  std::vector<double> background;
  if (truth) {
    const std::vector<double> g = by_max(*truth);
    const int truth_peak = static_cast<int>(argmax(g.data(), g.size()));
    m.shift = m.peak - truth_peak;
    m.ssim = ssim_1d(t, g);
    for (std::size_t i = 0; i < t.size(); ++i)
      if (g[i] < 1e-3) background.push_back(t[i]);
  } else {
    for (std::size_t i = 0; i < t.size(); ++i)
      if (std::abs(static_cast<double>(i) - m.peak) > 3 * std::max(1.0, m.fwhm)) background.push_back(t[i]);
  }
  if (background.size() > 1) {
    double mean = 0;
    for (double b : background) mean += b;
    mean /= background.size();
    double var = 0;
    for (double b : background) var += (b - mean) * (b - mean);
    m.bg_std = std::sqrt(var / background.size());
  }
  m.snr_db = m.bg_std > 1e-15 ? std::min(300.0, 20 * std::log10(1.0 / m.bg_std)) : 300.0;
  return m;
}

ImageMetrics image_metrics(const std::vector<double>& image, const std::vector<double>* truth, int width, int height) {
  if (image.size() != static_cast<std::size_t>(width) * height) throw InputError("image size does not match its shape");
  if (truth && truth->size() != image.size()) throw InputError("image and truth differ in size");
  ImageMetrics m;
  const std::vector<double> a = normalise_to_unit_range(image);
  double mean = 0;
  for (double x : a) mean += x;
  mean /= a.size();
  double var = 0;
  for (double x : a) var += (x - mean) * (x - mean);
  m.std = std::sqrt(var / a.size());
  m.entropy_bits = shannon_entropy_bits(a);
  if (truth) {
    const std::vector<double> g = normalise_to_unit_range(*truth);
    m.ssim = ssim_2d(a, g, width, height);
    m.psnr_db = psnr_db(a, g);
  }
  return m;
}

}  // namespace nlos
