// Two returns through an IRF at one amplitude, for the numerical stress tests of SBL across
// the counts a capture can hold (test_deconv: the CPU path at every update and noise model;
// test_gpu_deconv: float32 on the device against it). A 3 x 3 scan of identical pixels, 512
// bins of 16 ps, returns at bin 200 and `second` of `amplitude` counts each over a background
// of a thousandth of a return per bin (so the problem keeps its shape at every amplitude):
// the noise-free expected counts, or one Poisson draw of them.
#pragma once

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "core/transient_cube.hpp"
#include "deconv/convolution_model.hpp"
#include "deconv/irf_model.hpp"
#include "deconv/restoration.hpp"

namespace nlos::test {

struct DynamicRangeCase {
  static constexpr int kGrid = 3, kBins = 512, kFirst = 200;
  static constexpr double kBinSeconds = 16e-12, kBackgroundPerReturn = 1e-3;
  int second = 0;
  double amplitude = 0;
  TransientCube cube;
};

// The IRFs the stress tests run behind, each with the bin of its second return: two FWHM
// after the first, so each return is a peak of its own.
struct DynamicRangeIrf {
  const char* name;
  PreparedIrf irf;
  int second;
};
inline std::vector<DynamicRangeIrf> dynamic_range_irfs() {
  return {{"measured", prepare_irf(load_irf(NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat"), 16e-12), 236},
          {"gauss:500", prepare_irf(load_irf("gauss:500"), 16e-12), 262}};
}

// `poisson_seed` 0: the expected counts themselves.
inline DynamicRangeCase dynamic_range_case(const DynamicRangeIrf& irf, double amplitude, unsigned poisson_seed = 0) {
  DynamicRangeCase c;
  c.second = irf.second;
  c.amplitude = amplitude;
  const int t = DynamicRangeCase::kBins;
  const ConvolutionModel model(irf.irf, t);
  std::vector<double> y(t, 0.0), clean(t);
  y[DynamicRangeCase::kFirst] = amplitude;
  y[irf.second] = amplitude;
  model.forward(y.data(), clean.data());
  const double background = DynamicRangeCase::kBackgroundPerReturn * amplitude;
  c.cube = TransientCube(DynamicRangeCase::kGrid, DynamicRangeCase::kGrid, t, DynamicRangeCase::kBinSeconds, 0.5);
  std::mt19937_64 rng(poisson_seed);
  for (std::size_t p = 0; p < c.cube.pixel_count(); ++p)
    for (int i = 0; i < t; ++i) {
      const double expected = std::max(0.0, clean[i]) + background;
      double counts = expected;
      if (poisson_seed != 0 && expected > 0) counts = static_cast<double>(std::poisson_distribution<long long>(expected)(rng));
      c.cube.counts[p * t + i] = static_cast<float>(counts);
    }
  return c;
}

// SBL with `update` and `noise` on one fixed window: the tests are of SBL, not of the gating
// (which weighs the echo against the Poisson noise of its counts).
inline RestorationSettings dynamic_range_settings(SblUpdate update, NoiseModel noise, TemporalWindow window) {
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  s.sbl.update = update;
  s.sbl.noise = noise;
  s.windows = {window};
  return s;
}

inline std::string dynamic_range_label(const DynamicRangeIrf& irf, SblUpdate update, NoiseModel noise, double amplitude,
                                       unsigned poisson_seed) {
  return std::string(irf.name) + ", " + sbl_update_name(update) + ", " + noise_model_name(noise) + ", " +
         std::to_string(amplitude) + " counts" + (poisson_seed ? ", Poisson" : "");
}

}  // namespace nlos::test
