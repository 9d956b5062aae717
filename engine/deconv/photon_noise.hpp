// The photon noise SBL weighs its data by (algorithms.md §5: tau = K y + n). Photon counts are
// Poisson, so a bin's noise variance is its expected count; the counts themselves, averaged
// over the IRF's resolution, estimate it.
#pragma once

namespace nlos {

// Half-width h (bins) of the averages below: half the IRF's FWHM, the resolution below which
// the data hold no structure.
int smoothing_half_width(double irf_fwhm_bins);

// Half-width of photon_bin_variance's average: smoothing_half_width, but at least
// kMinVarianceHalfWidth bins. Behind a narrow (measured SPAD) IRF h is a bin or two, and the
// mean of 3 bins of a few photons is too noisy a variance: a bin that happens to hold fewer
// photons weighs more, which pulls a faint return down (by half, over the photon-starved
// returns of the Sbl tests) and widens the restored transients.
constexpr int kMinVarianceHalfWidth = 4;
int variance_half_width(double irf_fwhm_bins);

// One noise variance for a window of raw counts (background included): the expected count
// where the photons are, sum_t c(t) lambda(t) / sum_t c(t), with lambda(t) the mean count over
// bins t - h .. t + h. Using c(t) itself for lambda(t) (sum c^2 / sum c) adds each photon's own
// count, +1: harmless for bright returns, but five times the real variance for a
// photon-starved capture, where SBL then prunes away most of the signal. Never below the
// background's own variance (`background`, counts per bin); 1 for a window without counts.
double photon_noise_variance(const double* counts, int length, int half_width, double background);

// A noise variance per bin (SBL's NoiseModel::Poisson): the mean count over bins t - h .. t + h
// (h = variance_half_width) of tau + background (tau: the window less its background), never below
// the background, nor below one photon in the bins averaged (1 / (2h + 1) counts a bin), nor
// below floor_ratio times the window's one variance (`window_variance`, photon_noise_variance).
// With one variance for the window, the bright returns set it and the photons of a faint one
// (a far object beside a near one) weigh as noise; per bin each return is weighed by its own
// counts. The floors keep bins of near-zero counts from weighing as if they were exact (a bin
// with 0 counts has an expected count above 0): without the one-photon floor a ratio of 0.03
// let the photon-starved letters' empty bins dominate the fit (README).
void photon_bin_variance(const double* tau, int length, int half_width, double background, double window_variance,
                         double floor_ratio, double* variance);

}  // namespace nlos
