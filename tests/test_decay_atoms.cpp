// SBL's decay atoms (decay_dictionary.hpp, SblSettings::decay_atom_bins): the interleaved
// gram, adjoint and synthesis against the dictionary written out as a matrix, and what the
// atoms are for: the peak of a step-and-decay return behind a broad IRF nearer its onset than
// with spikes alone, while isolated spikes are restored as before.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/errors.hpp"
#include "deconv/decay_dictionary.hpp"
#include "deconv/photon_noise.hpp"
#include "deconv/sbl.hpp"
#include "gaussian_irf.hpp"
#include "restored_peak_error.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

using test::gaussian_irf;

// D written out: column 2i the spike at bin i, 2i + 1 the decay from bin i.
Eigen::MatrixXd dense_dictionary(const DecayDictionary& d, int t) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(t, 2 * t);
  for (int i = 0; i < t; ++i) {
    m(i, 2 * i) = 1;
    for (int k = 0; k < static_cast<int>(d.atom().size()) && i + k < t; ++k) m(i + k, 2 * i + 1) = d.atom()[k];
  }
  return m;
}

TEST(DecayAtoms, GramAdjointAndSynthesisMatchTheDictionaryAsAMatrix) {
  const int t = 40;
  const ConvolutionModel model(gaussian_irf(1.5, 4), t);
  const DecayDictionary dict(t, 2.5, 8);  // 15-tap atoms, K^T K's half-bandwidth 8
  ASSERT_EQ(dict.atom().size(), 15u);
  EXPECT_NEAR(std::accumulate(dict.atom().begin(), dict.atom().end(), 0.0), 1.0, 1e-15) << "a unit of counts";
  const Eigen::MatrixXd d = dense_dictionary(dict, t);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.2, 3.0);
  std::vector<double> w(t);
  for (double& v : w) v = u(rng);
  const Eigen::MatrixXd ktwk = model.weighted_gram(w.data());
  const Eigen::MatrixXd expected = d.transpose() * ktwk * d;
  const Eigen::MatrixXd got = dict.gram(ktwk);
  EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-14 * expected.cwiseAbs().maxCoeff());
  // Nothing beyond the stated band, so SBL's banded posterior may read it as it reads K^T K.
  for (int r = 0; r < 2 * t; ++r)
    for (int c = 0; c < 2 * t; ++c)
      if (std::abs(r - c) > dict.half_bandwidth()) {
        ASSERT_EQ(expected(r, c), 0.0) << r << ", " << c;
      }

  Eigen::VectorXd kt(t), out(2 * t);
  for (int i = 0; i < t; ++i) kt[i] = u(rng) - 1.5;
  dict.adjoint(kt.data(), out.data());
  EXPECT_LT((out - d.transpose() * kt).norm(), 1e-14);

  const std::vector<int> columns = {3, 10, 11, 57, 79};
  const Eigen::VectorXd coefficients = Eigen::Vector<double, 5>(2.0, -1.0, 0.5, 4.0, 1.5);
  std::vector<double> y(t, 0.0);
  dict.synthesise(columns, coefficients, 3.0, y.data());
  Eigen::VectorXd full = Eigen::VectorXd::Zero(2 * t);
  for (std::size_t a = 0; a < columns.size(); ++a) full[columns[a]] = 3.0 * coefficients[static_cast<Eigen::Index>(a)];
  EXPECT_LT((Eigen::Map<Eigen::VectorXd>(y.data(), t) - d * full).norm(), 1e-14);

  EXPECT_THROW(DecayDictionary(t, 0.0, 8), InputError);
}

// A surface's return seen from one wall point: a step at bin 100 falling as (1 + k/10)^-3 over
// 70 bins, behind a 500 ps Gaussian (13.2 bins at 16 ps), with 0.01 background counts a bin.
TEST(DecayAtoms, PutTheRestoredPeakOfAStepAndDecayNearerItsOnset) {
  const PreparedIrf irf = gaussian_irf(13.2, 40);
  const int t = 256, onset = 100;
  const ConvolutionModel model(irf, t);
  for (double photons : {200.0, 1000.0, 5000.0}) {
    std::vector<double> y(t, 0.0);
    double total = 0;
    for (int i = onset; i < onset + 70; ++i) total += y[i] = std::pow(1 + (i - onset) / 10.0, -3);
    for (double& v : y) v *= photons / total;
    auto mean_abs_shift = [&](double decay_bins) {
      SblSettings s;  // the defaults, the residual and the beam included, but spikes
      s.step_atom_bins = 0;
      s.decay_atom_bins = decay_bins;
      return test::mean_abs_restored_peak_error(model, y, onset, s, 0.01);
    };
    // Measured: spikes alone 4.7, 4.1 and 3.35 bins late; with 8-bin decays 2.75, 3.05, 2.25.
    const double spikes = mean_abs_shift(0), decays = mean_abs_shift(8);
    EXPECT_LT(decays, 0.8 * spikes) << photons << " photons: spikes alone " << spikes << " bins, with decays " << decays;
  }
}

// Two point returns behind the same IRF: the decay atoms find nothing to explain, leave the
// active set, and the restoration is the one spikes alone give.
TEST(DecayAtoms, LeaveIsolatedSpikesAsSpikesAloneRestoreThem) {
  const PreparedIrf irf = gaussian_irf(13.2, 40);
  const int t = 256;
  const ConvolutionModel model(irf, t);
  std::vector<double> y(t, 0.0), clean(t);
  y[100] = 2000;
  y[160] = 1500;
  model.forward(y.data(), clean.data());
  SblSettings s;
  s.keep_residual = false;
  s.restoring_beam_bins = 0;
  s.step_atom_bins = 0;
  const SblDeconvolver spikes(model, s);
  s.decay_atom_bins = 8;
  const SblDeconvolver with_decays(model, s);
  std::mt19937_64 rng(3);
  for (int draw = 0; draw < 10; ++draw) {
    std::vector<double> tau(t), alone(t), mixed(t);
    for (int i = 0; i < t; ++i) tau[i] = static_cast<double>(std::poisson_distribution<long>(clean[i])(rng));
    const double variance = photon_noise_variance(tau.data(), t, smoothing_half_width(irf.fwhm_bins), 0.0);
    spikes.run(tau.data(), variance, alone.data());
    const SblStatus st = with_decays.run(tau.data(), variance, mixed.data());
    EXPECT_TRUE(st.converged) << "draw " << draw;
    const int first = static_cast<int>(std::max_element(mixed.begin(), mixed.begin() + 130) - mixed.begin());
    const int second = static_cast<int>(std::max_element(mixed.begin() + 130, mixed.end()) - mixed.begin());
    EXPECT_NEAR(first, 100, 2) << "draw " << draw;
    EXPECT_NEAR(second, 160, 2) << "draw " << draw;
    double diff = 0, norm = 0;
    for (int i = 0; i < t; ++i) {
      diff += (mixed[i] - alone[i]) * (mixed[i] - alone[i]);
      norm += alone[i] * alone[i];
    }
    EXPECT_LT(std::sqrt(diff / norm), 1e-2) << "draw " << draw << ": relative L2 to spikes alone";
  }
}

}  // namespace
}  // namespace nlos
