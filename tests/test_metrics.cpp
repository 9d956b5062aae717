// The paper's metrics against values computed by hand.
#include <cmath>

#include "metrics/metrics.hpp"
#include "metrics/transient_summary.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

TEST(Metrics, PsnrAndEntropyByHand) {
  EXPECT_NEAR(psnr_db({0, 0, 1, 1}, {0, 0, 1, 0.5}), 10 * std::log10(1 / 0.0625), 1e-12);  // 12.04 dB
  EXPECT_NEAR(shannon_entropy_bits({0, 0, 1, 1}), 1.0, 1e-12);
  EXPECT_NEAR(shannon_entropy_bits({0, 0.5, 1, 0.25}), 2.0, 1e-12);
  EXPECT_NEAR(shannon_entropy_bits({0.3, 0.3, 0.3}), 0.0, 1e-12);
}

TEST(Metrics, SsimByHand) {
  // One window over two samples: a = (0, 1), b = (0, 0.5). Means 0.5, 0.25; sample variances
  // 0.5, 0.125; covariance 0.25.
  const double c1 = 1e-4, c2 = 9e-4;
  const double expect = ((2 * 0.5 * 0.25 + c1) * (2 * 0.25 + c2)) / ((0.25 + 0.0625 + c1) * (0.5 + 0.125 + c2));
  EXPECT_NEAR(ssim_1d({0, 1}, {0, 0.5}, 2), expect, 1e-12);
  const std::vector<double> img = {0.1, 0.5, 0.9, 0.3, 0.7, 0.2, 0.4, 0.8, 0.6};
  EXPECT_NEAR(ssim_2d(img, img, 3, 3, 3), 1.0, 1e-12);
  std::vector<double> inv(img);
  for (double& v : inv) v = 1 - v;
  EXPECT_LT(ssim_2d(img, inv, 3, 3, 3), 0);
}

TEST(Metrics, TransientPeakShiftAndFwhmOfAGaussianEcho) {
  const double sigma = 3;
  std::vector<double> truth(200, 0.0), trace(200, 0.0);
  for (int i = 0; i < 200; ++i) {
    truth[i] = std::exp(-0.5 * std::pow((i - 100) / sigma, 2));
    trace[i] = 2 * std::exp(-0.5 * std::pow((i - 104) / sigma, 2));
  }
  const TransientMetrics m = transient_metrics(trace, &truth);
  EXPECT_EQ(m.peak, 104);
  EXPECT_EQ(*m.shift, 4);
  EXPECT_NEAR(m.fwhm, 2.3548 * sigma, 0.1);
  EXPECT_LT(*m.ssim, 1.0);
  EXPECT_NEAR(*transient_metrics(truth, &truth).ssim, 1.0, 1e-12);
}

TEST(Metrics, BackgroundStdAndSnr) {
  // A boxcar echo: the truth is exactly zero outside it. The trace adds a ripple of 0 / 0.02
  // there; normalised by the trace's peak of 2 it is 0 / 0.01, a standard deviation of 0.005.
  std::vector<double> truth(100, 0.0), trace(100, 0.0);
  for (int i = 40; i < 50; ++i) truth[i] = 1, trace[i] = 2;
  for (int i = 0; i < 100; i += 2)
    if (truth[i] == 0) trace[i] += 0.02;
  const TransientMetrics m = transient_metrics(trace, &truth);
  EXPECT_NEAR(m.bg_std, 0.005, 1e-12);
  EXPECT_NEAR(m.snr_db, 20 * std::log10(1 / 0.005), 1e-9);  // 46.0 dB
  EXPECT_DOUBLE_EQ(transient_metrics(truth, &truth).snr_db, 300.0) << "no background at all";
}

TEST(Metrics, ImageMetricsNormaliseFirst) {
  const std::vector<double> truth = {0, 0, 1, 1, 0, 0, 1, 1, 0};
  std::vector<double> scaled(truth);
  for (double& v : scaled) v = 5 + 3 * v;  // same picture after normalisation
  const ImageMetrics m = image_metrics(scaled, &truth, 3, 3);
  EXPECT_NEAR(*m.ssim, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(*m.psnr_db, 300.0);
  EXPECT_NEAR(m.std, std::sqrt(4.0 / 9 * 5.0 / 9), 1e-12);
  EXPECT_NEAR(m.entropy_bits, -(4.0 / 9 * std::log2(4.0 / 9) + 5.0 / 9 * std::log2(5.0 / 9)), 1e-12);
}

TEST(Metrics, MeanOverTheBrightestPixelsByHand) {
  // Four pixels of 8 bins. The truth holds 3, 1, 4 and 2 counts: the two brightest are pixels
  // 2 and 0. Pixel 2's truth peaks at bin 1, its trace at bin 4 (shift 3); pixel 0's truth
  // and trace both peak at bin 5 (shift 0). Every trace is one bin wide at half maximum.
  const std::size_t nt = 8;
  std::vector<float> truth(4 * nt, 0.0f), cube(4 * nt, 0.0f);
  truth[0 * nt + 5] = 3;
  truth[1 * nt + 2] = 1;
  truth[2 * nt + 1] = 4;
  truth[3 * nt + 6] = 2;
  cube[0 * nt + 5] = 1;
  cube[2 * nt + 4] = 7;
  cube[1 * nt + 0] = 100;  // not among the brightest: must not count
  const std::vector<std::size_t> bright = brightest_pixels(truth, nt, 2);
  ASSERT_EQ(bright, (std::vector<std::size_t>{2, 0}));
  const TransientSummary s = summarise_transients(cube, truth, nt, bright, 0, static_cast<int>(nt));
  EXPECT_EQ(s.pixels, 2u);
  EXPECT_DOUBLE_EQ(s.mean_abs_shift, 1.5);
  EXPECT_NEAR(s.mean_fwhm, transient_metrics({0, 0, 0, 0, 0, 1, 0, 0}, nullptr).fwhm, 1e-12);
  // Scored over bins 3..7, pixel 0's truth and trace still peak together.
  const TransientSummary w = summarise_transients(cube, truth, nt, std::vector<std::size_t>{0}, 3, 5);
  EXPECT_DOUBLE_EQ(w.mean_abs_shift, 0.0);
  EXPECT_EQ(brightest_pixels(truth, nt, 10).size(), 4u) << "k beyond the pixel count keeps every pixel";
}

TEST(Metrics, WidthErrorCountsNarrowerAndWiderThanTheTruthAlike) {
  // Pixel 0: the truth is a 5-bin run (FWHM 5), the trace one spike (FWHM 1): 4 bins too
  // narrow. Pixel 1: the truth one spike, the trace a 3-bin run: 2 bins too wide. The mean
  // error is 3 bins, while the mean FWHMs (2 against the truth's 3) differ by only 1.
  const std::size_t nt = 12;
  std::vector<double> truth(2 * nt, 0.0), cube(2 * nt, 0.0);
  for (std::size_t t = 4; t < 9; ++t) truth[0 * nt + t] = 1;
  cube[0 * nt + 6] = 1;
  truth[1 * nt + 6] = 1;
  for (std::size_t t = 5; t < 8; ++t) cube[1 * nt + t] = 1;
  const TransientSummary s = summarise_transients(cube, truth, nt, std::vector<std::size_t>{0, 1}, 0, static_cast<int>(nt));
  EXPECT_NEAR(s.mean_fwhm, 2.0, 1e-12);
  EXPECT_NEAR(s.mean_abs_fwhm_error, 3.0, 1e-12);
}

}  // namespace
}  // namespace nlos
