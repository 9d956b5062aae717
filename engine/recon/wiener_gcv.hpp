// Choosing the LCT Wiener constant from the capture itself, by generalised cross-validation
// (GCV; Golub, Heath & Wahba, Technometrics 1979).
//
// LCT's Wiener inverse G = conj(H) / (|H|^2 + lambda), lambda = 1/snr, restores the padded
// spectrum Y of the weighted, resampled cube. Its fitted data are H G Y, so per frequency the
// residual keeps the fraction r = lambda / (|H|^2 + lambda) of Y, and GCV scores
//   V(lambda) = N sum_k r_k^2 |Y_k|^2 / (sum_k r_k)^2     (N: the grid's size)
// -- the prediction error of leaving each value out, without refitting N times. The constant
// that minimises V is the one the data support: a noisy cube (raw photon counts) gets a small
// snr, a clean one (a restored cube) a large one, where a fixed constant gives both the same.
// Candidates are half an octave apart, from 2^-10 to 2^14; |H|^2 averages 1 over the grid
// (the PSF has unit L2 norm), so that spans every constant the reconstructions use.
// Both backends accumulate the same two sums per candidate and score them alike: GcvSums here,
// shaders/lct_gcv_sums.comp and lct_gcv_choose.comp on the device.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace nlos {

// 2^(k/2) for k = -20 .. 28, ascending.
const std::vector<double>& gcv_snr_candidates();

struct WienerGcv {
  std::vector<double> snr;    // the candidates
  std::vector<double> score;  // V at each; only ratios between candidates mean anything
  std::size_t best = 0;       // index of the smallest score
  // The constant the choice may not go below (LctSettings::snr_floor; 0: none).
  double floor_snr = 0;
  // The constant LCT uses: the best candidate's, raised to floor_snr where it lies below.
  double chosen_snr() const { return std::max(snr.at(best), floor_snr); }
  bool raised_to_floor() const { return snr.at(best) < floor_snr; }
  // The smallest score at the first or last candidate, and used: the best constant may lie beyond.
  bool at_edge() const { return !raised_to_floor() && (best == 0 || best + 1 == snr.size()); }
};

// The per-candidate sums of r^2 |Y|^2 (residual) and r (trace) over a spectrum of `grid_size`
// values, each value counted `weight` times (a real-to-complex half spectrum counts its
// mirrored columns twice).
class GcvSums {
 public:
  explicit GcvSums(const std::vector<double>& snrs);
  void add(double psf_power, double data_power, double weight = 1.0);
  void merge(const GcvSums& other);
  WienerGcv finish(double grid_size) const;

 private:
  std::vector<double> snr_, lambda_, residual_, trace_;
};

}  // namespace nlos
