// SBL's step atoms (step_atoms.hpp, SblSettings::step_atom_bins): the atom, the IRF it is
// fitted with and the synthesis against hand-computed values, the settings it refuses, and
// what it is for: behind a broad IRF the restored peak of a step-and-decay return nearer its
// onset than with spikes, while a point return keeps its place and its light.
#include <algorithm>
#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "deconv/photon_noise.hpp"
#include "deconv/sbl.hpp"
#include "deconv/step_atoms.hpp"
#include "gaussian_irf.hpp"
#include "restored_peak_error.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

using test::gaussian_irf;

TEST(StepAtoms, TheAtomTheFittedIrfAndTheSynthesisMatchHandComputedValues) {
  // 1.5 bins: ceil(9) = 9 taps exp(-k / 1.5) over their sum.
  const std::vector<double> atom = causal_decay_taps(1.5);
  ASSERT_EQ(atom.size(), 9u);
  double sum = 0;
  for (int k = 0; k < 9; ++k) sum += std::exp(-k / 1.5);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(atom[k], std::exp(-k / 1.5) / sum, 1e-15) << k;
  EXPECT_EQ(causal_decay_taps(1.5, 4).size(), 4u) << "capped where asked";
  for (double bad : {0.0, -1.0, std::nan("")}) EXPECT_THROW(causal_decay_taps(bad), InputError) << bad;

  // The fitted IRF: [1, 2, 1] / 4 convolved with [2, 1] / 3, time zero where the IRF's was.
  PreparedIrf irf;
  irf.h = {0.25, 0.5, 0.25};
  irf.origin = 1;
  irf.fwhm_bins = 2;
  const PreparedIrf fitted = irf_convolved_with_atom(irf, {2.0 / 3, 1.0 / 3});
  ASSERT_EQ(fitted.h.size(), 4u);
  const double expected[] = {2.0 / 12, 5.0 / 12, 4.0 / 12, 1.0 / 12};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(fitted.h[i], expected[i], 1e-15) << i;
  EXPECT_EQ(fitted.origin, 1);
  EXPECT_EQ(fitted.peak, 1);
  EXPECT_EQ(fitted.fwhm_bins, 2) << "the noise model and the rendering keep the instrument's width";

  // The synthesis in place: 3 at bin 1 and 6 at bin 3 of 5, atom [0.5, 0.3, 0.2]; what falls
  // past the window's end is dropped.
  std::vector<double> y = {0, 3, 0, 6, 0};
  synthesise_steps({0.5, 0.3, 0.2}, y.data(), 5);
  const double synthesised[] = {0, 1.5, 0.9, 0.6 + 3.0, 1.8};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(y[i], synthesised[i], 1e-15) << i;
}

TEST(StepAtoms, AreRefusedBesideDecayAtomsAndBelowZero) {
  const ConvolutionModel model(gaussian_irf(3, 10), 64);
  SblSettings s;
  EXPECT_GT(s.step_atom_bins, 0) << "the default has step atoms";
  s.step_atom_bins = 4;
  EXPECT_NO_THROW(SblDeconvolver(model, s));
  s.decay_atom_bins = 4;
  EXPECT_THROW(SblDeconvolver(model, s), InputError) << "step atoms replace the spikes the decay atoms sit beside";
  s.decay_atom_bins = 0;
  s.step_atom_bins = -1;
  EXPECT_THROW(SblDeconvolver(model, s), InputError);
  EXPECT_THROW(sbl_settings_for_bin_width(s, 16e-12), InputError) << "both backends' settings pass here";
}

