// SBL's narrow-peak rule (SblSettings::narrow_peak_rise_ps): which IRFs it takes for a narrow
// peak with a long tail, the coupling range and the restoring beam it then resolves to (in the
// capture's bins, and never over a range or a beam the user gave), and what it is for: behind
// such an IRF SBL's returns come out narrower than with the prior coupled over +-2 bins.
#include <cstdio>
#include <string>

#include "core/errors.hpp"
#include "deconv/restoration.hpp"
#include "metrics/transient_summary.hpp"
#include "sim/capture_simulator.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

SblSettings rule_on() {
  SblSettings s;
  s.narrow_peak_rise_ps = 150;
  return s;
}

IrfShape shape_of(const std::string& spec) { return irf_shape(load_irf(spec), 16e-12); }

TEST(NarrowPeakRule, TakesTheNarrowPeaksWithLongTailsAndNoOtherIrf) {
  const SblSettings s = rule_on();
  for (const char* narrow : {"emg:80,300", "emg:150,500", "emg:60,250"})
    EXPECT_TRUE(irf_has_narrow_peak_and_long_tail(s, shape_of(narrow))) << narrow;
  // A broad EMG rises in 195 ps; a Gaussian has no tail, however narrow; the measured SPAD
  // IRF rises in 13 ps but falls in only 24.
  const std::string measured = NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat";
  for (const std::string& other : {std::string("emg:300,300"), std::string("gauss:150"), std::string("gauss:500"), measured})
    EXPECT_FALSE(irf_has_narrow_peak_and_long_tail(s, shape_of(other))) << other;
  SblSettings off;
  off.narrow_peak_rise_ps = 0;
  EXPECT_FALSE(irf_has_narrow_peak_and_long_tail(off, shape_of("emg:80,300"))) << "0 turns the rule off";
}

TEST(NarrowPeakRule, ResolvesToOneBinOf16psAndNoBeamUnlessTheUserGaveThem) {
  const IrfShape narrow = shape_of("emg:80,300"), broad = shape_of("gauss:500");
  EXPECT_EQ(sbl_settings_for_irf(rule_on(), narrow, 16e-12).coupling_range, 1);
  EXPECT_EQ(sbl_settings_for_irf(rule_on(), narrow, 16e-12).coupling_later(), 1);
  EXPECT_EQ(sbl_settings_for_irf(rule_on(), narrow, 8e-12).coupling_range, 2) << "16 ps at 8 ps";
  EXPECT_EQ(sbl_settings_for_irf(rule_on(), broad, 16e-12).coupling_range, 2);
  EXPECT_EQ(sbl_settings_for_irf(rule_on(), narrow, 16e-12).restoring_beam_bins, 0);
  EXPECT_EQ(sbl_settings_for_irf(rule_on(), broad, 16e-12).restoring_beam_bins, 1);
  EXPECT_EQ(sbl_settings_for_irf(rule_on(), broad, 8e-12).restoring_beam_bins, 2) << "16 ps at 8 ps";
  SblSettings off = rule_on();
  off.narrow_peak_rise_ps = 0;
  EXPECT_EQ(sbl_settings_for_irf(off, narrow, 16e-12).coupling_range, 2);
  EXPECT_EQ(sbl_settings_for_irf(off, narrow, 16e-12).restoring_beam_bins, 1);
  EXPECT_FALSE(narrow_peak_rule_applies(off, narrow));
  // What the user gave stays; the rule still does the other part.
  SblSettings range_given = rule_on();  // --sbl-coupling-range 3
  range_given.coupling_range = 3;
  range_given.coupling_range_in_16ps_bins = false;
  EXPECT_EQ(sbl_settings_for_irf(range_given, narrow, 16e-12).coupling_range, 3);
  EXPECT_EQ(sbl_settings_for_irf(range_given, narrow, 16e-12).restoring_beam_bins, 0);
  EXPECT_FALSE(narrow_peak_rule_sets_coupling(range_given, narrow));
  EXPECT_TRUE(narrow_peak_rule_applies(range_given, narrow));
  SblSettings beam_given = rule_on();  // --sbl-beam 1.5
  beam_given.restoring_beam_bins = 1.5;
  beam_given.restoring_beam_in_16ps_bins = false;
  EXPECT_EQ(sbl_settings_for_irf(beam_given, narrow, 16e-12).restoring_beam_bins, 1.5);
  EXPECT_EQ(sbl_settings_for_irf(beam_given, narrow, 16e-12).coupling_range, 1);
  EXPECT_FALSE(narrow_peak_rule_drops_beam(beam_given, narrow));
  SblSettings both_given = range_given;
  both_given.restoring_beam_bins = 1.5;
  both_given.restoring_beam_in_16ps_bins = false;
  EXPECT_FALSE(narrow_peak_rule_applies(both_given, narrow));
  EXPECT_FALSE(narrow_peak_rule_applies(rule_on(), broad));
  // A photon-starved window halves the resolved range, never below one bin.
  EXPECT_EQ(sbl_settings_for_starved_windows(sbl_settings_for_irf(rule_on(), narrow, 16e-12)).coupling_range, 1);
  SblSettings bad = rule_on();
  bad.narrow_peak_rise_ps = -1;
  EXPECT_THROW(sbl_settings_for_irf(bad, narrow, 16e-12), InputError);
}

