// Deconvolution: the convolution model, SBL against the closed-form posterior and on spikes
// through the measured IRF under Poisson noise, Richardson-Lucy and Tikhonov on known cases,
// and the restoration of a cube (gating, background, empty pixels).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <utility>

#include "core/errors.hpp"
#include "deconv/banded_posterior.hpp"
#include "deconv/residual_smoothing.hpp"
#include "deconv/restoration.hpp"
#include "deconv/triangular_inverse.hpp"
#include "metrics/metrics.hpp"
#include "sim/capture_simulator.hpp"
#include "dense_tail_case.hpp"
#include "dynamic_range_case.hpp"
#include "starved_threshold.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

PreparedIrf make_irf(std::vector<double> h, int origin) {
  PreparedIrf irf;
  const double s = std::accumulate(h.begin(), h.end(), 0.0);
  for (double& v : h) v /= s;
  irf.h = h;
  irf.origin = origin;
  irf.bin_width_s = 16e-12;
  return irf;
}

Eigen::MatrixXd dense_k(const ConvolutionModel& model) {
  const int t = model.bins();
  Eigen::MatrixXd k(t, t);
  std::vector<double> e(t, 0.0), col(t);
  for (int i = 0; i < t; ++i) {
    e[i] = 1;
    model.forward(e.data(), col.data());
    for (int r = 0; r < t; ++r) k(r, i) = col[r];
    e[i] = 0;
  }
  return k;
}

TEST(ConvolutionModel, GramIsKtKAndAdjointIsTheTranspose) {
  const ConvolutionModel model(make_irf({1, 4, 2, 1}, 1), 12);
  const Eigen::MatrixXd k = dense_k(model);
  EXPECT_LT((model.gram() - k.transpose() * k).cwiseAbs().maxCoeff(), 1e-15);
  std::mt19937 rng(2);
  std::normal_distribution<double> g;
  Eigen::VectorXd z(12), out(12);
  for (int i = 0; i < 12; ++i) z[i] = g(rng);
  model.adjoint(z.data(), out.data());
  EXPECT_LT((out - k.transpose() * z).norm(), 1e-14);
  // A spike at bin i comes back with the IRF's time zero at bin i.
  std::vector<double> y(12, 0.0), tau(12);
  y[5] = 1;
  model.forward(y.data(), tau.data());
  EXPECT_DOUBLE_EQ(tau[5], 4.0 / 8.0);
  EXPECT_DOUBLE_EQ(tau[4], 1.0 / 8.0);
}

TEST(Sbl, PosteriorMatchesTheClosedFormOnATinyProblem) {
  for (int t = 1; t <= 4; ++t) {
    const ConvolutionModel model(make_irf({2, 1}, 0), t);
    const Eigen::MatrixXd k = dense_k(model);
    Eigen::VectorXd tau(t), gamma(t);
    for (int i = 0; i < t; ++i) {
      tau[i] = 1.0 + 0.5 * i;
      gamma[i] = 0.3 + 0.2 * i;
    }
    const double sigma2 = 0.7;
    const Eigen::MatrixXd sigma = (Eigen::MatrixXd(gamma.cwiseInverse().asDiagonal()) + k.transpose() * k / sigma2).inverse();
    const Eigen::VectorXd mu = sigma * k.transpose() * tau / sigma2;
    const SblPosterior p = sbl_posterior(model.gram(), k.transpose() * tau, gamma, sigma2);
    EXPECT_LT((p.mu - mu).cwiseAbs().maxCoeff(), 1e-12) << "T = " << t;
    EXPECT_LT((p.sigma_diag - sigma.diagonal()).cwiseAbs().maxCoeff(), 1e-12) << "T = " << t;
  }
}

// The recursive block inverse SBL takes diag(B^-1) from, at sizes on both sides of its
// direct case (32) and odd splits, against the substitution L X = I.
TEST(Sbl, TriangularInverseMatchesTheSubstitution) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int m : {1, 5, 32, 33, 100, 257}) {
    Eigen::MatrixXd r(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) r(i, j) = u(rng);
    const Eigen::MatrixXd spd = r * r.transpose() + m * Eigen::MatrixXd::Identity(m, m);
    const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(spd).matrixL();
    Eigen::MatrixXd x = l;
    invert_lower_triangular(x);
    Eigen::MatrixXd reference = Eigen::MatrixXd::Identity(m, m);
    l.triangularView<Eigen::Lower>().solveInPlace(reference);
    EXPECT_LT((x - reference).cwiseAbs().maxCoeff(), 1e-13 * reference.cwiseAbs().maxCoeff()) << "m = " << m;
    EXPECT_LT((l * x - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff(), 1e-12) << "m = " << m;
    EXPECT_EQ(x.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().cwiseAbs().maxCoeff(), 0.0) << "m = " << m;
  }
}

// The dense posterior at a size where diag(B^-1) comes from the recursive inverse (T = 150)
// against the textbook Sigma = (Gamma^-1 + K^T K / sigma^2)^-1.
TEST(Sbl, PosteriorMatchesTheClosedFormOnAWideWindow) {
  const int t = 150;
  std::vector<double> h(41);
  for (int i = 0; i < 41; ++i) h[i] = std::exp(-0.5 * std::pow((i - 20) / 6.0, 2));
  const ConvolutionModel model(make_irf(h, 20), t);
  const Eigen::MatrixXd k = dense_k(model);
  Eigen::VectorXd tau(t), gamma(t);
  for (int i = 0; i < t; ++i) {
    tau[i] = 2.0 + std::sin(0.1 * i);
    gamma[i] = 0.2 + 0.15 * (i % 7);
  }
  const double sigma2 = 0.4;
  const Eigen::MatrixXd sigma = (Eigen::MatrixXd(gamma.cwiseInverse().asDiagonal()) + k.transpose() * k / sigma2).inverse();
  const Eigen::VectorXd mu = sigma * k.transpose() * tau / sigma2;
  const SblPosterior p = sbl_posterior(model.gram(), k.transpose() * tau, gamma, sigma2);
  EXPECT_LT((p.mu - mu).cwiseAbs().maxCoeff(), 1e-9 * mu.cwiseAbs().maxCoeff());
  EXPECT_LT((p.sigma_diag - sigma.diagonal()).cwiseAbs().maxCoeff(), 1e-9 * sigma.diagonal().cwiseAbs().maxCoeff());
}

