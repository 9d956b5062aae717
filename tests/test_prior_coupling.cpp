// The coupled prior's averages (prior_coupling.hpp): the arithmetic one of the prior
// variances, the default, the harmonic one (precisions averaged, the pattern-coupled prior's
// EM update) and the two weighted by each bin's certainty — against hand-computed values and
// a dense C, then what the harmonic one is for: on a tilted surface behind a broad IRF the
// restored peaks lie nearer the truth's, and unlike a prior reaching further later than
// earlier most of its pixels settle within the iteration cap.
#include <Eigen/Dense>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "deconv/prior_coupling.hpp"
#include "deconv/restoration.hpp"
#include "metrics/transient_summary.hpp"
#include "sim/capture_simulator.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

std::vector<double> coupled(const std::vector<double>& fresh, const CouplingShape& c, CouplingAverage average,
                            const std::vector<double>& certainty = {}, double certainty_power = 1) {
  std::vector<double> work(fresh.size()), gamma(fresh.size(), -7.0);
  couple_prior(fresh.data(), static_cast<int>(fresh.size()), c, average, work.data(), gamma.data(),
               certainty.empty() ? nullptr : certainty.data(), certainty_power);
  return gamma;
}

// A run of three equal variances a, one bin shared each way with weight 1 (every row / 3):
// the arithmetic mean spreads it a bin each way; the harmonic mean keeps its three bins,
// alpha = 1 / (C^T fresh) = (3/a) [., 1, 1/2, 1/3, 1/2, 1, .] and gamma = 1 / (C alpha).
TEST(PriorCoupling, HandComputedRunOfThree) {
  const double a = 6.0;
  const std::vector<double> fresh = {0, 0, a, a, a, 0, 0};
  const CouplingShape c{1.0, 1, 1, 1};
  const std::vector<double> arithmetic = coupled(fresh, c, CouplingAverage::Variances);
  const std::vector<double> expected_arithmetic = {0, a / 3, 2 * a / 3, a, 2 * a / 3, a / 3, 0};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(arithmetic[i], expected_arithmetic[i], 1e-12) << i;
  const std::vector<double> harmonic = coupled(fresh, c, CouplingAverage::Precisions);
  const std::vector<double> expected_harmonic = {0, 0, 6 * a / 11, 3 * a / 4, 6 * a / 11, 0, 0};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(harmonic[i], expected_harmonic[i], 1e-12) << i;
}

// Weighted by certainty, each bin takes the harmonic mean in proportion to its certainty over
// the window's largest and the arithmetic mean for the rest: the run of three above with
// certainties 0.8, 0.4 and 0.2 (weights 1, 1/2, 1/4; the bins beside it, pruned, weigh 0).
TEST(PriorCoupling, CertaintyWeighsTheTwoMeansBinByBin) {
  const double a = 6.0;
  const std::vector<double> fresh = {0, 0, a, a, a, 0, 0};
  const CouplingShape c{1.0, 1, 1, 1};
  const std::vector<double> g = coupled(fresh, c, CouplingAverage::Certainty, {0, 0, 0.8, 0.4, 0.2, 0, 0});
  const std::vector<double> expected = {0, a / 3, 6 * a / 11, 0.5 * 3 * a / 4 + 0.5 * a, 0.25 * 6 * a / 11 + 0.75 * 2 * a / 3,
                                        a / 3, 0};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(g[i], expected[i], 1e-12) << i;
  // Equally certain everywhere it is the harmonic mean; certain nowhere, the arithmetic one.
  const std::vector<double> harmonic = coupled(fresh, c, CouplingAverage::Precisions);
  const std::vector<double> arithmetic = coupled(fresh, c, CouplingAverage::Variances);
  const std::vector<double> all = coupled(fresh, c, CouplingAverage::Certainty, std::vector<double>(7, 0.3));
  const std::vector<double> none = coupled(fresh, c, CouplingAverage::Certainty, std::vector<double>(7, 0.0));
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(all[i], harmonic[i], 1e-12) << i;
    EXPECT_NEAR(none[i], arithmetic[i], 1e-12) << i;
  }
  EXPECT_THROW(coupled(fresh, c, CouplingAverage::Certainty), std::logic_error);
}

