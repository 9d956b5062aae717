// The restoration's goodness of fit (deconv/restoration_fit.hpp): Pearson's chi-square of a
// restored transient convolved back with the IRF against the counts, over its expectation.
// The truth's own transient gives 1 on Poisson counts, bright or photon-starved; a transient a
// few bins off, too weak or missing gives far more; bins outside the restored windows are left
// out, and so is a transient whose model expects under a photon; over a simulated capture
// SBL's restoration explains the counts as well as the truth does while an over-regularised
// Tikhonov does not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "deconv/convolution_model.hpp"
#include "deconv/restoration_fit.hpp"
#include "sim/capture_simulator.hpp"
#include "sim/scene.hpp"

namespace nlos {
namespace {

constexpr int kBins = 256;
constexpr double kBackground = 0.2;  // counts per bin

// Two returns of `photons` and 3/8 of it, 120 bins apart (the IRF reaches 49 bins either side),
// behind a 500 ps Gaussian at 16 ps bins.
constexpr int kFirst = 60, kSecond = 180;
std::vector<float> two_returns(float photons = 4000.0f) {
  std::vector<float> x(kBins, 0.0f);
  x[kFirst] = photons;
  x[kSecond] = 0.375f * photons;
  return x;
}

// Poisson counts of `x` convolved with `irf` on top of `background` counts a bin.
std::vector<float> poisson_counts(const std::vector<float>& x, const PreparedIrf& irf, std::uint64_t seed,
                                  double background = kBackground) {
  std::vector<float> mean(kBins);
  convolve_with_kernel(irf.h, irf.origin, x.data(), kBins, mean.data());
  std::mt19937_64 rng(seed);
  std::vector<float> counts(kBins);
  for (int t = 0; t < kBins; ++t)
    counts[t] = static_cast<float>(std::poisson_distribution<long>(mean[t] + background)(rng));
  return counts;
}

const std::vector<std::uint8_t> kEveryBin(kBins, 1);

// The mean reduced chi-square of the truth over `draws` Poisson draws.
double mean_truth_fit(float photons, double background, int draws, double* expected = nullptr) {
  const PreparedIrf irf = prepare_irf(load_irf("gauss:500"), 16e-12);
  const std::vector<float> truth = two_returns(photons);
  double sum = 0;
  for (int d = 0; d < draws; ++d) {
    const TransientFit fit = transient_fit(truth.data(), poisson_counts(truth, irf, 100 + d, background).data(),
                                           kEveryBin.data(), kBins, irf, background);
    EXPECT_EQ(fit.bins, kBins);
    sum += fit.reduced_chi2;
    if (expected) *expected = fit.expected;
  }
  return sum / draws;
}

TEST(RestorationFit, TheTruthExplainsBrightPoissonCountsToOne) {
  double expected = 0;
  const double mean = mean_truth_fit(4000.0f, kBackground, 60, &expected);
  // The bins the model expects a photon or more in (about 155: the two blurred returns) add 1
  // each to the expectation, the background bins 0.2.
  EXPECT_GT(expected, 150);
  EXPECT_LT(expected, 230);
  // One draw's standard deviation is about sqrt(2 / expected), 0.1 here; 60 draws' mean, 0.015.
  EXPECT_NEAR(mean, 1.0, 0.06) << "over an expectation of " << expected;
}

// 40 photons in a transient and 0.02 background a bin: nearly every bin holds 0 or 1 count,
// where a chi-square per bin over the bins of a photon or more would not be near 1.
TEST(RestorationFit, TheTruthExplainsPhotonStarvedCountsToOne) {
  double expected = 0;
  const double mean = mean_truth_fit(29.0f, 0.02, 400, &expected);
  EXPECT_LT(expected, 50) << "photon-starved: the expectation is about the photons";
  EXPECT_NEAR(mean, 1.0, 0.06) << "over an expectation of " << expected;
}

TEST(RestorationFit, AReturnAFewBinsOffTooWeakOrMissingIsFarAboveOne) {
  const PreparedIrf irf = prepare_irf(load_irf("gauss:500"), 16e-12);
  const std::vector<float> truth = two_returns();
  const std::vector<float> counts = poisson_counts(truth, irf, 7);
  auto fit_of = [&](const std::vector<float>& x) {
    return transient_fit(x.data(), counts.data(), kEveryBin.data(), kBins, irf, kBackground).reduced_chi2;
  };
  const double right = fit_of(truth);
  EXPECT_LT(right, 1.4);
  // Behind a 31-bin IRF a bin's shift moves 4000 photons' model by a few counts a bin, within
  // their noise; three bins, by more than it.
  for (int shift : {-6, -3, 3, 6}) {
    std::vector<float> moved(kBins, 0.0f);
    for (int t = 0; t < kBins; ++t)
      if (t + shift >= 0 && t + shift < kBins) moved[t + shift] = truth[t];
    // A shift of s bins leaves about (s x slope)^2 / model a bin, the slope up to 6 counts a bin.
    EXPECT_GT(fit_of(moved), right + 1.0) << "shifted by " << shift << " bins";
  }
  std::vector<float> weak = truth;
  for (float& v : weak) v *= 0.7f;
  // Three tenths of the light missing leave 0.09 x the model a bin, about 4 where it is bright.
  EXPECT_GT(fit_of(weak), right + 2.0) << "three tenths of the light missing";
  // A restoration that explains nothing is scored where the photons are, not left out.
  EXPECT_GT(fit_of(std::vector<float>(kBins, 0.0f)), 20.0);
}

TEST(RestorationFit, BinsNotAssessedAndModelsWithoutAPhotonAreLeftOut) {
  const PreparedIrf irf = prepare_irf(load_irf("gauss:500"), 16e-12);
  std::vector<float> nothing(kBins, 0.0f), counts(kBins, 0.0f);
  counts[40] = 3.0f;
  const TransientFit empty = transient_fit(nothing.data(), counts.data(), kEveryBin.data(), kBins, irf, 0.0);
  EXPECT_EQ(empty.bins, 0) << "a model of no photon is not assessed";
  EXPECT_EQ(empty.reduced_chi2, 0.0);
  const std::vector<float> truth = two_returns();
  const std::vector<float> data = poisson_counts(truth, irf, 11);
  // Only the first return's bins assessed: the second moved by 20 bins changes nothing there.
  std::vector<std::uint8_t> first_part(kBins, 0);
  std::fill(first_part.begin(), first_part.begin() + 120, 1);
  const TransientFit all = transient_fit(truth.data(), data.data(), kEveryBin.data(), kBins, irf, kBackground);
  const TransientFit part = transient_fit(truth.data(), data.data(), first_part.data(), kBins, irf, kBackground);
  EXPECT_EQ(part.bins, 120);
  EXPECT_LT(part.expected, all.expected - 30);
  std::vector<float> second_moved = truth;
  second_moved[kSecond] = 0.0f;
  second_moved[kSecond + 20] = truth[kSecond];
  const TransientFit part_moved = transient_fit(second_moved.data(), data.data(), first_part.data(), kBins, irf, kBackground);
  EXPECT_EQ(part_moved.bins, part.bins);
  EXPECT_DOUBLE_EQ(part_moved.reduced_chi2, part.reduced_chi2);
  EXPECT_GT(transient_fit(second_moved.data(), data.data(), kEveryBin.data(), kBins, irf, kBackground).reduced_chi2,
            all.reduced_chi2 + 1.0);
}

// The median over the assessed pixels of a restoration of `sim.noisy` whose cube is `cube`.
double median_fit(const SimulatedCapture& sim, RestorationResult r, const TransientCube* cube = nullptr) {
  if (cube) r.cube = *cube;
  assess_restoration_fit(sim.noisy, sim.irf, r);
  EXPECT_GT(r.fit_assessed, 100);
  for (std::size_t p = 0; p < r.pixels.size(); ++p)
    if (r.pixels[p].state == PixelState::Empty) {
      EXPECT_EQ(r.pixels[p].fit_bins, 0) << "pixel " << p;
    }
  EXPECT_LE(r.fit_reduced_chi2_p10, r.fit_reduced_chi2_median);
  EXPECT_LE(r.fit_reduced_chi2_median, r.fit_reduced_chi2_p90);
  return r.fit_reduced_chi2_median;
}

// On the paper's letter behind its 500 ps pulse: the truth's transients (the simulation's
// before the IRF) explain the counts to about 1, and so do SBL's, although they are not the
// truth's: the counts cannot tell them apart. Tikhonov with a thousand times its default
// lambda smooths away what the counts hold and stays well above.
TEST(RestorationFit, SblExplainsASimulatedCaptureAsWellAsTheTruth) {
  SimulationSettings s = paper_letter_settings();
  s.seed = 3;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:E,depth=0.6,size=0.5"), s);
  RestorationSettings rs;
  rs.method = DeconvMethod::Sbl;
  const RestorationResult sbl = restore_cube(sim.noisy, 0, sim.irf, rs);
  ASSERT_FALSE(sbl.windows.empty());
  const double truth = median_fit(sim, sbl, &sim.impulse);
  const double restored = median_fit(sim, sbl);
  EXPECT_NEAR(truth, 1.0, 0.1);
  EXPECT_NEAR(restored, truth, 0.15) << "SBL " << restored << ", the truth " << truth;
  rs.method = DeconvMethod::Tikhonov;
  rs.tikhonov.lambda = 1000 * TikhonovSettings{}.lambda;
  const double smoothed = median_fit(sim, restore_cube(sim.noisy, 0, sim.irf, rs));
  EXPECT_GT(smoothed, truth + 0.5) << "an over-regularised Tikhonov";
}

}  // namespace
}  // namespace nlos