// The banded path (Cholesky, substitutions and Takahashi's band of B^-1 on the active set)
// against the dense one on the same active sets: runs and gaps, a narrow and a wide IRF, and
// a 41-bin one whose band rows are long enough for the vectorised dots' full packets and
// remainders alike.
TEST(Sbl, BandedPosteriorAgreesWithTheDenseOne) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.05, 3.0);
  for (int irf_bins : {4, 15, 41}) {
    std::vector<double> h(irf_bins);
    for (int i = 0; i < irf_bins; ++i) h[i] = std::exp(-0.5 * std::pow((i - irf_bins / 3.0) / (irf_bins / 5.0 + 0.5), 2));
    const int t = irf_bins > 20 ? 400 : 120, p = irf_bins - 1;
    const ConvolutionModel model(make_irf(h, irf_bins / 3), t);
    std::vector<int> active;
    for (int i = 0; i < t; ++i)
      if (i % 11 < 6 || i % 37 == 0) active.push_back(i);  // runs, gaps and loners
    const int m = static_cast<int>(active.size());
    Eigen::VectorXd kt(m), gamma(m);
    Eigen::MatrixXd gram_a(m, m);
    for (int a = 0; a < m; ++a) {
      kt[a] = u(rng) - 1.0;
      gamma[a] = u(rng);
      for (int b = 0; b < m; ++b) gram_a(a, b) = model.gram()(active[a], active[b]);
    }
    const int q = active_bandwidth(active, p);
    EXPECT_LT(2 * (q + 1), m) << "the case must take the banded path";
    Eigen::VectorXd mu, sdiag;
    ASSERT_TRUE(banded_posterior(model.gram(), p, active, q, kt, gamma, 0.3, mu, sdiag));
    const SblPosterior dense = sbl_posterior(gram_a, kt, gamma, 0.3);
    EXPECT_LT((mu - dense.mu).cwiseAbs().maxCoeff(), 1e-10 * dense.mu.cwiseAbs().maxCoeff()) << irf_bins;
    EXPECT_LT((sdiag - dense.sigma_diag).cwiseAbs().maxCoeff(), 1e-10 * dense.sigma_diag.cwiseAbs().maxCoeff()) << irf_bins;
    EXPECT_NEAR(banded_quadratic(model.gram(), p, active, mu), mu.dot(gram_a * mu), 1e-10 * mu.squaredNorm());
    // Any stored band at least q wide gives the same posterior: the whole matrix as one band
    // (q = m - 1) runs every row through the dots at every length from 0 to m - 1.
    Eigen::VectorXd mu_full, sdiag_full;
    ASSERT_TRUE(banded_posterior(model.gram(), p, active, m - 1, kt, gamma, 0.3, mu_full, sdiag_full));
    EXPECT_LT((mu_full - dense.mu).cwiseAbs().maxCoeff(), 1e-10 * dense.mu.cwiseAbs().maxCoeff()) << irf_bins;
    EXPECT_LT((sdiag_full - dense.sigma_diag).cwiseAbs().maxCoeff(), 1e-10 * dense.sigma_diag.cwiseAbs().maxCoeff())
        << irf_bins;
  }
  // One active bin: B is 1 x 1, 1 + gamma K^T K / sigma^2.
  {
    const ConvolutionModel model(make_irf({1, 2, 1}, 1), 10);
    Eigen::VectorXd mu, sdiag;
    const Eigen::VectorXd kt = Eigen::VectorXd::Constant(1, 0.8), gamma = Eigen::VectorXd::Constant(1, 2.0);
    ASSERT_TRUE(banded_posterior(model.gram(), 2, {4}, 0, kt, gamma, 0.5, mu, sdiag));
    const double b = 1 + 2.0 * model.gram()(4, 4) / 0.5;
    EXPECT_NEAR(mu[0], 2.0 * 0.8 / 0.5 / b, 1e-14);
    EXPECT_NEAR(sdiag[0], 2.0 / b, 1e-14);
  }
  EXPECT_EQ(active_bandwidth({0, 1, 2, 10, 11, 30}, 2), 2);
  EXPECT_EQ(active_bandwidth({0, 5, 10}, 4), 0);
}

TEST(Sbl, BandedPosteriorSolvesSeveralTransientsWithOneFactor) {
  const ConvolutionModel model(make_irf({1, 3, 4, 2, 1}, 2), 60);
  std::vector<int> active;
  for (int i = 0; i < 60; ++i)
    if (i % 9 < 3) active.push_back(i);
  const int m = static_cast<int>(active.size()), q = active_bandwidth(active, 4);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  Eigen::MatrixXd kt(m, 3);
  Eigen::VectorXd gamma(m);
  for (int a = 0; a < m; ++a) {
    gamma[a] = u(rng);
    for (int c = 0; c < 3; ++c) kt(a, c) = u(rng) - 1.0;
  }
  Eigen::MatrixXd mu;
  Eigen::VectorXd sdiag;
  ASSERT_TRUE(banded_posterior(model.gram(), 4, active, q, kt, gamma, 0.5, mu, sdiag));
  for (int c = 0; c < 3; ++c) {
    Eigen::VectorXd one, one_sdiag;
    ASSERT_TRUE(banded_posterior(model.gram(), 4, active, q, Eigen::VectorXd(kt.col(c)), gamma, 0.5, one, one_sdiag));
    EXPECT_LT((mu.col(c) - one).cwiseAbs().maxCoeff(), 1e-14 * one.cwiseAbs().maxCoeff()) << c;
    EXPECT_LT((sdiag - one_sdiag).cwiseAbs().maxCoeff(), 1e-15) << c;
  }
}

// A shared profile of transients identical to the pixel's own carries no new evidence: the
// mean of their mu^2 is the pixel's, and SBL must return the lone pixel's solution.
TEST(Sbl, SharedProfileOfIdenticalTransientsIsTheLonePixelsSolution) {
  const PreparedIrf irf = make_irf({1, 3, 6, 4, 2, 1}, 2);
  const int t = 90;
  const ConvolutionModel model(irf, t);
  std::vector<double> y(t, 0.0), tau(t), lone(t), shared_out(t);
  y[30] = 40;
  y[31] = 25;
  y[60] = 30;
  model.forward(y.data(), tau.data());
  std::mt19937_64 rng(4);
  for (double& v : tau) v = static_cast<double>(std::poisson_distribution<long>(v + 0.05)(rng)) - 0.05;
  const SblDeconvolver sbl(model, SblSettings{});
  const SblStatus a = sbl.run(tau.data(), 2.0, lone.data());
  SharedProfile copies;
  for (int l = 0; l < 4; ++l) {
    copies.transients.push_back(tau.data());
    copies.weights.push_back(1.0);
  }
  const SblStatus b = sbl.run(tau.data(), 2.0, shared_out.data(), copies);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.active_bins, b.active_bins);
  for (int i = 0; i < t; ++i) EXPECT_NEAR(shared_out[i], lone[i], 1e-9 * 40) << i;
}

