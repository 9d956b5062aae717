// How far SBL's restored peak lies from a transient's true peak, for the tests of the decay and
// step atoms: the transient behind a convolution model, drawn 20 times under Poisson noise
// over a flat background, each draw restored with the given settings.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "deconv/convolution_model.hpp"
#include "deconv/photon_noise.hpp"
#include "deconv/sbl.hpp"

namespace nlos::test {

// The mean |argmax of the restored window - truth_peak| in bins over the 20 draws (seed 3).
inline double mean_abs_restored_peak_error(const ConvolutionModel& model, const std::vector<double>& truth,
                                           int truth_peak, const SblSettings& settings, double background) {
  const int t = model.bins();
  std::vector<double> clean(t);
  model.forward(truth.data(), clean.data());
  const SblDeconvolver sbl(model, settings);
  std::mt19937_64 rng(3);
  double error = 0;
  const int draws = 20;
  for (int draw = 0; draw < draws; ++draw) {
    std::vector<double> tau(t), out(t);
    for (int i = 0; i < t; ++i)
      tau[i] = static_cast<double>(std::poisson_distribution<long>(clean[i] + background)(rng)) - background;
    sbl.run(tau.data(), photon_noise_variance(tau.data(), t, smoothing_half_width(model.irf_fwhm_bins()), 0.0),
            out.data(), {}, background);
    error += std::abs(static_cast<int>(std::max_element(out.begin(), out.end()) - out.begin()) - truth_peak);
  }
  return error / draws;
}

}  // namespace nlos::test
