// Two returns through an IRF at one amplitude, for the numerical stress tests of SBL across
// the counts a capture can hold (test_deconv: the CPU path at every update and noise model;
// test_gpu_deconv: float32 on the device against it). A 3 x 3 scan of identical pixels, 512
// bins of 16 ps, returns at bin 200 and `second` of `amplitude` counts each, noise-free
// expected counts plus `background` per bin (or one Poisson draw of them).
#pragma once

#include <algorithm>
#include <random>
#include <vector>

#include "core/transient_cube.hpp"
#include "deconv/convolution_model.hpp"
#include "deconv/irf_model.hpp"

namespace nlos::test {

struct DynamicRangeCase {
  static constexpr int kGrid = 3, kBins = 512, kFirst = 200;
  static constexpr double kBinSeconds = 16e-12;
  int second = 0;
  double amplitude = 0;
  TransientCube cube;
};

// `second`: the later return's bin (two IRF widths or more after kFirst, so each is a peak of
// its own); `poisson_seed` 0: the expected counts themselves.
inline DynamicRangeCase dynamic_range_case(const PreparedIrf& irf, int second, double amplitude, double background,
                                           unsigned poisson_seed = 0) {
  DynamicRangeCase c;
  c.second = second;
  c.amplitude = amplitude;
  const int t = DynamicRangeCase::kBins;
  const ConvolutionModel model(irf, t);
  std::vector<double> y(t, 0.0), clean(t);
  y[DynamicRangeCase::kFirst] = amplitude;
  y[second] = amplitude;
  model.forward(y.data(), clean.data());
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

}  // namespace nlos::test