// Behind a broad IRF a dim return is smeared over tens of bins and one pixel's photons place
// it poorly. Its 4 neighbours see the same return with their own Poisson draws; learning the
// profile from all five must put the pixel's restored peak nearer the truth. With spikes (the
// paper's atoms) by at least a fifth; with the default step atoms, which place a point about a
// bin early whatever its photons (test_step_atoms: KeepAPointReturnInPlace), by less.
TEST(Sbl, NeighboursPlaceADimReturnBehindABroadIrf) {
  std::vector<double> h(81);
  for (int i = 0; i < 81; ++i) h[i] = std::exp(-0.5 * std::pow((i - 40) / 13.2, 2));  // 500 ps FWHM at 16 ps
  const PreparedIrf irf = make_irf(h, 40);
  const int t = 256, at = 120;
  const ConvolutionModel model(irf, t);
  std::vector<double> y(t, 0.0), clean(t);
  y[at] = 60;  // photons in the return
  model.forward(y.data(), clean.data());
  const double bg = 0.01;
  // Measured: spikes 1.575 bins alone, 1.0 shared; steps 1.5 and 1.2.
  for (const auto& [step_bins, most] : {std::pair{0.0, 0.8}, {SblSettings{}.step_atom_bins, 0.9}}) {
    std::mt19937_64 rng(21);
    auto draw = [&] {
      std::vector<double> tau(t);
      for (int i = 0; i < t; ++i) tau[i] = static_cast<double>(std::poisson_distribution<long>(clean[i] + bg)(rng)) - bg;
      return tau;
    };
    SblSettings s;
    s.step_atom_bins = step_bins;
    const SblDeconvolver sbl(model, s);
    double error_alone = 0, error_shared = 0;
    const int trials = 40;
    for (int trial = 0; trial < trials; ++trial) {
      const std::vector<double> own = draw();
      std::vector<std::vector<double>> others;
      for (int l = 0; l < 4; ++l) others.push_back(draw());
      SharedProfile profile;
      for (const auto& o : others) {
        profile.transients.push_back(o.data());
        profile.weights.push_back(1.0);
      }
      const double variance = photon_noise_variance(own.data(), t, smoothing_half_width(irf.fwhm_bins), bg);
      std::vector<double> alone(t), shared(t);
      sbl.run(own.data(), variance, alone.data());
      sbl.run(own.data(), variance, shared.data(), profile);
      error_alone += std::abs(std::max_element(alone.begin(), alone.end()) - alone.begin() - at);
      error_shared += std::abs(std::max_element(shared.begin(), shared.end()) - shared.begin() - at);
    }
    EXPECT_LT(error_shared, most * error_alone) << "step atoms of " << step_bins << " bins: mean |peak - truth| in bins: alone "
                                                << error_alone / trials << ", shared " << error_shared / trials;
  }
}

// A far or tilted surface returns a weak, long run of light. Behind a broad IRF the sparse
// prior, coupled over +-1 bin, gathers such a run into a few tall spikes about an IRF width
// apart; coupled over +-2 (the default) it keeps more of the run as a run. Measured on the
// posterior mean alone (no residual, no beam): the run's restored light lies closer to the
// truth (relative L2 after smoothing both over 4 bins, the scale LCT resolves), averaged
// over Poisson draws.
TEST(Sbl, WiderCouplingKeepsAWeakLongRunAsARun) {
  std::vector<double> h(81);
  for (int i = 0; i < 81; ++i) h[i] = std::exp(-0.5 * std::pow((i - 40) / 13.2, 2));  // 500 ps FWHM at 16 ps
  const PreparedIrf irf = make_irf(h, 40);
  const int t = 256;
  const ConvolutionModel model(irf, t);
  std::vector<double> y(t, 0.0), clean(t);
  for (int i = 90; i < 190; ++i) y[i] = 0.4;  // 40 photons over 100 bins
  model.forward(y.data(), clean.data());
  auto smoothed = [&](const std::vector<double>& v) {
    std::vector<double> out(t, 0.0);
    for (int i = 0; i < t; ++i)
      for (int d = -4; d <= 4; ++d)
        if (i + d >= 0 && i + d < t) out[i] += v[i + d] * std::exp(-0.5 * d * d / 16.0);
    return out;
  };
  const std::vector<double> truth = smoothed(y);
  auto error_at = [&](int range) {
    SblSettings s;
    // One noise variance for the window, to isolate the coupling: per-bin (Poisson) noise,
    // the default, already keeps more of the run at +-1 (0.89 of the error of one variance,
    // measured), and there +-2 gains less (0.86).
    s.noise = NoiseModel::Fixed;
    s.coupling_range = range;
    s.keep_residual = false;
    s.restoring_beam_bins = 0;
    const SblDeconvolver sbl(model, s);
    std::mt19937_64 rng(5);
    double error = 0;
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> tau(t), out(t);
      for (int i = 0; i < t; ++i) tau[i] = static_cast<double>(std::poisson_distribution<long>(clean[i])(rng));
      sbl.run(tau.data(), photon_noise_variance(tau.data(), t, smoothing_half_width(irf.fwhm_bins), 0.0), out.data());
      const std::vector<double> got = smoothed(out);
      double num = 0, den = 0;
      for (int i = 0; i < t; ++i) {
        num += (got[i] - truth[i]) * (got[i] - truth[i]);
        den += truth[i] * truth[i];
      }
      error += std::sqrt(num / den) / 20;
    }
    return error;
  };
  const double one = error_at(1), two = error_at(2);
  EXPECT_LT(two, 0.9 * one) << "relative L2 over the run: +-1 " << one << ", +-2 " << two;
}

