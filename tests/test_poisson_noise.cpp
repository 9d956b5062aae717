// SBL's per-bin photon noise (NoiseModel::Poisson, deconv/photon_noise.hpp): the variances
// against hand-computed values, K^T W K against the dense product, its reduction to the one
// window variance, and what it is for: a faint far return beside a bright near one, without
// losing a photon-starved return behind the measured IRF.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "deconv/irf_model.hpp"
#include "deconv/photon_noise.hpp"
#include "deconv/sbl.hpp"
#include "dense_tail_case.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

PreparedIrf normalised_irf(std::vector<double> h, int origin, double fwhm_bins) {
  PreparedIrf irf;
  const double s = std::accumulate(h.begin(), h.end(), 0.0);
  for (double& v : h) v /= s;
  irf.h = h;
  irf.origin = origin;
  irf.bin_width_s = 16e-12;
  irf.fwhm_bins = fwhm_bins;
  return irf;
}

// 500 ps FWHM at 16 ps bins, the paper's laser.
PreparedIrf broad_irf() {
  std::vector<double> h(81);
  for (int i = 0; i < 81; ++i) h[i] = std::exp(-0.5 * std::pow((i - 40) / 13.2, 2));
  return normalised_irf(h, 40, 2.3548 * 13.2);
}

std::vector<double> poisson_sample(const std::vector<double>& clean, double bg, std::mt19937_64& rng) {
  std::vector<double> tau(clean.size());
  for (std::size_t i = 0; i < clean.size(); ++i)
    tau[i] = static_cast<double>(std::poisson_distribution<long>(clean[i] + bg)(rng)) - bg;
  return tau;
}

TEST(PhotonNoise, BinVarianceIsTheLocalMeanCountFloored) {
  // tau = counts - background 0.5; half width 1: means over 3 bins, 2 at the edges.
  const double tau[5] = {-0.5, 3.5, 5.5, -0.5, -0.5};  // counts 0, 4, 6, 0, 0
  double v[5];
  photon_bin_variance(tau, 5, 1, 0.5, 2.0, 0.3, v);  // floor max(0.5, 0.6) = 0.6
  EXPECT_NEAR(v[0], 4.0 / 2, 1e-12);
  EXPECT_NEAR(v[1], 10.0 / 3, 1e-12);
  EXPECT_NEAR(v[2], 10.0 / 3, 1e-12);
  EXPECT_NEAR(v[3], 6.0 / 3, 1e-12);
  EXPECT_NEAR(v[4], 0.6, 1e-12) << "no counts around it: the floor, 0.3 of the window's variance";
  photon_bin_variance(tau, 5, 1, 0.5, 2.0, 0.1, v);
  EXPECT_NEAR(v[4], 0.5, 1e-12) << "never below the background's own variance";
  const double quiet[5] = {0, 0, 0, 0, 0};
  photon_bin_variance(quiet, 5, 1, 0.0, 1.0, 0.03, v);
  EXPECT_NEAR(v[2], 1.0 / 3, 1e-12) << "never below one photon in the 3 bins averaged";
  // The average spans at least kMinVarianceHalfWidth bins each side, behind a narrow IRF too.
  EXPECT_EQ(variance_half_width(2.5), kMinVarianceHalfWidth);
  EXPECT_EQ(variance_half_width(31.0), 15);
}

