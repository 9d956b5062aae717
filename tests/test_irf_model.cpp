// IRF preparation: synthetic shapes, area-preserving resampling, trimming, the measured IRF,
// and a bin-width mismatch.
#include <cmath>
#include <numeric>

#include "core/errors.hpp"
#include "deconv/irf_model.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(IrfModel, GaussianHasItsFwhmUnitSumAndOriginAtThePeak) {
  const PreparedIrf irf = prepare_irf(load_irf("gauss:160"), 16e-12);
  EXPECT_NEAR(sum(irf.h), 1.0, 1e-12);
  EXPECT_NEAR(irf.fwhm_bins, 10.0, 0.3);
  EXPECT_EQ(irf.origin, irf.peak);
  EXPECT_GT(irf.dropped_leading, 0) << "the Gaussian's far flank is below 1e-3 of the peak";
  EXPECT_GT(irf.dropped_tail, 0);
}

TEST(IrfModel, ExponentiallyModifiedGaussianPeaksAfterItsOriginWithALongTail) {
  const PreparedIrf emg = prepare_irf(load_irf("emg:100,200"), 16e-12);
  const PreparedIrf g = prepare_irf(load_irf("gauss:100"), 16e-12);
  EXPECT_NEAR(sum(emg.h), 1.0, 1e-12);
  EXPECT_GT(emg.peak, emg.origin);
  EXPECT_GT(emg.length() - emg.origin, 3 * (g.length() - g.origin));
}

TEST(IrfModel, ResamplingPreservesAreaPerBin) {
  // A 32 ps boxcar sampled every 1 ps from t = 0: capture bin j covers [(j - 1/2), (j + 1/2)) x 16 ps.
  Irf box;
  box.source = "boxcar";
  for (int k = 0; k < 32; ++k) {
    box.time_s.push_back((k + 0.5) * 1e-12);
    box.counts.push_back(1.0);
  }
  const PreparedIrf irf = prepare_irf(box, 16e-12);
  ASSERT_EQ(irf.length(), 3);
  EXPECT_EQ(irf.origin, 0);
  EXPECT_NEAR(irf.h[0], 0.25, 1e-12);
  EXPECT_NEAR(irf.h[1], 0.50, 1e-12);
  EXPECT_NEAR(irf.h[2], 0.25, 1e-12);
}

TEST(IrfModel, MeasuredSpadIrfIsReadyForTheCaptures) {
  REQUIRE_SHARED_DATA();
  for (double bin : {4e-12, 16e-12}) {
    const PreparedIrf irf = prepare_irf(load_irf(test::shared_file("spad_jitter_4ps_system.mat")), bin);
    EXPECT_NEAR(sum(irf.h), 1.0, 1e-12);
    EXPECT_EQ(irf.origin, irf.peak) << "the measured histogram peaks at t = 0";
    EXPECT_NEAR(irf.fwhm_bins * bin * 1e12, 36, bin * 1e12) << "FWHM about 36 ps";
    EXPECT_GE(irf.dropped_leading + irf.dropped_tail, 1);
  }
}

TEST(IrfModel, ShapeSplitsTheWidthAtHalfMaximumAboutThePeak) {
  // At the capture's bins, by hand: 0 1 2 3 4 2 0 peaks at sample 4 and crosses half (2) at
  // samples 2 and 5, so it rises over 2 bins and falls over 1.
  Irf triangle;
  triangle.source = "hand-made";
  triangle.counts = {0, 1, 2, 3, 4, 2, 0};
  const IrfShape t = irf_shape(triangle, 16e-12);
  EXPECT_NEAR(t.rise_s, 32e-12, 1e-18);
  EXPECT_NEAR(t.fall_s, 16e-12, 1e-18);
  EXPECT_NEAR(t.fwhm_s, 48e-12, 1e-18);

  const IrfShape g = irf_shape(load_irf("gauss:300"), 16e-12);  // sampled every 1 ps
  EXPECT_NEAR(g.fwhm_s * 1e12, 300, 1);
  EXPECT_NEAR(g.rise_s * 1e12, 150, 1);
  EXPECT_NEAR(g.fall_s * 1e12, 150, 1);

  // A narrow peak with a long tail: as wide as a broad Gaussian, but rising at its core's pace.
  const IrfShape e = irf_shape(load_irf("emg:80,300"), 16e-12);
  EXPECT_GT(e.fwhm_s * 1e12, 250);
  EXPECT_LT(e.rise_s * 1e12, 80);
  EXPECT_GT(e.fall_s, 3 * e.rise_s);
  EXPECT_NEAR(e.rise_s + e.fall_s, e.fwhm_s, 1e-18);
  EXPECT_EQ(prepare_irf(load_irf("emg:80,300"), 16e-12).shape.rise_s, e.rise_s) << "prepare_irf keeps the source's shape";
}

TEST(IrfModel, MeasuredSpadIrfRisesFasterThanItFalls) {
  REQUIRE_SHARED_DATA();
  const IrfShape m = irf_shape(load_irf(test::shared_file("spad_jitter_4ps_system.mat")), 16e-12);
  EXPECT_NEAR(m.fwhm_s * 1e12, 37, 2);
  EXPECT_GT(m.rise_s * 1e12, 10);
  EXPECT_LT(m.rise_s * 1e12, 16);
  EXPECT_GT(m.fall_s, 1.5 * m.rise_s) << "the SPAD's diffusion tail";
  EXPECT_LT(m.fall_s, 2.25 * m.rise_s);
}

TEST(IrfModel, RejectsCoarserIrfThanCaptureAndBadSpecs) {
  Irf coarse;
  coarse.source = "coarse.csv";
  coarse.time_s = {0, 32e-12, 64e-12};
  coarse.counts = {1, 2, 1};
  EXPECT_THROW(prepare_irf(coarse, 16e-12), InputError);
  EXPECT_THROW(load_irf("gauss:-5"), InputError);
  EXPECT_THROW(load_irf("gauss:abc"), InputError);
  EXPECT_THROW(load_irf("emg:100"), InputError);
  // Widths beyond 100 ns are refused before sampling (gauss:1e9 would need 5e9 samples).
  EXPECT_THROW(load_irf("gauss:1e9"), InputError);
  EXPECT_THROW(load_irf("emg:100,2e5"), InputError);
  EXPECT_NO_THROW(load_irf("emg:100,1e5"));
  EXPECT_TRUE(is_synthetic_irf_spec("emg:1,2"));
  EXPECT_FALSE(is_synthetic_irf_spec("irf.csv"));
}

}  // namespace
}  // namespace nlos