TEST(ResidualSmoothing, LeavesAnExplainedWindowAloneAndSmoothsWhatIsNot) {
  const PreparedIrf irf = make_irf({1, 4, 6, 4, 1}, 2);
  const int t = 40;
  const ConvolutionModel model(irf, t);
  std::vector<double> y(t, 0.0), tau(t);
  y[10] = 5;
  y[25] = 2;
  model.forward(y.data(), tau.data());
  std::vector<double> out = y;
  render_restored_window(model, tau.data(), {}, residual_smoothing_taps(2.0), true, out.data());
  for (int i = 0; i < t; ++i) EXPECT_NEAR(out[i], y[i], 1e-12) << "bin " << i;
  // Nothing explained: the output is tau smoothed by the Gaussian, renormalised at the edges.
  std::vector<double> impulse(t, 0.0), smoothed(t, 0.0);
  impulse[20] = 1;
  impulse[0] = 1;
  render_restored_window(model, impulse.data(), {}, residual_smoothing_taps(2.0), true, smoothed.data());
  const std::vector<double> taps = residual_smoothing_taps(2.0);
  ASSERT_EQ(taps.size(), 13u);  // +-3 sigma
  double all = 0, edge = 0;
  for (double g : taps) all += g;
  for (int d = 0; d <= 6; ++d) edge += taps[6 + d];
  EXPECT_NEAR(smoothed[20], 1.0 / all, 1e-12);
  EXPECT_NEAR(smoothed[23], std::exp(-0.5 * 9 / 4.0) / all, 1e-12);
  EXPECT_NEAR(smoothed[0], 1.0 / edge, 1e-12);
  EXPECT_EQ(smoothed[13], 0.0);
  // A negative residual is clipped unless negative values are kept.
  std::vector<double> negative(t, 0.0), kept(t, 0.0), clipped(t, 0.0);
  negative[20] = -1;
  render_restored_window(model, negative.data(), {}, residual_smoothing_taps(2.0), false, kept.data());
  render_restored_window(model, negative.data(), {}, residual_smoothing_taps(2.0), true, clipped.data());
  EXPECT_NEAR(kept[20], -1.0 / all, 1e-12);
  EXPECT_EQ(clipped[20], 0.0);
  EXPECT_EQ(residual_smoothing_bins(2.47), 2.0);
  EXPECT_NEAR(residual_smoothing_bins(31.25), 31.25 / 2.3548200450309493, 1e-12);
}

// The restoring beam: the posterior mean convolved with a Gaussian of the beam's width (taps
// by hand, renormalised at the window's edges), never wider than the IRF's standard
// deviation, the residual added on top as before.
TEST(ResidualSmoothing, RestoringBeamRendersThePosteriorMeanAtItsWidth) {
  EXPECT_EQ(restoring_beam_bins(1.0, 2.47), 1.0);
  EXPECT_NEAR(restoring_beam_bins(1.0, 1.2), 1.2 / 2.3548200450309493, 1e-12) << "an IRF narrower than the beam caps it";
  EXPECT_EQ(restoring_beam_bins(0.0, 31.0), 0.0);
  EXPECT_TRUE(residual_smoothing_taps(0.0).empty());
  const PreparedIrf irf = make_irf({1, 4, 6, 4, 1}, 2);
  const int t = 40;
  const ConvolutionModel model(irf, t);
  std::vector<double> mu(t, 0.0), tau(t);
  mu[10] = 5;
  mu[0] = 2;
  model.forward(mu.data(), tau.data());
  tau[30] += 1.0;  // one count the posterior mean does not explain
  std::vector<double> out = mu;
  const std::vector<double> beam = residual_smoothing_taps(1.0), residual = residual_smoothing_taps(2.0);
  ASSERT_EQ(beam.size(), 7u);  // +-3 sigma
  render_restored_window(model, tau.data(), beam, residual, true, out.data());
  double all = 0, edge = 0, all_residual = 0;
  for (double g : beam) all += g;
  for (int d = 0; d <= 3; ++d) edge += beam[3 + d];
  for (double g : residual) all_residual += g;
  EXPECT_NEAR(out[10], 5 / all, 1e-12);
  EXPECT_NEAR(out[11], 5 * std::exp(-0.5) / all, 1e-12);
  EXPECT_NEAR(out[13], 5 * std::exp(-4.5) / all, 1e-12);
  EXPECT_EQ(out[14], 0.0);
  EXPECT_NEAR(out[0], 2 / edge, 1e-12);
  EXPECT_NEAR(out[30], 1 / all_residual, 1e-12) << "the residual is added as without a beam";
  EXPECT_NEAR(out[33], std::exp(-0.5 * 9 / 4.0) / all_residual, 1e-12);
  double interior = 0;
  for (int i = 7; i <= 13; ++i) interior += out[i];
  EXPECT_NEAR(interior, 5.0, 1e-12) << "the beam keeps a return's counts";
  // Through SBL: a window with no detectable echo is rendered from mu = 0, so it is its
  // counts smoothed by the residual's Gaussian; without the residual, its counts clipped at 0.
  SblSettings with, without;
  without.keep_residual = false;
  std::vector<double> counts(t, 0.0), smoothed(t), kept(t);
  counts[20] = 1;
  counts[21] = -0.5;
  SblDeconvolver(model, with).restore_empty(counts.data(), smoothed.data());
  SblDeconvolver(model, without).restore_empty(counts.data(), kept.data());
  EXPECT_NEAR(smoothed[20], (1 - 0.5 * std::exp(-0.5 / 4.0)) / all_residual, 1e-12);
  EXPECT_NEAR(smoothed[18], (std::exp(-0.5 * 4 / 4.0) - 0.5 * std::exp(-0.5 * 9 / 4.0)) / all_residual, 1e-12);
  EXPECT_EQ(smoothed[24], 0.0) << "more negative than positive counts around it: clipped";
  EXPECT_EQ(kept[20], 1.0);
  EXPECT_EQ(kept[21], 0.0);
  EXPECT_EQ(kept[24], 0.0);
}