// SblSettings::certainty_power sharpens the weight: squared, the run above weighs its bins 1,
// 1/4 and 1/16 on the harmonic mean, so the least certain bin is nearly the arithmetic mean.
TEST(PriorCoupling, ACertaintyPowerSharpensTheWeight) {
  const double a = 6.0;
  const std::vector<double> fresh = {0, 0, a, a, a, 0, 0};
  const std::vector<double> certainty = {0, 0, 0.8, 0.4, 0.2, 0, 0};
  const CouplingShape c{1.0, 1, 1, 1};
  const std::vector<double> g = coupled(fresh, c, CouplingAverage::Certainty, certainty, 2.0);
  const std::vector<double> expected = {0, a / 3, 6 * a / 11, 0.25 * 3 * a / 4 + 0.75 * a,
                                        6 * a / 11 / 16 + 15.0 / 16 * 2 * a / 3, a / 3, 0};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(g[i], expected[i], 1e-12) << i;
  // A power of 1 is item 13's weight, and a large one leaves the harmonic mean to the most
  // certain bin alone.
  const std::vector<double> plain = coupled(fresh, c, CouplingAverage::Certainty, certainty);
  const std::vector<double> one = coupled(fresh, c, CouplingAverage::Certainty, certainty, 1.0);
  const std::vector<double> sharp = coupled(fresh, c, CouplingAverage::Certainty, certainty, 16.0);
  const std::vector<double> arithmetic = coupled(fresh, c, CouplingAverage::Variances);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(one[i], plain[i]) << i;
  EXPECT_NEAR(sharp[2], 6 * a / 11, 1e-12);
  EXPECT_NEAR(sharp[3], arithmetic[3], 1e-4 * a);
  EXPECT_NEAR(sharp[4], arithmetic[4], 1e-4 * a);
}

// Equal variances everywhere stay as they are under the harmonic mean two coupling ranges
// from the window's ends (C^T, then C). Nearer them, where neighbours are missing, a row's
// weights sum to less than 1: the arithmetic mean falls there and the harmonic one rises
// (its precisions are summed with the same missing weights), as the hand count gives at
// the first bin: (1 + 16) / 33 of the variance, and 2.5 x 33 / (33/17 + 8 (33/25 + 33/33)).
TEST(PriorCoupling, EqualVariancesStayAwayFromTheEnds) {
  const std::vector<double> fresh(13, 2.5);
  const std::vector<double> g = coupled(fresh, CouplingShape{8.0, 2, 2, 1}, CouplingAverage::Precisions);
  for (int i = 4; i < 9; ++i) EXPECT_NEAR(g[i], 2.5, 1e-12) << i;
  const double first_harmonic = 2.5 * 33 / (33.0 / 17 + 8 * (33.0 / 25 + 1));
  EXPECT_NEAR(g[0], first_harmonic, 1e-12);
  EXPECT_NEAR(g[12], first_harmonic, 1e-12);
  const std::vector<double> a = coupled(fresh, CouplingShape{8.0, 2, 2, 1}, CouplingAverage::Variances);
  EXPECT_NEAR(a[0], 2.5 * 17 / 33, 1e-12);
}

// Against 1 / (C (1 / (C^T fresh))) with C written out densely, 2 bins earlier and 1 later,
// on random variances with gaps (a bin is 0 wherever any bin it shares with has no support).
TEST(PriorCoupling, HarmonicMeanMatchesADenseCouplingMatrix) {
  const int n = 40, earlier = 2, later = 1;
  const double beta = 8.0, norm = 1 + (earlier + later) * beta;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    C(i, i) = 1 / norm;
    for (int d = 1; d <= earlier; ++d) if (i - d >= 0) C(i, i - d) = beta / norm;
    for (int d = 1; d <= later; ++d) if (i + d < n) C(i, i + d) = beta / norm;
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> fresh(n);
  for (int i = 0; i < n; ++i) fresh[i] = (i > 12 && i < 18) ? 0.0 : u(rng) < 0.25 ? 0.0 : u(rng) * 3;
  const Eigen::VectorXd f = Eigen::Map<Eigen::VectorXd>(fresh.data(), n);
  const Eigen::VectorXd w = C.transpose() * f;
  const std::vector<double> g = coupled(fresh, CouplingShape{beta, earlier, later, 1}, CouplingAverage::Precisions);
  int zeros = 0, positive = 0;
  for (int i = 0; i < n; ++i) {
    bool supported = true;
    double precision = 0;
    for (int j = 0; j < n; ++j)
      if (C(i, j) > 0) {
        supported = supported && w[j] > 0;
        if (w[j] > 0) precision += C(i, j) / w[j];
      }
    if (!supported) {
      EXPECT_EQ(g[i], 0.0) << i;
      ++zeros;
    } else {
      EXPECT_NEAR(g[i], 1 / precision, 1e-12 / precision) << i;
      ++positive;
    }
  }
  EXPECT_GT(zeros, 3);
  EXPECT_GT(positive, 10);
  const std::vector<double> a = coupled(fresh, CouplingShape{beta, earlier, later, 1}, CouplingAverage::Variances);
  const Eigen::VectorXd expected = C * f;
  for (int i = 0; i < n; ++i) EXPECT_NEAR(a[i], expected[i], 1e-12) << i;
}

