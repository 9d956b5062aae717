// The quality measures the paper reports (algorithms.md §7).
//
// Per transient (both traces normalised to their maximum): peak location, its shift from the
// truth's peak, FWHM, BG_STD (standard deviation over the background bins, i.e. where the
// truth is below 1e-3 of its peak, or, without truth, farther than 3 FWHM from the peak),
// SNR = 20 log10(peak / BG_STD) in dB (capped at 300 dB), and 1-D SSIM against the truth
// (11-sample uniform window).
// Per image (normalised to [0, 1] by min and max): SSIM against the truth (7 x 7 uniform
// window, sample covariances, as scikit-image's default), PSNR, STD and the Shannon entropy
// (bits) of the 256-bin histogram.
#pragma once

#include <optional>
#include <vector>

namespace nlos {

struct TransientMetrics {
  int peak = 0;
  std::optional<int> shift;  // peak - truth peak
  double fwhm = 0;
  double bg_std = 0;
  double snr_db = 0;
  std::optional<double> ssim;
};

TransientMetrics transient_metrics(const std::vector<double>& trace, const std::vector<double>* truth);

struct ImageMetrics {
  std::optional<double> ssim, psnr_db;
  double std = 0;
  double entropy_bits = 0;
};

// Images row-major, width x height; `truth` may be null (no-reference metrics only).
ImageMetrics image_metrics(const std::vector<double>& image, const std::vector<double>* truth, int width, int height);

// ||ours - reference|| / ||reference|| (volumes against reference volumes).
double relative_l2(const std::vector<float>& ours, const std::vector<double>& reference);

// Building blocks, exposed for tests.
std::vector<double> normalise_to_unit_range(const std::vector<double>& v);  // (v - min) / (max - min)
double ssim_1d(const std::vector<double>& a, const std::vector<double>& b, int window = 11);
double ssim_2d(const std::vector<double>& a, const std::vector<double>& b, int width, int height, int window = 7);
double psnr_db(const std::vector<double>& a, const std::vector<double>& b);  // data range 1
double shannon_entropy_bits(const std::vector<double>& unit_range_values, int bins = 256);

}  // namespace nlos