// A surface's dense tail behind the measured IRF at 16 ps: a strong return, then 120 bins of
// a fraction of a count each, ~20 photons in all with Poisson noise. The posterior mean keeps
// the return and loses most of the tail; the residual added back restores the tail's light
// and leaves the return within a bin of where the posterior mean put it.
TEST(Sbl, ResidualAddedBackKeepsTheLightOfADenseTail) {
  REQUIRE_SHARED_DATA();
  const test::DenseTailCase c = test::dense_tail_case();
  const int t = c.bins, at = c.at;
  const PreparedIrf& irf = c.irf;
  const ConvolutionModel& model = c.model;
  const std::vector<double>& y = c.truth;
  const std::vector<double>& clean = c.clean;
  const double bg = 0.01;
  std::mt19937_64 rng(5);
  SblSettings with, without;
  without.keep_residual = false;
  const SblDeconvolver sbl_with(model, with), sbl_without(model, without);
  double tail_with = 0, tail_without = 0, tail_truth = 0;
  const int trials = 20;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<double> tau(t), a(t), b(t);
    for (int i = 0; i < t; ++i) tau[i] = static_cast<double>(std::poisson_distribution<long>(clean[i] + bg)(rng)) - bg;
    const double variance = photon_noise_variance(tau.data(), t, smoothing_half_width(irf.fwhm_bins), bg);
    sbl_with.run(tau.data(), variance, a.data(), {}, bg);
    sbl_without.run(tau.data(), variance, b.data(), {}, bg);
    const auto peak_with = std::max_element(a.begin(), a.end()) - a.begin();
    const auto peak_without = std::max_element(b.begin(), b.end()) - b.begin();
    EXPECT_LE(std::abs(peak_with - peak_without), 1) << "trial " << trial << ": the residual moved the return from "
                                                     << peak_without << " to " << peak_with << " (" << b[peak_without] << ", " << a[peak_with] << ")";
    for (int i = at + 10; i < at + 124; ++i) {
      tail_with += a[i];
      tail_without += b[i];
      tail_truth += y[i];
    }
  }
  EXPECT_LT(tail_without, 0.5 * tail_truth) << "the posterior mean alone must lose the tail, or the test shows nothing";
  EXPECT_GT(tail_with, 0.8 * tail_truth);
  EXPECT_LT(tail_with, 1.3 * tail_truth);
}

// Spikes through the measured IRF at its native 4 ps bins, Poisson noise, low background.
struct SpikeCase {
  std::vector<int> positions;
  double coupling;
};

void PrintTo(const SpikeCase& c, std::ostream* os) {
  *os << "spikes at";
  for (int p : c.positions) *os << " " << p;
  *os << ", coupling " << c.coupling;
}

class SblSpikes : public ::testing::TestWithParam<SpikeCase> {};

TEST_P(SblSpikes, RecoversPositionsWithinOneBin) {
  REQUIRE_SHARED_DATA();
  const SpikeCase& c = GetParam();
  const PreparedIrf irf = prepare_irf(load_irf(test::shared_file("spad_jitter_4ps_system.mat")), 4e-12);
  const int t = 256;
  const ConvolutionModel model(irf, t);
  std::mt19937_64 rng(11);
  int failures = 0;
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> y(t, 0.0), clean(t), tau(t), out(t);
    for (int p : c.positions) y[p] = 2000;
    model.forward(y.data(), clean.data());
    const double bg = 0.5;
    double sum_c = 0, sum_c2 = 0;
    for (int i = 0; i < t; ++i) {
      std::poisson_distribution<long> draw(clean[i] + bg);
      const double counts = static_cast<double>(draw(rng));
      tau[i] = counts - bg;
      sum_c += counts;
      sum_c2 += counts * counts;
    }
    SblSettings s;
    s.coupling = c.coupling;
    const SblDeconvolver sbl(model, s);
    sbl.run(tau.data(), sum_c2 / sum_c, out.data());
    // Returns found: runs of restored energy (bins above 1 % of the maximum, gaps of up to 2
    // bins allowed; a sparse solution may share one return among adjacent bins) holding at
    // least 5 % of the total; a return's position is its run's centroid.
    const double top = *std::max_element(out.begin(), out.end());
    const double total = std::accumulate(out.begin(), out.end(), 0.0);
    std::vector<int> peaks;
    for (int i = 0; i < t;) {
      if (out[i] <= 0.01 * top) { ++i; continue; }
      double mass = 0, moment = 0;
      int j = i, last = i;
      while (j < t && j - last <= 3) {
        if (out[j] > 0.01 * top) { mass += out[j]; moment += j * out[j]; last = j; }
        ++j;
      }
      if (mass >= 0.05 * total) peaks.push_back(static_cast<int>(std::lround(moment / mass)));
      i = last + 1;
    }
    bool ok = peaks.size() == c.positions.size();
    for (std::size_t k = 0; ok && k < peaks.size(); ++k) ok = std::abs(peaks[k] - c.positions[k]) <= 1;
    if (!ok) {
      ++failures;
      std::string found;
      for (int p : peaks) found += " " + std::to_string(p);
      ADD_FAILURE() << "trial " << trial << ": peaks at" << found;
    }
  }
  EXPECT_EQ(failures, 0);
}

// Isolated spikes and pairs 4 FWHM (36 bins) and 2 FWHM (18 bins) apart, with the default
// coupled prior and with independent bins (the paper's model).
INSTANTIATE_TEST_SUITE_P(MeasuredIrf, SblSpikes,
                         ::testing::Values(SpikeCase{{80}, 8.0}, SpikeCase{{80}, 0.0}, SpikeCase{{60, 160}, 8.0},
                                           SpikeCase{{100, 136}, 8.0}, SpikeCase{{100, 136}, 0.0},
                                           SpikeCase{{100, 118}, 0.0}));