// With decay atoms (stride 2) a spike is coupled to spikes only: the odd columns never
// reach the even ones.
TEST(PriorCoupling, AStrideCouplesColumnsOfOneKind) {
  std::vector<double> fresh(24, 0.0);
  for (int i = 1; i < 24; i += 2) fresh[i] = 1.0;  // decays only
  std::vector<double> certainty(24, 0.0);
  for (int i = 1; i < 24; i += 2) certainty[i] = 0.1 * (i % 5);
  for (CouplingAverage average : {CouplingAverage::Variances, CouplingAverage::Precisions, CouplingAverage::Certainty}) {
    const std::vector<double> g = coupled(fresh, CouplingShape{8.0, 2, 2, 2}, average, certainty);
    for (int i = 0; i < 24; i += 2) EXPECT_EQ(g[i], 0.0) << coupling_average_name(average) << " " << i;
    // two coupling ranges (of 2 columns a bin) from the ends
    for (int i = 9; i < 16; i += 2) EXPECT_NEAR(g[i], 1.0, 1e-12) << coupling_average_name(average) << " " << i;
  }
}

TEST(PriorCoupling, NamesParseBackAndAnUnknownOneIsRefused) {
  for (CouplingAverage a : {CouplingAverage::Variances, CouplingAverage::Precisions, CouplingAverage::Certainty})
    EXPECT_EQ(parse_coupling_average(coupling_average_name(a)), a);
  EXPECT_THROW(parse_coupling_average("geometric"), InputError);
}

struct TiltedRestoration {
  double mean_abs_shift = 0;
  std::size_t at_cap = 0;
};

TiltedRestoration restore_tilted_k(CouplingAverage average) {
  SimulationSettings s = paper_letter_settings();
  s.scan.n = 32;
  s.irf = "gauss:500";
  s.photons = 2e5;
  s.seed = 1;
  s.scan.surface_step = SurfaceStep::ScanQuarter;  // as measured below
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:K,depth=0.6,size=0.5,tilt_x=25"), s);
  RestorationSettings rs;
  rs.method = DeconvMethod::Sbl;
  rs.sbl.coupling_average = average;
  const RestorationResult r = restore_cube(sim.noisy, 0, sim.irf, rs);
  const std::size_t nt = static_cast<std::size_t>(sim.noisy.nt);
  const auto pixels = brightest_pixels(sim.impulse.counts, nt, 64);
  TiltedRestoration out;
  out.mean_abs_shift = summarise_transients(r.cube.counts, sim.impulse.counts, nt, pixels, 0, sim.noisy.nt).mean_abs_shift;
  out.at_cap = static_cast<std::size_t>(r.not_converged);
  return out;
}

// The tilted K behind gauss:500 (the scene evaluation's first draw): the arithmetic mean
// gathers the plateau after the onset into lumps taller than it (mean |shift| 8.50 bins, RL
// 6.55); the harmonic mean keeps the run's extent and its onset (6.02 measured), and most
// pixels still settle before the iteration cap (846 of 1024 converged; with 2 bins earlier
// and 1 later 608 stopped at the cap). Weighted by certainty it lies between the two (7.86
// measured: behind a 31-bin IRF few bins are well determined) and settles like the default.
// Measured on the K sampled at a quarter of the scan step, the simulator before the step
// followed the bins; sampled as the bins ask the three are 9.77, 8.59 and 9.47 bins, 233 of the
// pixels at the cap with the precisions.
TEST(PriorCoupling, PrecisionsPutATiltedSurfacesPeaksNearerTheTruthAndSettle) {
  const TiltedRestoration variances = restore_tilted_k(CouplingAverage::Variances);
  const TiltedRestoration precisions = restore_tilted_k(CouplingAverage::Precisions);
  const TiltedRestoration certainty = restore_tilted_k(CouplingAverage::Certainty);
  std::printf("tilted K: mean |shift| %.2f bins averaging variances, %.2f precisions, %.2f by certainty; at the cap %zu, %zu "
              "and %zu of 1024\n",
              variances.mean_abs_shift, precisions.mean_abs_shift, certainty.mean_abs_shift, variances.at_cap,
              precisions.at_cap, certainty.at_cap);
  EXPECT_LT(precisions.mean_abs_shift, 0.8 * variances.mean_abs_shift);
  EXPECT_LT(precisions.at_cap, 1024u / 4);
  EXPECT_LT(certainty.mean_abs_shift, variances.mean_abs_shift - 0.3);
  EXPECT_GT(certainty.mean_abs_shift, precisions.mean_abs_shift + 0.3);
  EXPECT_LT(certainty.at_cap, 1024u / 20);
}

}  // namespace
}  // namespace nlos