TEST(PhotonNoise, WeightedGramIsKTransposeWK) {
  const int t = 12;
  const ConvolutionModel model(normalised_irf({1, 4, 2, 1}, 1, 2.0), t);
  Eigen::MatrixXd k(t, t);
  for (int i = 0; i < t; ++i) {
    std::vector<double> e(t, 0.0), col(t);
    e[i] = 1;
    model.forward(e.data(), col.data());
    for (int r = 0; r < t; ++r) k(r, i) = col[r];
  }
  Eigen::VectorXd w(t);
  for (int i = 0; i < t; ++i) w[i] = 0.5 + 0.3 * i;
  EXPECT_LT((model.weighted_gram(w.data()) - k.transpose() * w.asDiagonal() * k).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(t);
  EXPECT_LT((model.weighted_gram(ones.data()) - model.gram()).cwiseAbs().maxCoeff(), 1e-15);
}

// Where every bin's variance is the floor, F times the window's sigma^2, the weights are all
// 1 / F: the fixed model with F sigma^2, to rounding.
TEST(PhotonNoise, EveryBinAtItsFloorIsTheFixedModelAtThatVariance) {
  const PreparedIrf irf = broad_irf();
  const int t = 200;
  const ConvolutionModel model(irf, t);
  std::vector<double> y(t, 0.0), clean(t);
  y[60] = 300;
  y[120] = 100;
  model.forward(y.data(), clean.data());
  std::mt19937_64 rng(3);
  const std::vector<double> tau = poisson_sample(clean, 0.0, rng);
  const double variance = photon_noise_variance(tau.data(), t, smoothing_half_width(irf.fwhm_bins), 0.0);
  // Just above the largest bin's own variance, so that every bin is floored.
  std::vector<double> own(t);
  photon_bin_variance(tau.data(), t, variance_half_width(irf.fwhm_bins), 0.0, variance, 0.0, own.data());
  const double floor = 1.01 * *std::max_element(own.begin(), own.end()) / variance;
  ASSERT_GT(floor, 1.0);
  SblSettings poisson, fixed;
  poisson.noise = NoiseModel::Poisson;
  poisson.bin_variance_floor = floor;
  fixed.noise = NoiseModel::Fixed;
  std::vector<double> a(t), b(t);
  const SblStatus sa = SblDeconvolver(model, poisson).run(tau.data(), variance, a.data());
  const SblStatus sb = SblDeconvolver(model, fixed).run(tau.data(), floor * variance, b.data());
  EXPECT_EQ(sa.iterations, sb.iterations);
  EXPECT_EQ(sa.active_bins, sb.active_bins);
  double diff = 0, norm = 0;
  for (int i = 0; i < t; ++i) {
    diff = std::max(diff, std::abs(a[i] - b[i]));
    norm = std::max(norm, std::abs(b[i]));
  }
  EXPECT_GT(norm, 10.0) << "the fixed model must restore the returns, or the comparison shows nothing";
  EXPECT_LT(diff, 1e-9 * norm);
}

// A bright near return (360 photons) and a far surface's faint run (30 photons over 60 bins)
// in one window behind the broad IRF. One variance, set by the near return, counts the far
// photons as noise and the sparse posterior mean keeps about a quarter of them (mean error
// of the far light 22.4 photons of 30 over 40 trials); per-bin variances err by 5.6, the near
// return unchanged (both within 2 % of its 360).
TEST(PhotonNoise, RestoresAFaintFarReturnBesideABrightNearOne) {
  const PreparedIrf irf = broad_irf();
  const int t = 256;
  const ConvolutionModel model(irf, t);
  std::vector<double> y(t, 0.0), clean(t);
  for (int i = 50; i < 56; ++i) y[i] = 60;
  for (int i = 150; i < 210; ++i) y[i] = 0.5;
  model.forward(y.data(), clean.data());
  const double bg = 0.01;
  auto restore = [&](NoiseModel noise, double& far_error, double& near_light) {
    SblSettings s;
    s.noise = noise;
    s.keep_residual = false;  // the posterior mean alone: what the sparse prior keeps
    s.restoring_beam_bins = 0;
    const SblDeconvolver sbl(model, s);
    std::mt19937_64 rng(5);
    far_error = near_light = 0;
    const int trials = 40;
    for (int trial = 0; trial < trials; ++trial) {
      const std::vector<double> tau = poisson_sample(clean, bg, rng);
      std::vector<double> out(t);
      sbl.run(tau.data(), photon_noise_variance(tau.data(), t, smoothing_half_width(irf.fwhm_bins), bg), out.data(),
              {}, bg);
      const double far = std::accumulate(out.begin() + 130, out.begin() + 230, 0.0);
      far_error += std::abs(far - 30.0) / trials;
      near_light += std::accumulate(out.begin() + 40, out.begin() + 66, 0.0) / trials;
    }
  };
  double fixed_error, fixed_near, poisson_error, poisson_near;
  restore(NoiseModel::Fixed, fixed_error, fixed_near);
  restore(NoiseModel::Poisson, poisson_error, poisson_near);
  EXPECT_LT(poisson_error, 0.6 * fixed_error) << "far light's mean error: per bin " << poisson_error << ", one variance "
                                              << fixed_error;
  EXPECT_NEAR(fixed_near, 360.0, 0.02 * 360);
  EXPECT_NEAR(poisson_near, 360.0, 0.02 * 360);
}

// The risk of weighing bins by their own counts: where few photons fall in the average, a bin
// that happens to hold fewer weighs more, and the fit is pulled below the return. Behind the
// measured IRF at 16 ps (a 2.5-bin FWHM) an 8-photon return, over 200 trials: no return may
// be lost and the light kept at the return must not fall below the fixed model's. With the
// average over the IRF's half-width alone (1 bin) it kept 4.2 photons against the fixed
// model's 6.3; over kMinVarianceHalfWidth (4) bins, 6.6.
TEST(PhotonNoise, KeepsAPhotonStarvedReturnBehindTheMeasuredIrf) {
  REQUIRE_SHARED_DATA();
  const test::DenseTailCase c = test::dense_tail_case();
  const int t = c.bins, at = c.at;
  const PreparedIrf& irf = c.irf;
  const ConvolutionModel& model = c.model;
  const std::vector<double>& clean = c.clean;
  const double bg = 0.01;
  auto light_at_return = [&](NoiseModel noise, int& lost) {
    SblSettings s;
    s.noise = noise;
    s.keep_residual = false;
    const SblDeconvolver sbl(model, s);
    std::mt19937_64 rng(5);
    double light = 0;
    lost = 0;
    const int trials = 200;
    for (int trial = 0; trial < trials; ++trial) {
      const std::vector<double> tau = poisson_sample(clean, bg, rng);
      std::vector<double> out(t);
      sbl.run(tau.data(), photon_noise_variance(tau.data(), t, smoothing_half_width(irf.fwhm_bins), bg), out.data(),
              {}, bg);
      if (*std::max_element(out.begin(), out.end()) <= 0) ++lost;
      light += std::accumulate(out.begin() + at - 3, out.begin() + at + 4, 0.0) / trials;
    }
    return light;
  };
  int lost_fixed = 0, lost_poisson = 0;
  const double fixed = light_at_return(NoiseModel::Fixed, lost_fixed);
  const double poisson = light_at_return(NoiseModel::Poisson, lost_poisson);
  EXPECT_EQ(lost_poisson, 0);
  EXPECT_GE(poisson, fixed) << "light kept within 3 bins of the 8-photon return";
}

}  // namespace
}  // namespace nlos