// Numerical stress: SBL over the whole range of counts a capture can hold, returns of 3 to
// 1e9 counts (a fraction of a photon per bin behind the broad IRF, and far beyond what a
// TCSPC bin holds), with every update and noise model, behind the measured IRF and a 500 ps
// one, over a background of a thousandth of a return per bin. Noise-free, both returns come
// back at their bins with their light: every pixel finite, non-negative, none falling back,
// the restored flux within 0.95-1.10 of the truth's (measured: 1.000-1.044). Under Poisson
// noise from 1e5 counts up (where a return's position is not at the mercy of its photons)
// the same (measured: 1.004-1.046).
TEST(Sbl, StaysFiniteAndPlacesReturnsAcrossNineDecadesOfCounts) {
  constexpr int kCentre = 4;  // the middle pixel of the 3 x 3 scan: all four neighbours present
  for (const test::DynamicRangeIrf& ic : test::dynamic_range_irfs())
    for (SblUpdate update : {SblUpdate::Mm, SblUpdate::MacKay, SblUpdate::Em})
      for (NoiseModel noise : {NoiseModel::Poisson, NoiseModel::Fixed, NoiseModel::Learned}) {
        for (auto [amplitude, seed] : {std::pair{3.0, 0u}, {1e3, 0u}, {1e6, 0u}, {1e9, 0u}, {1e5, 7u}, {1e9, 7u}}) {
          const std::string label = test::dynamic_range_label(ic, update, noise, amplitude, seed);
          const test::DynamicRangeCase c = test::dynamic_range_case(ic, amplitude, seed);
          const RestorationSettings rs = test::dynamic_range_settings(update, noise, {136, 256});
          const RestorationResult r = restore_cube(c.cube, 0, ic.irf, rs);
          EXPECT_EQ(r.fallback, 0) << label;
          EXPECT_EQ(r.empty, 0) << label;
          const int t = test::DynamicRangeCase::kBins, first = test::DynamicRangeCase::kFirst;
          const float* out = r.cube.counts.data() + kCentre * t;
          double flux = 0;
          bool finite = true, non_negative = true;
          for (int i = 0; i < t; ++i) {
            finite = finite && std::isfinite(out[i]);
            non_negative = non_negative && out[i] >= 0;
            flux += out[i];
          }
          ASSERT_TRUE(finite) << label;
          EXPECT_TRUE(non_negative) << label;
          const int split = (first + c.second) / 2;
          const int peak1 = static_cast<int>(std::max_element(out, out + split) - out);
          const int peak2 = static_cast<int>(std::max_element(out + split, out + t) - out);
          EXPECT_LE(std::abs(peak1 - first), 1) << label;
          EXPECT_LE(std::abs(peak2 - c.second), 1) << label;
          const double ratio = flux / (2 * amplitude);
          EXPECT_GE(ratio, 0.95) << label;
          EXPECT_LE(ratio, 1.10) << label;
        }
      }
}

TEST(RichardsonLucy, SharpensABlurredSpikeAndKeepsTheFlux) {
  const PreparedIrf irf = prepare_irf(load_irf("gauss:80"), 16e-12);  // 5 bins FWHM
  const int t = 64;
  const ConvolutionModel model(irf, t);
  std::vector<double> y(t, 0.0), tau(t), out(t);
  y[30] = 100;
  model.forward(y.data(), tau.data());
  RichardsonLucySettings s;
  s.iterations = 500;
  richardson_lucy(model, tau.data(), 0.0, s, out.data());
  const int peak = static_cast<int>(std::max_element(out.begin(), out.end()) - out.begin());
  EXPECT_EQ(peak, 30);
  EXPECT_GT(out[30], 0.5 * 100) << "most of the flux is back in the spike";
  EXPECT_NEAR(std::accumulate(out.begin(), out.end(), 0.0), 100, 1.0);
  for (double v : out) EXPECT_GE(v, 0);
}

TEST(Tikhonov, InvertsAWellConditionedBlurAndRegularisesWithLambda) {
  const ConvolutionModel model(make_irf({0.6, 0.3, 0.1}, 0), 40);
  std::vector<double> y(40, 0.0), tau(40), out(40);
  y[10] = 5;
  y[11] = 2;
  y[25] = 3;
  model.forward(y.data(), tau.data());
  TikhonovSettings s;
  s.lambda = 1e-10;
  tikhonov(model, tau.data(), s, false, out.data());
  for (int i = 0; i < 35; ++i) EXPECT_NEAR(out[i], y[i], 1e-6) << i;  // away from the window's end
  s.lambda = 10;
  tikhonov(model, tau.data(), s, false, out.data());
  EXPECT_LT(out[10], 0.5 * y[10]) << "a large lambda shrinks the estimate";
}

TEST(Restoration, PhotonNoiseVarianceIsTheExpectedCountWhereThePhotonsAre) {
  // One photon in a quiet window, smoothed over 5 bins: it stands for 1/5 count a bin.
  const double single[9] = {0, 0, 0, 0, 1, 0, 0, 0, 0};
  EXPECT_NEAR(photon_noise_variance(single, 9, 2, 0.01), 0.2, 1e-12);
  EXPECT_NEAR(photon_noise_variance(single, 9, 0, 0.01), 1.0, 1e-12);  // no smoothing: sum c^2 / sum c
  // Counts {2, 4} next to each other, half width 1 (means over 3 bins, 2 at the edge):
  // c = [0, 2, 4]: lambda(1) = 6/3 = 2, lambda(2) = 6/2 = 3 -> (2*2 + 4*3) / 6 = 16/6.
  const double pair[3] = {0, 2, 4};
  EXPECT_NEAR(photon_noise_variance(pair, 3, 1, 0.0), 16.0 / 6.0, 1e-12);
  // Never below the background's own variance; 1 for a window without counts.
  EXPECT_NEAR(photon_noise_variance(single, 9, 4, 0.5), 0.5, 1e-12);
  const double none[4] = {0, 0, 0, 0};
  EXPECT_EQ(photon_noise_variance(none, 4, 1, 0.0), 1.0);
}

