// SBL's flags of `nlos deconv` as a user meets them: each is reported in report.json, changes
// the restoration where it should (and only there), follows the capture's bin width where its
// default counts 16 ps bins, and a bad value is refused with one line, exit 2 and nothing
// written.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/npy.hpp"
#include "cli_captures.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {
namespace fs = std::filesystem;
using test::expect_deconv_flag_refused;
using test::run_nlos;
using test::simulated_capture;

// A small capture of 8 ps bins (an 8 x 8 scan of a T, 512 bins) behind `irf`, written to `path`.
::testing::AssertionResult simulate_8ps_capture(const std::string& path, const std::string& irf) {
  const auto sim = run_nlos({"simulate", "--scene", "letter:T,depth=0.3,size=0.3", "--grid", "8", "--bins", "512",
                             "--bin-ps", "8", "--wall-width", "0.3", "--irf", irf, "--photons", "5e4", "--out", path,
                             "--quiet"});
  if (sim.exit_code == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "nlos simulate: " << sim.err;
}

// Behind an IRF much wider in bins than the 30 of a 500 ps IRF at 16 ps, nlos deconv suggests
// coarser bins among its progress lines (README: choosing a restoration); an IRF of fewer bins,
// or a restoration other than SBL, gets no hint.
TEST(Cli, SblSuggestsCoarserBinsBehindAnIrfOfManyBins) {
  const std::string dir = test::scratch_dir("binning-hint");
  ASSERT_TRUE(simulate_8ps_capture(dir + "/t8.mat", "gauss:600"));
  auto deconv = [&](const std::string& irf, const std::string& method, const std::string& name) {
    const auto r = run_nlos({"deconv", dir + "/t8.mat", "--irf", irf, "--deconv", method, "--out", dir + "/" + name});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;  // the progress lines, the hint among them
  };
  const std::string broad = deconv("gauss:600", "sbl", "broad");  // 75 bins at half maximum
  EXPECT_NE(broad.find("hint: the IRF spans 75"), std::string::npos) << broad;
  EXPECT_NE(broad.find("at 16 ps bins (--binning)"), std::string::npos) << broad;
  const std::string broader = deconv("gauss:1000", "sbl", "broader");  // 125 bins: 31 at 32 ps
  EXPECT_NE(broader.find("at 32 ps bins (--binning)"), std::string::npos) << broader;
  EXPECT_EQ(deconv("gauss:400", "sbl", "narrow").find("hint:"), std::string::npos) << "50 bins: no hint";
  EXPECT_EQ(deconv("gauss:600", "rl", "rl").find("hint:"), std::string::npos) << "only SBL's time grows so";
}

// SBL's coupling range and beam, chosen on 16 ps bins, follow an 8 ps capture's bins (item 10
// of the README's Transient restoration) unless given on the command line, and the report
// says which were rescaled.
TEST(Cli, SblBinCountsFollowTheCapturesBinWidthUnlessGiven) {
  const std::string dir = test::scratch_dir("bin-width");
  ASSERT_TRUE(simulate_8ps_capture(dir + "/t8.mat", "gauss:200"));
  auto report_of = [&](std::vector<std::string> extra, const std::string& name) {
    std::vector<std::string> args = {"deconv", dir + "/t8.mat", "--irf", "gauss:200", "--out", dir + "/" + name, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_nlos(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::ifstream f(dir + "/" + name + "/report.json");
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  auto rescaled = [](const std::string& report) {  // the scaled_from_16ps_bins list, as written
    const std::size_t at = report.find("\"scaled_from_16ps_bins\": [");
    return at == std::string::npos ? std::string("missing") : report.substr(at, report.find(']', at) - at);
  };
  const std::string scaled = report_of({}, "defaults");
  EXPECT_NE(scaled.find("\"coupling_range\": 4,"), std::string::npos) << "+-32 ps at 8 ps: " << scaled;
  EXPECT_NE(scaled.find("\"restoring_beam_bins\": 2,"), std::string::npos) << scaled;
  EXPECT_NE(rescaled(scaled).find("\"coupling_range\""), std::string::npos) << rescaled(scaled);
  EXPECT_NE(rescaled(scaled).find("\"restoring_beam_bins\""), std::string::npos) << rescaled(scaled);
  const std::string given = report_of({"--sbl-coupling-range", "2"}, "given");
  EXPECT_NE(given.find("\"coupling_range\": 2,"), std::string::npos) << "the user's bins: " << given;
  EXPECT_NE(given.find("\"restoring_beam_bins\": 2,"), std::string::npos) << given;
  EXPECT_EQ(rescaled(given).find("\"coupling_range\""), std::string::npos) << rescaled(given);
  EXPECT_NE(rescaled(given).find("\"restoring_beam_bins\""), std::string::npos) << rescaled(given);
}

// An SBL option of `nlos deconv` taking a number: its report.json key reads `off` without the
// flag and `value` with it, the flag changes the restoration of a letter behind a broad IRF,
// and each of `bad` is refused.
void expect_sbl_option_reported_and_used(const std::string& name, const std::string& flag, const std::string& value,
                                         const std::string& key, const std::string& off,
                                         const std::vector<std::string>& bad) {
  const std::string dir = test::scratch_dir(name);
  const std::string capture = simulated_capture(dir);
  const auto plain = run_nlos({"deconv", capture, "--irf", dir + "/t_irf.csv", "--out", dir + "/off", "--quiet"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto with = run_nlos({"deconv", capture, "--irf", dir + "/t_irf.csv", "--" + flag, value, "--out",
                              dir + "/on", "--quiet"});
  ASSERT_EQ(with.exit_code, 0) << with.err;
  auto report_of = [&](const std::string& run) {
    std::ifstream f(dir + "/" + run + "/report.json");
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  EXPECT_NE(report_of("off").find("\"" + key + "\": " + off), std::string::npos) << "by default: " << report_of("off");
  EXPECT_NE(report_of("on").find("\"" + key + "\": " + value), std::string::npos) << report_of("on");
  EXPECT_NE(read_npy(dir + "/on/restored.npy").values, read_npy(dir + "/off/restored.npy").values)
      << "--" << flag << " changes the restoration of a letter behind a broad IRF";
  expect_deconv_flag_refused(capture, dir, flag, bad);
}

TEST(Cli, SblDecayAtomsAreReportedAndBadLengthsRefused) {
  expect_sbl_option_reported_and_used("decay_atoms", "sbl-decay-atoms", "6", "decay_atom_bins", "0", {"-2", "long"});
}

TEST(Cli, SblAlignedProfileIsReportedAndBadShiftsRefused) {
  expect_sbl_option_reported_and_used("align_neighbours", "sbl-align-neighbours", "8", "align_neighbours_bins", "0",
                                      {"-1", "2000", "wide"});
}

// One `nlos deconv` of `capture` into dir/out with `flags`, expected to succeed: its log
// (stdout and stderr together), and the report.json it wrote, as text.
std::string deconv_into(const std::string& capture, const std::string& dir, const std::string& out,
                        const std::vector<std::string>& flags) {
  std::vector<std::string> args = {"deconv", capture, "--out", dir + "/" + out};
  args.insert(args.end(), flags.begin(), flags.end());
  const auto r = run_nlos(args);
  EXPECT_EQ(r.exit_code, 0) << out << ": " << r.err;
  return r.out + r.err;
}
std::string report_text(const std::string& dir, const std::string& run) {
  std::ifstream f(dir + "/" + run + "/report.json");
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// Photon-starved windows: 200 signal photons by default (the same restoration as the flag
// given so); 0 marks no window; with a threshold above every neighbourhood's photons each
// restored pixel is starved, which the report, its summary line and status.npy's last channel
// say, and the restoration changes; bad thresholds are refused with one line and nothing
// written.
TEST(Cli, SblStarvedPhotonsAreReportedAndBadThresholdsRefused) {
  const std::string dir = test::scratch_dir("starved");
  const std::string capture = simulated_capture(dir);
  auto deconv = [&](const std::string& out, std::vector<std::string> flags) {
    flags.insert(flags.begin(), {"--irf", dir + "/t_irf.csv"});
    return deconv_into(capture, dir, out, flags);
  };
  auto report_of = [&](const std::string& run) { return report_text(dir, run); };
  auto reported = [&](const std::string& run, const std::string& key) {
    const std::string report = report_of(run);
    const auto at = report.find("\"" + key + "\": ");
    return at == std::string::npos ? -1 : std::stoi(report.substr(at + key.size() + 4));
  };
  auto restored = [&](const std::string& run) { return read_npy(dir + "/" + run + "/restored.npy").values; };
  deconv("default", {"--quiet"});
  deconv("given", {"--sbl-starved-photons", "200", "--quiet"});
  const std::string starved_log = deconv("starved", {"--sbl-starved-photons", "1e9"});
  deconv("off", {"--sbl-starved-photons", "0", "--quiet"});
  EXPECT_NE(report_of("default").find("\"starved_photons\": 200,"), std::string::npos) << report_of("default");
  EXPECT_NE(report_of("off").find("\"starved_photons\": 0,"), std::string::npos) << report_of("off");
  EXPECT_EQ(reported("off", "starved"), 0);
  EXPECT_NE(report_of("starved").find("\"starved_photons\": 1000000000,"), std::string::npos) << report_of("starved");
  const int restored_pixels = 256 - reported("starved", "skipped_empty");
  ASSERT_GT(restored_pixels, 0);
  EXPECT_EQ(reported("starved", "starved"), restored_pixels) << "every restored pixel is starved";
  EXPECT_NE(starved_log.find(std::to_string(restored_pixels) + " photon-starved, restored on a wider neighbourhood"),
            std::string::npos)
      << starved_log;
  const NpyArray status = read_npy(dir + "/starved/status.npy");
  ASSERT_EQ(status.shape, (std::vector<std::size_t>{16, 16, 8}));
  const std::size_t c = status.shape[2];  // the "starved" channel is the seventh
  int flagged = 0;
  for (std::size_t p = 0; p < 256; ++p) flagged += status.values[p * c + 6] == 1.0f ? 1 : 0;
  EXPECT_EQ(flagged, restored_pixels);
  const NpyArray off_status = read_npy(dir + "/off/status.npy");
  for (std::size_t p = 0; p < 256; ++p) EXPECT_EQ(off_status.values[p * c + 6], 0.0f) << "pixel " << p;
  EXPECT_NE(restored("starved"), restored("off"));
  EXPECT_EQ(restored("given"), restored("default"));
  EXPECT_EQ(reported("given", "starved"), reported("default", "starved"));
  // The default marks some windows or none; where none, it restores as with the rule off.
  if (reported("default", "starved") == 0) {
    EXPECT_EQ(restored("default"), restored("off"));
  }
  expect_deconv_flag_refused(capture, dir, "sbl-starved-photons", {"-5", "many"});
}

// --sbl-narrow-peak-rise: behind a narrow-peak EMG the rule says so, reports the range and the
// beam it set and restores as --sbl-coupling-range 1 --sbl-beam 0 does, by default as at
// 150 ps, keeping a beam the user gave; behind the capture's own 200 ps Gaussian (no tail) it
// leaves the restoration as with the rule off; bad values are refused.
TEST(Cli, SblNarrowPeakRuleIsReportedAndTakesOnlyNarrowPeaksWithLongTails) {
  const std::string dir = test::scratch_dir("narrow_peak");
  const std::string capture = simulated_capture(dir);
  auto deconv = [&](const std::string& out, const std::string& irf, std::vector<std::string> flags) {
    flags.insert(flags.begin(), {"--irf", irf});
    return deconv_into(capture, dir, out, flags);
  };
  auto report_of = [&](const std::string& run) { return report_text(dir, run); };
  auto restored = [&](const std::string& run) { return read_npy(dir + "/" + run + "/restored.npy").values; };
  const std::string log = deconv("narrow", "emg:80,300", {"--sbl-narrow-peak-rise", "150"});
  EXPECT_NE(log.find("a narrow peak with a long tail"), std::string::npos) << log;
  const std::string report = report_of("narrow");
  EXPECT_NE(report.find("\"narrow_peak_rule_applied\": true"), std::string::npos) << report;
  EXPECT_NE(report.find("\"coupling_range\": 1,"), std::string::npos) << report;
  EXPECT_NE(report.find("\"restoring_beam_applied_bins\": 0,"), std::string::npos) << report;
  EXPECT_NE(report.find("\"rise_ps\": 65."), std::string::npos) << report;  // emg:80,300 rises in 65.6 ps
  EXPECT_NE(log.find("no restoring beam"), std::string::npos) << log;
  deconv("one_bin", "emg:80,300", {"--sbl-coupling-range", "1", "--sbl-beam", "0", "--quiet"});
  EXPECT_EQ(restored("narrow"), restored("one_bin"));
  const std::string beam_log = deconv("beam_given", "emg:80,300", {"--sbl-beam", "1"});
  EXPECT_EQ(beam_log.find("no restoring beam"), std::string::npos) << beam_log;
  EXPECT_NE(report_of("beam_given").find("\"restoring_beam_applied_bins\": 1,"), std::string::npos) << report_of("beam_given");
  EXPECT_NE(restored("beam_given"), restored("narrow"));
  deconv("narrow_off", "emg:80,300", {"--sbl-narrow-peak-rise", "0", "--quiet"});
  EXPECT_NE(restored("narrow"), restored("narrow_off"));
  deconv("narrow_default", "emg:80,300", {"--quiet"});  // the rule is on by default, at 150 ps
  EXPECT_EQ(restored("narrow_default"), restored("narrow"));
  EXPECT_NE(report_of("narrow_default").find("\"narrow_peak_rise_ps\": 150,"), std::string::npos) << report_of("narrow_default");
  EXPECT_NE(report_of("narrow_off").find("\"narrow_peak_rule_applied\": false"), std::string::npos);

  const std::string gaussian = dir + "/t_irf.csv";
  const std::string broad_log = deconv("broad", gaussian, {"--sbl-narrow-peak-rise", "150"});
  EXPECT_EQ(broad_log.find("narrow peak"), std::string::npos) << broad_log;
  EXPECT_NE(report_of("broad").find("\"narrow_peak_rule_applied\": false"), std::string::npos) << report_of("broad");
  deconv("broad_off", gaussian, {"--sbl-narrow-peak-rise", "0", "--quiet"});
  EXPECT_EQ(restored("broad"), restored("broad_off"));
  expect_deconv_flag_refused(capture, dir, "sbl-narrow-peak-rise", {"-5", "fast"});
}

// Step atoms: the default (32 ps) in the report, spikes with --sbl-step-atoms 0, a length in
// bins or in picoseconds, rescaled with the bin width, on the device as on the CPU (the GPU
// test compares the cubes), off beside the decay atoms, and refused beside them when given or
// with a bad length, with one line and nothing written.
TEST(Cli, SblStepAtomsAreReportedAndBadSettingsRefused) {
  const std::string dir = test::scratch_dir("step_atoms");
  const std::string capture = simulated_capture(dir);
  auto deconv = [&](const std::string& out, std::vector<std::string> flags) {
    std::vector<std::string> args = {"deconv", capture, "--irf", dir + "/t_irf.csv", "--out", dir + "/" + out, "--quiet"};
    args.insert(args.end(), flags.begin(), flags.end());
    const auto r = run_nlos(args);
    EXPECT_EQ(r.exit_code, 0) << out << ": " << r.err;
  };
  auto report_of = [&](const std::string& run) {
    std::ifstream f(dir + "/" + run + "/report.json");
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  auto restored = [&](const std::string& run) { return read_npy(dir + "/" + run + "/restored.npy").values; };
  deconv("default", {});
  deconv("spikes", {"--sbl-step-atoms", "0"});
  deconv("steps", {"--sbl-step-atoms", "4"});
  deconv("steps_ps", {"--sbl-step-atoms", "64ps"});
  deconv("default_ps", {"--sbl-step-atoms", "32ps"});
  EXPECT_NE(report_of("default").find("\"step_atom_bins\": 2"), std::string::npos) << "32 ps by default, 2 bins of 16 ps";
  EXPECT_NE(report_of("spikes").find("\"step_atom_bins\": 0"), std::string::npos) << report_of("spikes");
  EXPECT_NE(report_of("steps").find("\"step_atom_bins\": 4"), std::string::npos) << report_of("steps");
  EXPECT_NE(restored("default"), restored("spikes")) << "the atoms change the restoration of a letter behind a broad IRF";
  EXPECT_NE(restored("default"), restored("steps"));
  EXPECT_EQ(restored("default_ps"), restored("default"));
  // In picoseconds: 64 ps is these 16 ps bins' 4, and 2 of the bins of 32 ps that --binning 2
  // makes; the default's 32 ps is 1 of those.
  EXPECT_EQ(restored("steps_ps"), restored("steps"));
  deconv("steps_binned", {"--binning", "2", "--sbl-step-atoms", "64ps"});
  deconv("default_binned", {"--binning", "2"});
  EXPECT_NE(report_of("steps_binned").find("\"step_atom_bins\": 2"), std::string::npos) << report_of("steps_binned");
  EXPECT_NE(report_of("default_binned").find("\"step_atom_bins\": 1"), std::string::npos) << report_of("default_binned");
  const std::string binned_report = report_of("steps_binned");
  const std::size_t scaled = binned_report.find("\"scaled_from_16ps_bins\"");
  ASSERT_NE(scaled, std::string::npos) << binned_report;
  EXPECT_LT(binned_report.find("\"step_atom_bins\"", scaled), binned_report.find(']', scaled))
      << "named among the rescaled counts: " << binned_report;
  // The decay atoms sit beside spikes: asked for alone, they turn the default steps off.
  deconv("decays", {"--sbl-decay-atoms", "4"});
  EXPECT_NE(report_of("decays").find("\"step_atom_bins\": 0"), std::string::npos) << report_of("decays");
  const std::string irf = dir + "/t_irf.csv";
  test::expect_deconv_refusals(capture, dir,
                               {{{"--irf", irf, "--sbl-step-atoms", "-2"}, "sbl-step-atoms"},
                                {{"--irf", irf, "--sbl-step-atoms", "long"}, "sbl-step-atoms"},
                                {{"--irf", irf, "--sbl-step-atoms", "ps"}, "sbl-step-atoms"},
                                {{"--irf", irf, "--sbl-step-atoms", "-64ps"}, "sbl-step-atoms"},
                                {{"--irf", irf, "--sbl-step-atoms", "4", "--sbl-decay-atoms", "4"}, "give one of them"}});
}

// The certainty weight's power: reported with the certainty average (and not without it), it
// changes the restoration of a letter behind a broad IRF, and a power out of (0, 16] or one
// given without the certainty average is refused with one line and nothing written.
TEST(Cli, SblCertaintyPowerIsReportedAndBadPowersRefused) {
  const std::string dir = test::scratch_dir("sharp_weight");
  const std::string capture = simulated_capture(dir);
  const std::vector<std::string> certainty = {"--irf", dir + "/t_irf.csv", "--sbl-coupling-average", "certainty", "--quiet"};
  auto with = [&](std::vector<std::string> flags) {
    flags.insert(flags.begin(), certainty.begin(), certainty.end());
    return flags;
  };
  deconv_into(capture, dir, "plain", {"--irf", dir + "/t_irf.csv", "--quiet"});
  deconv_into(capture, dir, "weight", with({}));
  deconv_into(capture, dir, "sharp", with({"--sbl-certainty-power", "4"}));
  EXPECT_EQ(report_text(dir, "plain").find("certainty_power"), std::string::npos) << "only beside the certainty average";
  EXPECT_NE(report_text(dir, "weight").find("\"certainty_power\": 1"), std::string::npos) << report_text(dir, "weight");
  EXPECT_NE(report_text(dir, "sharp").find("\"certainty_power\": 4"), std::string::npos) << report_text(dir, "sharp");
  EXPECT_NE(read_npy(dir + "/sharp/restored.npy").values, read_npy(dir + "/weight/restored.npy").values)
      << "the power changes the restoration of a letter behind a broad IRF";
  test::expect_deconv_refusals(capture, dir,
                               {{with({"--sbl-certainty-power", "0"}), "sbl-certainty-power"},
                                {with({"--sbl-certainty-power", "-2"}), "sbl-certainty-power"},
                                {with({"--sbl-certainty-power", "17"}), "sbl-certainty-power"},
                                {with({"--sbl-certainty-power", "sharp"}), "sbl-certainty-power"},
                                {{"--irf", dir + "/t_irf.csv", "--sbl-certainty-power", "4"}, "--sbl-coupling-average certainty"}});
}

}  // namespace
}  // namespace nlos