// With the residual and the beam off, SBL with step atoms is SBL with spikes fitted through the
// IRF convolved with the atom, its posterior mean then synthesised from the atom.
TEST(StepAtoms, AreSpikesFittedThroughTheConvolvedIrfAndSynthesised) {
  const PreparedIrf irf = gaussian_irf(13.2, 40);
  const int t = 256;
  const ConvolutionModel model(irf, t);
  const std::vector<double> atom = causal_decay_taps(4);
  const ConvolutionModel fitted(irf_convolved_with_atom(irf, atom), t);
  std::vector<double> y(t, 0.0), clean(t), tau(t);
  for (int i = 90; i < 160; ++i) y[i] = 30 * std::pow(1 + (i - 90) / 10.0, -3);
  model.forward(y.data(), clean.data());
  std::mt19937_64 rng(5);
  for (int i = 0; i < t; ++i) tau[i] = static_cast<double>(std::poisson_distribution<long>(clean[i])(rng));
  SblSettings s;
  s.keep_residual = false;
  s.restoring_beam_bins = 0;
  s.step_atom_bins = 0;  // spikes, fitted through the convolved IRF by hand
  const double variance = photon_noise_variance(tau.data(), t, smoothing_half_width(irf.fwhm_bins), 0.0);
  std::vector<double> spikes(t), steps(t);
  SblDeconvolver(fitted, s).run(tau.data(), variance, spikes.data());
  synthesise_steps(atom, spikes.data(), t);
  s.step_atom_bins = 4;
  const SblStatus st = SblDeconvolver(model, s).run(tau.data(), variance, steps.data());
  EXPECT_TRUE(st.converged);
  for (int i = 0; i < t; ++i) ASSERT_NEAR(steps[i], spikes[i], 1e-9 * 30) << i;
  EXPECT_GT(*std::max_element(steps.begin(), steps.end()), 1.0) << "the return was restored";
}

// The mean |restored peak - truth's| with the defaults (residual and beam included) and the
// given step atoms.
double mean_abs_peak_error(const ConvolutionModel& model, const std::vector<double>& truth, int truth_peak,
                           double step_bins, double background) {
  SblSettings s;
  s.step_atom_bins = step_bins;
  return test::mean_abs_restored_peak_error(model, truth, truth_peak, s, background);
}

// A surface's return seen from one wall point (the decay atoms' test case): a step at bin 100
// falling as (1 + k/10)^-3 over 70 bins, behind a 500 ps Gaussian (13.2 bins at 16 ps), with
// 0.01 background counts a bin.
TEST(StepAtoms, PutTheRestoredPeakOfAStepAndDecayNearerItsOnset) {
  const ConvolutionModel model(gaussian_irf(13.2, 40), 256);
  const int onset = 100;
  for (double photons : {200.0, 1000.0, 5000.0}) {
    std::vector<double> y(256, 0.0);
    double total = 0;
    for (int i = onset; i < onset + 70; ++i) total += y[i] = std::pow(1 + (i - onset) / 10.0, -3);
    for (double& v : y) v *= photons / total;
    // Measured: spikes 4.7, 4.1 and 3.35 bins late; 4-bin steps 3.5, 3.25 and 2.95.
    const double spikes = mean_abs_peak_error(model, y, onset, 0, 0.01);
    const double steps = mean_abs_peak_error(model, y, onset, 4, 0.01);
    EXPECT_LT(steps, 0.9 * spikes) << photons << " photons: spikes " << spikes << " bins, steps " << steps;
  }
}

// A point return behind the same IRF: the data cannot tell a 4-bin step from a spike there, so
// the steps place it about a bin early (the atom's light lies after its start) and no further:
// the price on points that README item 14 measures on the scene sets.
TEST(StepAtoms, KeepAPointReturnInPlace) {
  const ConvolutionModel model(gaussian_irf(13.2, 40), 256);
  for (double photons : {300.0, 3000.0}) {
    std::vector<double> y(256, 0.0);
    y[120] = photons;
    // Measured: spikes 0.5 and 0.15 bins off, 4-bin steps 1.2 and 1.3.
    const double spikes = mean_abs_peak_error(model, y, 120, 0, 0.01);
    const double steps = mean_abs_peak_error(model, y, 120, 4, 0.01);
    EXPECT_LT(spikes, 1.0) << photons << " photons";
    EXPECT_LT(steps, 2.0) << photons << " photons: spikes " << spikes << " bins, steps " << steps;
  }
}

}  // namespace
}  // namespace nlos