// On a fresh draw of a letter behind a narrow-peak EMG: the rule restores exactly as the
// prior coupled over +-1 bin without the restoring beam does; its returns over the 64
// brightest pixels are more than half a bin narrower than with the rule off and nearer the
// truth's width (on the nineteenth hold-out set's letters 0.8-2.4 bins narrower), and
// narrower than over +-1 bin with the beam (on the nineteenth and twentieth sets' scenes
// 0.5-1.7 bins).
TEST(NarrowPeakRule, NarrowsTheReturnsBehindANarrowPeakEmg) {
  SimulationSettings sim_settings = paper_letter_settings();
  sim_settings.irf = "emg:90,350";
  sim_settings.scan.n = 16;
  sim_settings.photons = 2e5;
  sim_settings.seed = 5;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:R,depth=0.6,size=0.5"), sim_settings);
  // range and beam < 0: the defaults; otherwise given in the capture's bins, as the flags do.
  const auto restore = [&](double rise_ps, int range, double beam) {
    RestorationSettings rs;
    rs.method = DeconvMethod::Sbl;
    rs.sbl.narrow_peak_rise_ps = rise_ps;
    if (range >= 0) {
      rs.sbl.coupling_range = range;
      rs.sbl.coupling_range_in_16ps_bins = false;
    }
    if (beam >= 0) {
      rs.sbl.restoring_beam_bins = beam;
      rs.sbl.restoring_beam_in_16ps_bins = false;
    }
    return restore_cube(sim.noisy, 0, sim.irf, rs).cube.counts;
  };
  const auto rule = restore(150, -1, -1), one_bin_no_beam = restore(0, 1, 0), one_bin_beam = restore(0, 1, 1),
             off = restore(0, -1, -1);
  EXPECT_EQ(rule, one_bin_no_beam);
  const std::size_t nt = static_cast<std::size_t>(sim.noisy.nt);
  const auto pixels = brightest_pixels(sim.impulse.counts, nt, 64);
  const auto width = [&](const auto& cube) { return summarise_transients(cube, sim.impulse.counts, nt, pixels, 0, sim.noisy.nt); };
  const TransientSummary with_rule = width(rule), with_beam = width(one_bin_beam), without = width(off);
  std::printf("mean FWHM %.2f bins with the rule, %.2f over +-1 with the beam, %.2f without the rule; error to the truth's %.2f, %.2f and %.2f\n",
              with_rule.mean_fwhm, with_beam.mean_fwhm, without.mean_fwhm, with_rule.mean_abs_fwhm_error,
              with_beam.mean_abs_fwhm_error, without.mean_abs_fwhm_error);
  EXPECT_LT(with_rule.mean_fwhm, without.mean_fwhm - 0.5) << "bins";
  EXPECT_LT(with_rule.mean_abs_fwhm_error, without.mean_abs_fwhm_error) << "nearer the truth's width";
  EXPECT_LT(with_rule.mean_fwhm, with_beam.mean_fwhm - 0.2) << "bins: the beam left out";
}

}  // namespace
}  // namespace nlos
