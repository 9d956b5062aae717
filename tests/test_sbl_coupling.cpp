// SBL's coupled prior reaching a different number of bins later than earlier
// (SblSettings::coupling_range_later): what it is for — on tilted surfaces behind a broad IRF
// the restored peaks fall nearer the truth's than with a prior reaching as far both ways —
// and what it must keep: isolated returns where they are, the symmetric prior when both sides
// are equal, the bin counts rescaled with the capture's bin width, and no one-sided prior.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "deconv/restoration.hpp"
#include "metrics/transient_summary.hpp"
#include "sim/capture_simulator.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

SimulatedCapture tilted_capture(const std::string& scene, std::uint64_t seed, int scan = 32) {
  SimulationSettings s = paper_letter_settings();
  s.scan.n = scan;
  s.irf = "gauss:500";
  s.photons = 2e5;
  s.seed = seed;
  // At a quarter of the scan step, where the figures below were measured (see the next test).
  s.scan.surface_step = SurfaceStep::ScanQuarter;
  return simulate_capture(parse_scene(scene), s);
}

// Mean |peak shift| of SBL's restoration against the truth over the 64 pixels whose truth
// holds the most light, with the prior reaching `earlier` bins before a bin and `later` after.
double mean_abs_shift(const SimulatedCapture& sim, int earlier, int later) {
  RestorationSettings rs;
  rs.method = DeconvMethod::Sbl;
  rs.sbl.coupling_range = earlier;
  rs.sbl.coupling_range_later = later;
  rs.sbl.coupling_range_in_16ps_bins = false;
  const RestorationResult r = restore_cube(sim.noisy, 0, sim.irf, rs);
  const std::size_t nt = static_cast<std::size_t>(sim.noisy.nt);
  const auto pixels = brightest_pixels(sim.impulse.counts, nt, 64);
  return summarise_transients(r.cube.counts, sim.impulse.counts, nt, pixels, 0, sim.noisy.nt).mean_abs_shift;
}

// The light of a tilted surface keeps arriving after its nearest point's: behind the 31-bin
// IRF a prior reaching 2 bins both ways gathers that tail into lumps of its own, the tallest
// often 15-35 bins after the truth's peak. Reaching 2 bins earlier and 1 later keeps the tail
// with its onset. Measured: the K 8.50 -> 5.56 bins, the D 8.53 -> 4.66 (RL 6.55 and 6.19 on
// the scene evaluation's draws of the same scenes). These are the surfaces sampled at a quarter
// of the scan step, the simulator before the step followed the bins: sampled as the bins ask
// (nlos simulate's default), the K moves 9.77 -> 8.50 and the D 4.88 -> 5.33, so most of the
// gain measured here came from the coarser simulator's combs (README, the choosing table).
TEST(SblCoupling, AReachFurtherLaterPutsATiltedSurfacesPeaksNearerTheTruth) {
  for (const std::string scene : {"letter:K,depth=0.6,size=0.5,tilt_x=25", "letter:D,depth=0.6,size=0.5,tilt_y=20"}) {
    const SimulatedCapture sim = tilted_capture(scene, 1);
    const double both_ways = mean_abs_shift(sim, 2, 2), further_later = mean_abs_shift(sim, 2, 1);
    std::printf("%s: mean |shift| %.2f bins with +-2, %.2f with 2 earlier and 1 later\n", scene.c_str(), both_ways,
                further_later);
    EXPECT_LT(further_later, 0.8 * both_ways) << scene << ": +-2 " << both_ways << " bins, 2 earlier and 1 later "
                                              << further_later;
  }
}

// Three points behind the same IRF: each return is one bin, and the restored peaks must stay
// within a bin of it on average, as with the symmetric prior.
TEST(SblCoupling, KeepsPointReturnsWhereTheyAre) {
  const SimulatedCapture sim =
      tilted_capture("point,depth=0.5,x=-0.2+point,depth=0.7,y=0.15+point,depth=0.9,x=0.2,y=-0.1", 2);
  EXPECT_LT(mean_abs_shift(sim, 2, 1), 1.0);
}

TEST(SblCoupling, EqualSidesAreTheSymmetricPrior) {
  SblSettings s;
  EXPECT_EQ(s.coupling_later(), s.coupling_range) << "-1: as many bins later as earlier";
  const SimulatedCapture sim = tilted_capture("letter:K,depth=0.6,size=0.5,tilt_x=25", 3, 16);
  const auto restore = [&](int later) {
    RestorationSettings rs;
    rs.method = DeconvMethod::Sbl;
    rs.sbl.coupling_range_later = later;
    return restore_cube(sim.noisy, 0, sim.irf, rs).cube.counts;
  };
  EXPECT_EQ(restore(-1), restore(2)) << "2 bins later at 16 ps is what -1 gives";
  EXPECT_NE(restore(-1), restore(1));
}

TEST(SblCoupling, BothSidesFollowTheBinWidthAndAOneSidedPriorIsRefused) {
  SblSettings s;
  s.coupling_range_later = 1;
  const SblSettings at8 = sbl_settings_for_bin_width(s, 8e-12), at32 = sbl_settings_for_bin_width(s, 32e-12);
  EXPECT_EQ(at8.coupling_range, 4);
  EXPECT_EQ(at8.coupling_later(), 2) << "16 ps later at 8 ps";
  EXPECT_EQ(at32.coupling_range, 1);
  EXPECT_EQ(at32.coupling_later(), 1) << "never below one bin";

  const ConvolutionModel model(prepare_irf(load_irf("gauss:500"), 16e-12), 256);
  s.coupling_range_later = 0;
  EXPECT_THROW(SblDeconvolver(model, s), InputError) << "reaching one way only drifts later each iteration";
  s.coupling_range_later = -2;
  EXPECT_THROW(SblDeconvolver(model, s), InputError);
}

}  // namespace
}  // namespace nlos