TEST(Restoration, GatesMeasuresBackgroundAndSkipsEmptyPixels) {
  const PreparedIrf irf = prepare_irf(load_irf("gauss:64"), 16e-12);
  // A row of three scan points: an echo, then background only twice. The middle one has the
  // echo in its SBL neighbourhood (|dx| + |dy| <= 1), the last one does not.
  TransientCube cube(3, 1, 400, 16e-12, 0.5);
  std::mt19937_64 rng(5);
  std::vector<double> y(400, 0.0), clean(400);
  y[250] = 3000;
  const ConvolutionModel full(irf, 400);
  full.forward(y.data(), clean.data());
  for (int t = 0; t < 400; ++t) {
    std::poisson_distribution<long> with_echo(clean[t] + 2.0), background(2.0);
    cube.at(0, 0, t) = static_cast<float>(with_echo(rng));
    cube.at(1, 0, t) = static_cast<float>(background(rng));
    cube.at(2, 0, t) = static_cast<float>(background(rng));
  }
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  const RestorationResult r = restore_cube(cube, 0, irf, s);
  EXPECT_EQ(r.window_chosen_by, "echo window");
  ASSERT_EQ(r.windows.size(), 1u) << "one echo: one window";
  EXPECT_LE(r.windows[0].start, 240);
  EXPECT_GE(r.windows[0].start + r.windows[0].length, 260);
  EXPECT_NE(r.pixels[0].state, PixelState::Empty);
  EXPECT_FALSE(r.pixels[0].echo_from_neighbourhood);
  EXPECT_NE(r.pixels[1].state, PixelState::Empty) << "empty alone, but its neighbourhood holds the echo";
  EXPECT_TRUE(r.pixels[1].echo_from_neighbourhood);
  EXPECT_EQ(r.pixels[2].state, PixelState::Empty);
  EXPECT_NEAR(r.pixels[0].background, 2.0, 0.5);
  EXPECT_EQ(r.empty, 1);
  EXPECT_EQ(r.echo_from_neighbourhood, 1);
  // Every pixel alone (the paper's model), and Richardson-Lucy, which has no neighbourhood:
  // both background pixels are empty.
  RestorationSettings alone = s;
  alone.sbl.neighbourhood = 0;
  const RestorationResult by_pixel = restore_cube(cube, 0, irf, alone);
  EXPECT_EQ(by_pixel.pixels[1].state, PixelState::Empty);
  EXPECT_EQ(by_pixel.empty, 2);
  EXPECT_EQ(by_pixel.echo_from_neighbourhood, 0);
  // Outside the window the restored cube is zero; the echo is back at bin 250.
  EXPECT_EQ(r.cube.at(0, 0, r.windows[0].start - 1), 0.0f);
  int peak = 0;
  for (int t = 0; t < 400; ++t)
    if (r.cube.at(0, 0, t) > r.cube.at(0, 0, peak)) peak = t;
  EXPECT_NEAR(peak, 250, 1);
  // The empty pixel's window is its background-free counts smoothed by the residual's
  // Gaussian (SBL's restoration from mu = 0); Richardson-Lucy leaves it as gated counts.
  const TemporalWindow& w = r.windows[0];
  const std::vector<double> g = residual_smoothing_taps(residual_smoothing_bins(irf.fwhm_bins));
  const int half = static_cast<int>(g.size() / 2);
  const double bg = r.pixels[2].background;
  double worst = 0;
  for (int i = 0; i < w.length; ++i) {
    double sum = 0, weight = 0;
    for (int j = std::max(0, i - half); j <= std::min(w.length - 1, i + half); ++j) {
      sum += g[j - i + half] * (cube.at(2, 0, w.start + j) - bg);
      weight += g[j - i + half];
    }
    worst = std::max(worst, std::abs(r.cube.at(2, 0, w.start + i) - std::max(0.0, sum / weight)));
  }
  EXPECT_LT(worst, 1e-4);
  RestorationSettings rl;
  rl.method = DeconvMethod::RichardsonLucy;
  const RestorationResult by_rl = restore_cube(cube, 0, irf, rl);
  EXPECT_EQ(by_rl.empty, 2);
  for (int i = 0; i < w.length; ++i)
    ASSERT_NEAR(by_rl.cube.at(2, 0, w.start + i), std::max(0.0, cube.at(2, 0, w.start + i) - bg), 1e-4) << i;
  // An explicit window is used as given and checked.
  s.windows = {TemporalWindow{100, 200}};
  EXPECT_EQ(restore_cube(cube, 0, irf, s).windows[0].start, 100);
  s.windows = {TemporalWindow{300, 200}};
  EXPECT_THROW(restore_cube(cube, 0, irf, s), InputError);
  s.windows = {TemporalWindow{100, 100}, TemporalWindow{150, 50}};
  EXPECT_THROW(restore_cube(cube, 0, irf, s), InputError) << "overlapping windows";
}

// Two surfaces far apart in depth (bins 300 and 1300 of 1600) with a quiet gap between them:
// each gets a window of its own, both echoes come back at their bins, the gap stays zero,
// and pixels that see one surface only are restored in that surface's window.
TEST(Restoration, SplitsEchoGroupsSeparatedByAQuietGapIntoWindows) {
  const PreparedIrf irf = prepare_irf(load_irf("gauss:64"), 16e-12);
  constexpr int kBins = 1600;
  TransientCube cube(5, 1, kBins, 16e-12, 0.5);
  std::mt19937_64 rng(9);
  const ConvolutionModel full(irf, kBins);
  auto fill = [&](int x, std::vector<std::pair<int, double>> spikes) {
    std::vector<double> y(kBins, 0.0), clean(kBins);
    for (auto [t, a] : spikes) y[t] = a;
    full.forward(y.data(), clean.data());
    for (int t = 0; t < kBins; ++t) {
      std::poisson_distribution<long> counts(clean[t] + 1.0);
      cube.at(x, 0, t) = static_cast<float>(counts(rng));
    }
  };
  fill(0, {{300, 3000}, {1300, 1000}});
  fill(1, {{300, 3000}});
  fill(2, {{1300, 1000}});
  fill(3, {});
  fill(4, {});
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  const RestorationResult r = restore_cube(cube, 0, irf, s);
  EXPECT_EQ(r.window_chosen_by, "echo groups");
  ASSERT_EQ(r.windows.size(), 2u);
  EXPECT_LT(r.windows[0].start, 300);
  EXPECT_GT(r.windows[0].start + r.windows[0].length, 300);
  EXPECT_LT(r.windows[1].start, 1300);
  EXPECT_GT(r.windows[1].start + r.windows[1].length, 1300);
  const int gap_begin = r.windows[0].start + r.windows[0].length, gap_end = r.windows[1].start;
  EXPECT_GT(gap_end - gap_begin, 500) << "the empty bins between the surfaces are not deconvolved";
  auto peak_in = [&](int x, const TemporalWindow& w) {
    int best = w.start;
    for (int t = w.start; t < w.start + w.length; ++t)
      if (r.cube.at(x, 0, t) > r.cube.at(x, 0, best)) best = t;
    return best;
  };
  EXPECT_NEAR(peak_in(0, r.windows[0]), 300, 1);
  EXPECT_NEAR(peak_in(0, r.windows[1]), 1300, 1);
  EXPECT_NEAR(peak_in(1, r.windows[0]), 300, 1);
  EXPECT_NEAR(peak_in(2, r.windows[1]), 1300, 1);
  for (int t = gap_begin; t < gap_end; ++t) ASSERT_EQ(r.cube.at(0, 0, t), 0.0f) << t;
  EXPECT_NE(r.pixels[1].state, PixelState::Empty);
  EXPECT_NE(r.pixels[2].state, PixelState::Empty);
  EXPECT_TRUE(r.pixels[3].echo_from_neighbourhood) << "the far echo is in its neighbourhood";
  EXPECT_EQ(r.pixels[4].state, PixelState::Empty);
  EXPECT_NEAR(r.pixels[0].background, 1.0, 0.3);
}

// SBL's bin counts chosen on 16 ps captures (the coupling range, the restoring beam) follow
// the capture's bin width: the same +-32 ps and 16 ps at 4, 8 and 32 ps; values a user gives
// count the capture's own bins.
TEST(SblSettings, BinCountsChosenAt16psFollowTheBinWidth) {
  const SblSettings d;
  ASSERT_EQ(d.coupling_range, 2);
  ASSERT_EQ(d.restoring_beam_bins, 1.0);
  const struct {
    double bin_ps;
    int range;
    double beam;
  } cases[] = {{16, 2, 1.0}, {8, 4, 2.0}, {4, 8, 4.0}, {32, 1, 0.5}, {64, 1, 0.25}, {12, 3, 16.0 / 12}};
  for (const auto& c : cases) {
    const SblSettings r = sbl_settings_for_bin_width(d, c.bin_ps * 1e-12);
    EXPECT_EQ(r.coupling_range, c.range) << c.bin_ps << " ps";
    EXPECT_DOUBLE_EQ(r.restoring_beam_bins, c.beam) << c.bin_ps << " ps";
    const SblSettings again = sbl_settings_for_bin_width(r, 1e-12);  // resolved once: left alone
    EXPECT_EQ(again.coupling_range, c.range);
    EXPECT_DOUBLE_EQ(again.restoring_beam_bins, c.beam);
  }
  SblSettings user = d;
  user.coupling_range = 3;
  user.coupling_range_in_16ps_bins = false;
  const SblSettings kept = sbl_settings_for_bin_width(user, 8e-12);
  EXPECT_EQ(kept.coupling_range, 3) << "the user's bins";
  EXPECT_DOUBLE_EQ(kept.restoring_beam_bins, 2.0) << "the default beam still follows the bin width";
  EXPECT_THROW(sbl_settings_for_bin_width(d, 0.0), InputError);
}

// restore_cube applies it: on an 8 ps capture the defaults restore exactly as +-4 bins and a
// 2-bin beam asked for in that capture's bins, and differently from +-2 and 1 bin.
TEST(SblSettings, RestoreCubeRescalesTheDefaultsToTheCapture) {
  SimulationSettings sim = paper_letter_settings();
  sim.scan.n = 8;
  sim.scan.nt = 512;
  sim.scan.bin_width_s = 8e-12;
  sim.irf = "gauss:200";
  const SimulatedCapture capture = simulate_capture(parse_scene("letter:L,depth=0.4,size=0.4"), sim);
  auto restore = [&](const SblSettings& sbl) {
    RestorationSettings s;
    s.method = DeconvMethod::Sbl;
    s.sbl = sbl;
    return restore_cube(capture.noisy, 0, capture.irf, s).cube.counts;
  };
  SblSettings in_capture_bins;
  in_capture_bins.coupling_range = 4;
  in_capture_bins.restoring_beam_bins = 2;
  in_capture_bins.coupling_range_in_16ps_bins = in_capture_bins.restoring_beam_in_16ps_bins = false;
  SblSettings unscaled = in_capture_bins;
  unscaled.coupling_range = 2;
  unscaled.restoring_beam_bins = 1;
  const std::vector<float> defaults = restore(SblSettings{});
  EXPECT_EQ(defaults, restore(in_capture_bins));
  EXPECT_NE(defaults, restore(unscaled));
}

// SBL's photon-starved windows (SblSettings::starved_photons). A letter of few photons behind a
// broad IRF, with the threshold at the median of the restored pixels' neighbourhood counts:
// some windows are starved and some not; each starved pixel is restored exactly as the wider
// neighbourhood with the halved coupling restores it everywhere, every other pixel exactly as
// the rule off restores it, and the empty test is unchanged by the rule. With the threshold
// 0, nothing is starved.
TEST(Restoration, PhotonStarvedWindowsLearnOnAWiderNeighbourhood) {
  SimulationSettings sim = paper_letter_settings();
  sim.scan.n = 12;
  sim.scan.nt = 384;
  sim.irf = "gauss:400";
  sim.photons = 2e4;
  const SimulatedCapture capture = simulate_capture(parse_scene("letter:T,depth=0.5,size=0.45"), sim);
  RestorationSettings rule_off;
  rule_off.method = DeconvMethod::Sbl;
  rule_off.sbl.starved_photons = 0;  // every window restored alike
  const RestorationResult alike = restore_cube(capture.noisy, 0, capture.irf, rule_off);

  const SblSettings wide = sbl_settings_for_starved_windows(sbl_settings_for_bin_width(rule_off.sbl, sim.scan.bin_width_s));
  ASSERT_EQ(wide.neighbourhood, 2);
  ASSERT_EQ(wide.coupling_range, 1) << "+-2 bins at 16 ps, halved";
  RestorationSettings widened = rule_off;
  widened.sbl = wide;
  const RestorationResult everywhere = restore_cube(capture.noisy, 0, capture.irf, widened);

  const TransientCube& c = capture.noisy;
  ASSERT_GT(static_cast<int>(c.pixel_count()) - alike.empty, 20);
  RestorationSettings adaptive = rule_off;
  adaptive.sbl.starved_photons = test::median_profile_photons(c, alike);
  const RestorationResult mixed = restore_cube(capture.noisy, 0, capture.irf, adaptive);

  EXPECT_GT(mixed.starved, 0);
  EXPECT_LT(mixed.starved, static_cast<int>(c.pixel_count()) - mixed.empty) << "the bright pixels are not starved";
  EXPECT_EQ(mixed.empty, alike.empty) << "the empty test is the default's";
  EXPECT_EQ(alike.starved, 0);
  int differ = 0;
  for (std::size_t p = 0; p < c.pixel_count(); ++p) {
    const RestorationResult& like = mixed.pixels[p].starved ? everywhere : alike;
    for (int t = 0; t < c.nt; ++t) {
      const std::size_t i = p * c.nt + t;
      ASSERT_EQ(mixed.cube.counts[i], like.cube.counts[i]) << "pixel " << p << " bin " << t;
      differ += everywhere.cube.counts[i] != alike.cube.counts[i] ? 1 : 0;
    }
  }
  EXPECT_GT(differ, 1000) << "the wider neighbourhood restores differently, so the comparison can fail";
}

}  // namespace
}  // namespace nlos
