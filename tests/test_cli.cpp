// The nlos program as a user meets it: help, info, a small reconstruction, and every kind of
// bad input giving one line on stderr, exit status 2 and no output files.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/json_reader.hpp"
#include "io/mat_file.hpp"
#include "io/npy.hpp"
#include "sim/confocal_forward.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {
namespace fs = std::filesystem;
using test::run_nlos;

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// A small simulated capture as .npy, (Nx, Ny, T), 16 ps bins, half-width 0.5 m.
std::string small_npy_capture(const std::string& dir) {
  ScanSettings scan;
  scan.n = 16;
  scan.nt = 128;
  const TransientCube c = simulate_confocal({{0.1, -0.1, 0.2, 1.0}}, scan);
  const std::string path = dir + "/small.npy";
  write_npy_f32(path, {16, 16, 128}, c.counts.data());
  return path;
}

TEST(Cli, HelpListsCommandsAndFlags) {
  const auto top = run_nlos({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("reconstruct"), std::string::npos);
  EXPECT_NE(top.out.find("info"), std::string::npos);
  const auto rec = run_nlos({"reconstruct", "--help"});
  EXPECT_EQ(rec.exit_code, 0);
  for (const char* flag : {"--method", "--out", "--format", "--bin-ps", "--wall-width", "--tof", "--binning",
                           "--trim-bins", "--snr", "--diffuse", "--zmin", "--zmax", "--gamma", "--colormap"})
    EXPECT_NE(rec.out.find(flag), std::string::npos) << flag;
  EXPECT_EQ(run_nlos({"info", "--help"}).exit_code, 0);
}

TEST(Cli, InfoDescribesCaptureAndEchoes) {
  REQUIRE_SHARED_DATA();
  const auto r = run_nlos({"info", test::shared_file("data_exit_sign.mat")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("stanford"), std::string::npos);
  EXPECT_NE(r.out.find("64 x 64 x 2048"), std::string::npos);
  EXPECT_NE(r.out.find("4.000 ps"), std::string::npos);
  EXPECT_NE(r.out.find("strongest bin 14"), std::string::npos) << r.out;  // echo near bin 1419
}

TEST(Cli, InfoDescribesIrf) {
  REQUIRE_SHARED_DATA();
  const auto r = run_nlos({"info", test::shared_file("spad_jitter_4ps_system.mat")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("instrument response"), std::string::npos);
  EXPECT_NE(r.out.find("FWHM"), std::string::npos);
  EXPECT_NE(r.out.find("rise"), std::string::npos);
}

// nlos info on a synthetic IRF: its shape, and whether SBL's narrow-peak rule takes it (not
// a Gaussian, which has no tail; a narrow-peak EMG).
TEST(Cli, InfoDescribesASyntheticIrfWithItsRiseAndFall) {
  const auto r = run_nlos({"info", "gauss:300"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("synthetic instrument response"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FWHM          300.0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rise          1"), std::string::npos) << r.out;  // 149.6 ps (the samples' grid)
  EXPECT_NE(r.out.find("fall          1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("narrow-peak rule does not apply"), std::string::npos) << r.out << "a Gaussian has no tail";
  const auto narrow = run_nlos({"info", "emg:80,300"});
  ASSERT_EQ(narrow.exit_code, 0) << narrow.err;
  EXPECT_NE(narrow.out.find("narrow-peak rule applies (rises in 65.6 ps, within 150 ps; falls 3.41 times as slowly"),
            std::string::npos) << narrow.out;
  EXPECT_NE(narrow.out.find("no restoring beam"), std::string::npos) << narrow.out;
  EXPECT_NE(run_nlos({"info", "emg:80"}).exit_code, 0) << "an EMG needs its tail";
}

TEST(Cli, ReconstructWritesAllOutputs) {
  const std::string dir = test::scratch_dir("cli");
  const std::string input = small_npy_capture(dir);
  for (const char* method : {"lct", "fk"}) {
    const std::string out = dir + "/out_" + method;
    const auto r = run_nlos({"reconstruct", input, "--method", method, "--out", out, "--bin-ps", "16", "--wall-width",
                             "0.5", "--colormap", "hot", "--gamma", "0.5"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* f : {"volume.npy", "front.png", "top.png", "side.png", "depth.png", "report.json"})
      EXPECT_TRUE(fs::exists(out + "/" + f)) << method << " " << f;
    EXPECT_EQ(test::count_files(out), 6) << "no temporary files may remain";
    const NpyArray v = read_npy(out + "/volume.npy");
    EXPECT_EQ(v.shape, (std::vector<std::size_t>{128, 16, 16}));
    std::ifstream rep(out + "/report.json");
    const std::string report((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
    for (const char* key : {"\"input\"", "\"parameters\"", "\"stage_seconds\"", "\"volume\"", "\"colormap\": \"hot\""})
      EXPECT_NE(report.find(key), std::string::npos) << key;
    EXPECT_NE(r.out.find("nlos: "), std::string::npos) << "progress lines expected";
    EXPECT_TRUE(r.err.empty()) << r.err;
  }
}

TEST(Cli, DepthCropKeepsRequestedSlices) {
  const std::string dir = test::scratch_dir("crop");
  const std::string input = small_npy_capture(dir);
  const auto r = run_nlos({"reconstruct", input, "--out", dir + "/o", "--bin-ps", "16", "--wall-width", "0.5",
                           "--zmin", "0.3", "--zmax", "0.6", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const NpyArray v = read_npy(dir + "/o/volume.npy");
  // 2.4 mm slices: 0.3 m is slice 125, 0.6 m slice 250 -> 126 slices, bounded by the 128 available
  EXPECT_EQ(v.shape[0], 3u);
}

TEST(Cli, PicturesOfTheDiffuseSShowTheEchoDepths) {
  REQUIRE_SHARED_DATA();
  const std::string out = test::scratch_dir("diffuse") + "/o";
  const auto r = run_nlos({"reconstruct", test::shared_file("data_diffuse_s.mat"), "--diffuse", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream rep(out + "/report.json");
  const std::string report((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("\"chosen_by\": \"echo window\""), std::string::npos);
  EXPECT_NE(report.find("\"weighting\": \"t4\""), std::string::npos);
  EXPECT_NE(report.find("\"snr\": 0.08"), std::string::npos);
  // The letter stands at about 0.5 m; the pictures must not be swamped by the t^4-amplified
  // noise beyond 1 m, so their range ends well before it.
  EXPECT_NE(r.out.find("pictures show 0.4"), std::string::npos) << r.out;
  EXPECT_EQ(read_npy(out + "/volume.npy").shape[0], 512u) << "volume.npy keeps every slice";
}

// A small simulated scene shared by the workflow tests: simulate -> deconv / reconstruct -> metrics.
std::string simulated_capture(const std::string& dir) {
  const auto r = run_nlos({"simulate", "--scene", "letter:T,depth=0.35,size=0.4", "--grid", "16", "--bins", "256",
                           "--wall-width", "0.3", "--irf", "gauss:200", "--photons", "1e5", "--out", dir + "/t.mat"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir + "/t.mat";
}

// `nlos deconv CAPTURE FLAG VALUE` is refused for each of `values`: exit 2, one line naming
// the flag, and nothing written.
void expect_deconv_flag_refused(const std::string& capture, const std::string& dir, const std::string& flag,
                                const std::vector<std::string>& values) {
  for (const std::string& bad : values) {
    const auto refused = run_nlos({"deconv", capture, "--" + flag, bad, "--out", dir + "/bad"});
    EXPECT_EQ(refused.exit_code, 2) << bad;
    EXPECT_NE(refused.err.find(flag), std::string::npos) << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    EXPECT_FALSE(fs::exists(dir + "/bad")) << "nothing written";
  }
}

TEST(Cli, SimulateWritesCaptureAndGroundTruth) {
  const std::string dir = test::scratch_dir("sim");
  simulated_capture(dir);
  for (const char* f : {"t.mat", "t_clean.npy", "t_impulse.npy", "t_albedo.npy", "t_albedo.png", "t_depth.npy",
                        "t_depth.png", "t_irf.csv", "t_scene.json"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  EXPECT_EQ(test::count_files(dir), 9);
  const auto info = run_nlos({"info", dir + "/t.mat"});
  EXPECT_NE(info.out.find("16.000 ps"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("16 x 16 x 256"), std::string::npos);
}

TEST(Cli, DeconvReconstructAndMetricsWorkflow) {
  const std::string dir = test::scratch_dir("flow");
  const std::string capture = simulated_capture(dir);
  const auto dec = run_nlos({"deconv", capture, "--irf", dir + "/t_irf.csv", "--out", dir + "/dec"});
  ASSERT_EQ(dec.exit_code, 0) << dec.err;
  for (const char* f : {"restored.npy", "transients.png", "status.npy", "status.png", "report.json"})
    EXPECT_TRUE(fs::exists(dir + "/dec/" + f)) << f;
  EXPECT_EQ(read_npy(dir + "/dec/restored.npy").shape, (std::vector<std::size_t>{16, 16, 256}));
  std::ifstream rep(dir + "/dec/report.json");
  const std::string report((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
  // status.npy: a state code per pixel (channel 0) whose counts are the report's, and SBL's
  // iterations (channel 1) between 1 and the cap wherever a pixel was deconvolved.
  const NpyArray status = read_npy(dir + "/dec/status.npy");
  ASSERT_EQ(status.shape, (std::vector<std::size_t>{16, 16, 7}));
  std::vector<int> per_state(5, 0);
  for (std::size_t p = 0; p < 256; ++p) {
    const double state = status.values[p * 7], iterations = status.values[p * 7 + 1];
    ASSERT_TRUE(state >= 0 && state <= 4 && state == std::floor(state)) << state;
    ++per_state[static_cast<int>(state)];
    if (state == 1 || state == 2) {
      EXPECT_TRUE(iterations >= 1 && iterations <= 100) << iterations;
    }
  }
  auto reported = [&](const std::string& key) {
    const auto at = report.find("\"" + key + "\": ");
    return at == std::string::npos ? -1 : std::stoi(report.substr(at + key.size() + 4));
  };
  EXPECT_EQ(per_state[0], reported("skipped_empty"));
  EXPECT_EQ(per_state[1], reported("converged"));
  EXPECT_EQ(per_state[2], reported("not_converged"));
  EXPECT_EQ(per_state[3], reported("fallback"));
  EXPECT_GT(per_state[1], 0);
  EXPECT_NE(report.find("\"state_codes\""), std::string::npos) << "the report says what the codes mean";
  for (const char* key : {"\"windows\"", "\"skipped_empty\"", "\"echo_from_neighbourhood\"", "\"converged\"",
                          "\"cpu_seconds_per_pixel\"", "\"coupling\""})
    EXPECT_NE(report.find(key), std::string::npos) << key;
  EXPECT_NE(report.find("\"neighbourhood\": 1"), std::string::npos) << "the default shared profile is reported";
  EXPECT_NE(report.find("\"coupling_range\": 2"), std::string::npos) << "the default coupling range is reported";
  EXPECT_NE(report.find("\"coupling_range_later\": 2"), std::string::npos) << "as many bins later as earlier";
  EXPECT_NE(report.find("\"coupling_average\": \"variances\""), std::string::npos) << report;
  EXPECT_NE(report.find("\"noise\": \"poisson\""), std::string::npos) << "per-bin noise by default";
  EXPECT_NE(report.find("\"bin_variance_floor\": 0.03"), std::string::npos) << report;
  EXPECT_NE(report.find("\"keep_residual\": true"), std::string::npos) << "the residual is added back by default";
  EXPECT_NE(report.find("\"prune_threshold\": 0.0001"), std::string::npos) << report;
  EXPECT_NE(report.find("\"model_error\": 0.05"), std::string::npos) << report;
  EXPECT_NE(report.find("\"restoring_beam_bins\": 1,"), std::string::npos) << report;
  EXPECT_NE(report.find("\"restoring_beam_applied_bins\": 1,"), std::string::npos) << "a 1-bin beam behind a broad IRF";
  // A beam wider than the IRF is applied at the IRF's standard deviation; 0 turns it off.
  const auto wide = run_nlos({"deconv", capture, "--irf", dir + "/t_irf.csv", "--sbl-beam", "500", "--out", dir + "/dec_wide", "--quiet"});
  ASSERT_EQ(wide.exit_code, 0) << wide.err;
  std::ifstream rep_wide(dir + "/dec_wide/report.json");
  const std::string report_wide((std::istreambuf_iterator<char>(rep_wide)), std::istreambuf_iterator<char>());
  const auto applied_at = report_wide.find("\"restoring_beam_applied_bins\": ");
  const auto fwhm_at = report_wide.find("\"fwhm_bins\": ");
  ASSERT_NE(applied_at, std::string::npos) << report_wide;
  ASSERT_NE(fwhm_at, std::string::npos) << report_wide;
  const double applied = std::stod(report_wide.substr(applied_at + 31)), fwhm = std::stod(report_wide.substr(fwhm_at + 13));
  EXPECT_NEAR(applied, fwhm / 2.3548200450309493, 1e-6) << report_wide;
  for (const char* beam : {"-1", "wide"}) {
    const auto bad_beam = run_nlos({"deconv", capture, "--sbl-beam", beam, "--out", dir + "/dec_bad"});
    EXPECT_EQ(bad_beam.exit_code, 2) << beam;
    EXPECT_NE(bad_beam.err.find("sbl-beam"), std::string::npos) << bad_beam.err;
    EXPECT_EQ(std::count(bad_beam.err.begin(), bad_beam.err.end(), '\n'), 1) << bad_beam.err;
  }
  for (const char* floor : {"0", "-0.3"}) {
    const auto bad_floor = run_nlos({"deconv", capture, "--sbl-bin-variance-floor", floor, "--out", dir + "/dec_bad"});
    EXPECT_EQ(bad_floor.exit_code, 2) << floor;
    EXPECT_NE(bad_floor.err.find("sbl-bin-variance-floor"), std::string::npos) << bad_floor.err;
    EXPECT_EQ(std::count(bad_floor.err.begin(), bad_floor.err.end(), '\n'), 1) << bad_floor.err;
  }
  const auto alone = run_nlos({"deconv", capture, "--irf", dir + "/t_irf.csv", "--sbl-neighbours", "0",
                               "--sbl-residual", "off", "--sbl-prune", "1e-6", "--sbl-beam", "0", "--sbl-coupling-range", "3,1",
                               "--sbl-coupling-average", "precisions", "--sbl-noise", "fixed", "--sbl-model-error", "0.02",
                               "--out", dir + "/dec_alone", "--quiet"});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  std::ifstream rep_alone(dir + "/dec_alone/report.json");
  const std::string report_alone((std::istreambuf_iterator<char>(rep_alone)), std::istreambuf_iterator<char>());
  EXPECT_NE(report_alone.find("\"neighbourhood\": 0"), std::string::npos);
  EXPECT_NE(report_alone.find("\"coupling_range\": 3"), std::string::npos) << report_alone;
  EXPECT_NE(report_alone.find("\"coupling_range_later\": 1"), std::string::npos) << report_alone;
  EXPECT_NE(report_alone.find("\"coupling_average\": \"precisions\""), std::string::npos) << report_alone;
  EXPECT_NE(report_alone.find("\"noise\": \"fixed\""), std::string::npos) << report_alone;
  EXPECT_EQ(report_alone.find("bin_variance_floor"), std::string::npos) << "one variance per window: no floor";
  EXPECT_NE(report_alone.find("\"keep_residual\": false"), std::string::npos);
  EXPECT_NE(report_alone.find("\"prune_threshold\": 1e-06"), std::string::npos) << report_alone;
  EXPECT_NE(report_alone.find("\"model_error\": 0.02"), std::string::npos) << report_alone;
  EXPECT_NE(report_alone.find("\"restoring_beam_applied_bins\": 0,"), std::string::npos) << report_alone;
  EXPECT_NE(report_alone.find("\"echo_from_neighbourhood\": 0,"), std::string::npos) << "no neighbourhood alone";
  const auto by_certainty = run_nlos({"deconv", capture, "--irf", dir + "/t_irf.csv", "--sbl-neighbours", "0",
                                      "--sbl-coupling-average", "certainty", "--out", dir + "/dec_certainty", "--quiet"});
  ASSERT_EQ(by_certainty.exit_code, 0) << by_certainty.err;
  std::ifstream rep_certainty(dir + "/dec_certainty/report.json");
  const std::string report_certainty((std::istreambuf_iterator<char>(rep_certainty)), std::istreambuf_iterator<char>());
  EXPECT_NE(report_certainty.find("\"coupling_average\": \"certainty\""), std::string::npos) << report_certainty;
  for (const char* prune : {"1", "0", "-1e-4", "often"}) {
    const auto bad_prune = run_nlos({"deconv", capture, "--sbl-prune", prune, "--out", dir + "/dec_bad"});
    EXPECT_EQ(bad_prune.exit_code, 2) << prune;
    EXPECT_NE(bad_prune.err.find("sbl-prune"), std::string::npos) << bad_prune.err;
    EXPECT_EQ(std::count(bad_prune.err.begin(), bad_prune.err.end(), '\n'), 1) << bad_prune.err;
  }
  for (const char* range : {"0", "two", "2,0", "2,", ",1", "2,1,1", "2,x", "1025"}) {
    const auto bad_range = run_nlos({"deconv", capture, "--sbl-coupling-range", range, "--out", dir + "/dec_bad"});
    EXPECT_EQ(bad_range.exit_code, 2) << range;
    EXPECT_NE(bad_range.err.find("--sbl-coupling-range"), std::string::npos) << bad_range.err;
    EXPECT_EQ(std::count(bad_range.err.begin(), bad_range.err.end(), '\n'), 1) << bad_range.err;
  }
  const auto bad_average = run_nlos({"deconv", capture, "--sbl-coupling-average", "medians", "--out", dir + "/dec_bad"});
  EXPECT_EQ(bad_average.exit_code, 2);
  EXPECT_NE(bad_average.err.find("unknown --sbl-coupling-average 'medians' (expected variances, precisions or certainty)"), std::string::npos)
      << bad_average.err;
  EXPECT_EQ(std::count(bad_average.err.begin(), bad_average.err.end(), '\n'), 1) << bad_average.err;
  const auto bad_residual = run_nlos({"deconv", capture, "--sbl-residual", "maybe", "--out", dir + "/dec_bad"});
  EXPECT_EQ(bad_residual.exit_code, 2);
  EXPECT_NE(bad_residual.err.find("--sbl-residual expects on or off"), std::string::npos) << bad_residual.err;
  const auto bad = run_nlos({"deconv", capture, "--sbl-neighbours", "-1", "--out", dir + "/dec_bad"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("sbl-neighbours"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir + "/dec_bad/restored.npy"));

  for (const std::string deconv : {"none", "sbl", "rl", "tikhonov"}) {
    const auto r = run_nlos({"reconstruct", capture, "--deconv", deconv, "--irf", dir + "/t_irf.csv", "--diffuse",
                             "--out", dir + "/rec_" + deconv});
    ASSERT_EQ(r.exit_code, 0) << deconv << ": " << r.err;
    // The restoration's one-line summary, with SBL's convergence counts; none without a restoration.
    const std::string said = r.out + r.err;
    EXPECT_EQ(said.find(deconv + ": window") != std::string::npos, deconv != "none") << said;
    EXPECT_EQ(said.find(" converged, ") != std::string::npos, deconv == "sbl") << said;
    // Every restoration writes its per-pixel status beside the volume; no restoration, none.
    for (const char* f : {"status.npy", "status.png"})
      EXPECT_EQ(fs::exists(dir + "/rec_" + deconv + "/" + f), deconv != "none") << deconv << " " << f;
  }
  EXPECT_NE(dec.out.find(" pixels restored ("), std::string::npos) << "nlos deconv prints the same summary: " << dec.out;
  const std::string json = dir + "/metrics.json";
  const auto m = run_nlos({"metrics", "--truth", dir + "/t_albedo.npy", "--volume", "lct=" + dir + "/rec_none/volume.npy",
                           "--volume", "sbl=" + dir + "/rec_sbl/volume.npy", "--truth-cube", dir + "/t_impulse.npy",
                           "--cube", "raw=" + capture, "--cube", "sbl=" + dir + "/dec/restored.npy", "--brightest", "8",
                           "--json", json});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  for (const char* word : {"SSIM", "PSNR", "entropy", "FWHM", "BG_STD", "lct", "sbl", "raw"})
    EXPECT_NE(m.out.find(word), std::string::npos) << word;
  std::ifstream mj(json);
  const std::string metrics((std::istreambuf_iterator<char>(mj)), std::istreambuf_iterator<char>());
  EXPECT_NE(metrics.find("\"psnr_db\""), std::string::npos);
  EXPECT_NE(metrics.find("\"shift_bins\""), std::string::npos);
  EXPECT_NE(m.out.find("mean over the 8 brightest truth pixels"), std::string::npos) << m.out;
  EXPECT_NE(metrics.find("\"brightest_mean\""), std::string::npos);
  EXPECT_NE(metrics.find("\"mean_abs_shift_bins\""), std::string::npos);
  EXPECT_NE(metrics.find("\"mean_abs_fwhm_error_bins\""), std::string::npos);
  EXPECT_NE(m.out.find("|FWHM err|"), std::string::npos) << m.out;
}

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
  ASSERT_EQ(status.shape, (std::vector<std::size_t>{16, 16, 7}));
  int flagged = 0;
  for (std::size_t p = 0; p < 256; ++p) flagged += status.values[p * 7 + 6] == 1.0f ? 1 : 0;
  EXPECT_EQ(flagged, restored_pixels);
  const NpyArray off_status = read_npy(dir + "/off/status.npy");
  for (std::size_t p = 0; p < 256; ++p) EXPECT_EQ(off_status.values[p * 7 + 6], 0.0f) << "pixel " << p;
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
  const std::vector<std::pair<std::vector<std::string>, std::string>> refusals = {
      {{"--sbl-step-atoms", "-2"}, "sbl-step-atoms"},
      {{"--sbl-step-atoms", "long"}, "sbl-step-atoms"},
      {{"--sbl-step-atoms", "ps"}, "sbl-step-atoms"},
      {{"--sbl-step-atoms", "-64ps"}, "sbl-step-atoms"},
      {{"--sbl-step-atoms", "4", "--sbl-decay-atoms", "4"}, "give one of them"}};
  for (const auto& [flags, message] : refusals) {
    std::vector<std::string> args = {"deconv", capture, "--irf", dir + "/t_irf.csv", "--out", dir + "/bad"};
    args.insert(args.end(), flags.begin(), flags.end());
    const auto refused = run_nlos(args);
    EXPECT_EQ(refused.exit_code, 2) << flags.back();
    EXPECT_NE(refused.err.find(message), std::string::npos) << refused.err;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
    EXPECT_FALSE(fs::exists(dir + "/bad")) << "nothing written";
  }
}

// The scene evaluation (tools/paper/evaluate_scenes.cpp) on a scene file of one broad-IRF
// letter: its table, JSON and picture, and the verdict the restoration is judged by.
TEST(Cli, EvaluateScenesScoresAScenesFile) {
  const std::string dir = test::scratch_dir("scenes");
  std::ofstream(dir + "/scenes.txt") << "# a comment line\n\nletter L | letter:L,depth=0.6,size=0.5 | gauss:500 | 2e5 | 0.01 | 3\n";
  const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("[1/1] letter L"), std::string::npos) << r.out;
  EXPECT_EQ(test::count_files(dir + "/out"), 3);
  std::ifstream md(dir + "/out/scenes.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  const std::string row = "| letter L | gauss:500 | 32x32, 512 x 16 ps, wall 1 m | 2e5 | 0.01 | ";
  const std::size_t at = table.find(row);
  ASSERT_NE(at, std::string::npos) << table;
  // The ideal-LCT column (LCT of the transients before the IRF and the noise) is the ceiling
  // of any restoration: behind a 500 ps IRF it must lie well above LCT of the capture.
  double ideal_ssim = 0, ideal_psnr = 0, lct_ssim = 0, lct_psnr = 0, gated_ssim = 0, gated_psnr = 0, sbl_ssim = 0, sbl_psnr = 0;
  ASSERT_EQ(std::sscanf(table.c_str() + at + row.size(), "%lf / %lf | %lf / %lf | %lf / %lf | %lf / %lf", &ideal_ssim, &ideal_psnr,
                        &lct_ssim, &lct_psnr, &gated_ssim, &gated_psnr, &sbl_ssim, &sbl_psnr),
            8)
      << table;
  EXPECT_GT(ideal_ssim, lct_ssim + 0.05) << table;
  EXPECT_GT(ideal_psnr, lct_psnr + 1.0) << table;
  EXPECT_NE(table.find("SBL-LCT above LCT in SSIM and PSNR on 1 of 1 scenes"), std::string::npos) << table;
  // gated-LCT (the capture gated, its background removed: the restorations' common input)
  // separates what the restoration adds from what the gating does. Behind a 500 ps IRF the
  // gain must come from undoing the blur, not from the gating.
  EXPECT_GT(sbl_ssim, gated_ssim + 0.03) << table;
  EXPECT_GT(sbl_psnr, gated_psnr + 0.5) << table;
  EXPECT_NE(table.find("(above gated-LCT on 1;"), std::string::npos) << table;
  std::ifstream js(dir + "/out/scenes.json");
  const std::string json((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"LCT\"", "\"SBL-LCT\"", "\"RL-LCT\"", "\"TK-LCT\"", "\"ideal-LCT\"", "\"gated-LCT\"", "\"truth_mean_fwhm_bins\"", "\"mean_abs_shift_bins\"", "\"sbl_lct_beats_lct\": true"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  // The verdict's two halves are counted in the summary as the JSON states them.
  const bool closest = json.find("\"sbl_closest\": true") != std::string::npos;
  const bool narrowest = json.find("\"sbl_narrowest\": true") != std::string::npos;
  EXPECT_NE(json.find(closest ? "\"sbl_closest\": true" : "\"sbl_closest\": false"), std::string::npos) << json;
  EXPECT_NE(json.find(narrowest ? "\"sbl_narrowest\": true" : "\"sbl_narrowest\": false"), std::string::npos) << json;
  const std::string split = "(closest on " + std::to_string(closest ? 1 : 0) + ", narrowest on " + std::to_string(narrowest ? 1 : 0) + ")";
  EXPECT_NE(table.find(split), std::string::npos) << table;
  // So are the two views beside the verdict: widths nearest the truth's, shapes most like it.
  for (const auto& [key, phrase] : {std::pair{"sbl_width_nearest_truth", "(mean |FWHM - the truth's| per pixel) on "},
                                    std::pair{"sbl_shape_nearest_truth", "(mean 1-D SSIM) on "}}) {
    const bool won = json.find("\"" + std::string(key) + "\": true") != std::string::npos;
    EXPECT_NE(json.find("\"" + std::string(key) + (won ? "\": true" : "\": false")), std::string::npos) << key;
    EXPECT_NE(table.find(phrase + std::to_string(won ? 1 : 0)), std::string::npos) << table;
  }
  EXPECT_NE(json.find("\"mean_abs_fwhm_error_bins\""), std::string::npos);
  // The transient cells carry the raw capture's figures, and the FWHM cell the truth's, in brackets.
  EXPECT_NE(table.find("(raw, truth)"), std::string::npos) << table;
  // SBL's convergence: pixels deconvolved on the 32 x 32 scan, those at the iteration cap
  // among them, and the console says so when there are any.
  auto json_number = [&](const std::string& key) {
    const std::size_t k = json.find("\"" + key + "\": ");
    double v = -1;
    if (k != std::string::npos) std::sscanf(json.c_str() + k + key.size() + 4, "%lf", &v);
    return v;
  };
  const double deconvolved = json_number("sbl_pixels_deconvolved"), at_cap = json_number("sbl_pixels_at_iteration_cap");
  EXPECT_GT(deconvolved, 0) << json;
  EXPECT_LE(deconvolved, 32 * 32) << json;
  EXPECT_GE(at_cap, 0) << json;
  EXPECT_LE(at_cap, deconvolved) << json;
  EXPECT_GT(json_number("sbl_mean_iterations"), 1) << json;
  EXPECT_GE(json_number("sbl_pixels_starved"), 0) << json;
  EXPECT_LE(json_number("sbl_pixels_starved"), deconvolved) << "starved pixels are restored pixels: " << json;
  EXPECT_EQ(r.out.find("iteration cap on") != std::string::npos, at_cap > 0) << r.out;
  // The margin over LCT is SBL-LCT's SSIM minus LCT's, and the summary counts the scenes where
  // it reaches the paper's (+0.0431, its F) as the JSON states them.
  auto method_ssim = [&](const std::string& method) {
    const std::size_t k = json.find("\"" + method + "\": {");
    double v = -1;
    const std::size_t s_at = json.find("\"ssim\": ", k);
    if (k != std::string::npos && s_at != std::string::npos) std::sscanf(json.c_str() + s_at + 8, "%lf", &v);
    return v;
  };
  const double margin = json_number("sbl_lct_ssim_margin_over_lct");
  EXPECT_NEAR(margin, method_ssim("SBL-LCT") - method_ssim("LCT"), 1e-9) << json;
  const bool reaches = json.find("\"sbl_lct_reaches_papers_margin\": true") != std::string::npos;
  EXPECT_EQ(reaches, margin >= 0.1471 - 0.1040) << json;
  EXPECT_NE(table.find("by at least the paper's SSIM margin, +0.0431 on its F, on " + std::to_string(reaches ? 1 : 0) + ")"),
            std::string::npos)
      << table;
  // What a perfect restoration would win follows from the JSON's own figures: ideal-LCT against
  // LCT (a 500 ps IRF leaves room for both, and for the paper's margin), and the truth's mean
  // FWHM against RL's and Tikhonov's; the summary counts them and SBL's wins among them.
  auto method_figure = [&](const std::string& method, const std::string& key) {
    const std::size_t k = json.find("\"" + method + "\": {");
    const std::size_t at_key = k == std::string::npos ? k : json.find("\"" + key + "\": ", k);
    double v = -1;
    if (at_key != std::string::npos) std::sscanf(json.c_str() + at_key + key.size() + 4, "%lf", &v);
    return v;
  };
  auto json_flag = [&](const std::string& key) {
    const bool yes = json.find("\"" + key + "\": true") != std::string::npos;
    EXPECT_NE(json.find("\"" + key + (yes ? "\": true" : "\": false")), std::string::npos) << key;
    return yes;
  };
  EXPECT_EQ(json_flag("ideal_lct_beats_lct"), method_figure("ideal-LCT", "ssim") > method_figure("LCT", "ssim") &&
                                                  method_figure("ideal-LCT", "psnr_db") > method_figure("LCT", "psnr_db"));
  EXPECT_TRUE(json_flag("ideal_lct_beats_lct")) << json;
  EXPECT_TRUE(json_flag("ideal_lct_leaves_papers_margin")) << json;
  const bool truth_narrower = json_flag("truth_narrower_than_rl_and_tk");
  EXPECT_EQ(truth_narrower, json_number("truth_mean_fwhm_bins") < std::min(method_figure("RL-LCT", "mean_fwhm_bins"),
                                                                           method_figure("TK-LCT", "mean_fwhm_bins")))
      << json;
  const std::string bound = "ideal-LCT is above LCT in SSIM and PSNR on 1 scenes and SBL-LCT on 1 of them; ideal-LCT leaves "
                            "the paper's margin on 1 and SBL-LCT reaches it on " + std::to_string(reaches ? 1 : 0) +
                            " of them; the truth's transients are narrower than RL's and Tikhonov's on " +
                            std::to_string(truth_narrower ? 1 : 0) + " and SBL's on " +
                            std::to_string(truth_narrower && narrowest ? 1 : 0) + " of them";
  EXPECT_NE(table.find(bound), std::string::npos) << table;
  EXPECT_EQ(table.find("(ideal-LCT not either)"), std::string::npos) << "ideal-LCT lies above LCT here";
  EXPECT_EQ(table.find("(the truth wider than RL's or TK's)") == std::string::npos, truth_narrower) << table;
}

// A scene where no restoration can win the image verdict or "narrowest": the twelfth hold-out
// set's 6 at 0.3 m behind the measured 36 ps IRF. LCT of the capture scores above ideal-LCT
// there (the stray background photons' far field, README), and the truth's transients, a
// letter seen from a wall point over many bins, are wider than RL's and Tikhonov's, which
// are sharper than the truth. The table marks both, and the JSON and the summary count them.
TEST(Cli, EvaluateScenesMarksVerdictsNoRestorationCouldWin) {
  const std::string dir = test::scratch_dir("scenes-bound");
  std::ofstream(dir + "/scenes.txt") << "digit 6 at 0.3 m | letter:6,depth=0.3,size=0.35 | measured | 2e5 | 0.01 | 37\n";
  const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream md(dir + "/out/scenes.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  std::ifstream js(dir + "/out/scenes.json");
  const std::string json((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"ideal_lct_beats_lct\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"ideal_lct_leaves_papers_margin\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"truth_narrower_than_rl_and_tk\": false"), std::string::npos) << json;
  EXPECT_NE(table.find("(ideal-LCT not either)"), std::string::npos) << table;
  EXPECT_NE(table.find("(the truth wider than RL's or TK's)"), std::string::npos) << table;
  EXPECT_NE(table.find("ideal-LCT is above LCT in SSIM and PSNR on 0 scenes and SBL-LCT on 0 of them; ideal-LCT leaves the "
                       "paper's margin on 0 and SBL-LCT reaches it on 0 of them; the truth's transients are narrower than "
                       "RL's and Tikhonov's on 0 and SBL's on 0 of them"),
            std::string::npos)
      << table;
  // nlos_summarise_scenes reads the run back and decides the same verdicts from its figures.
  const auto summary = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/out"});
  ASSERT_EQ(summary.exit_code, 0) << summary.err;
  auto flag = [&](const char* key) { return json.find("\"" + std::string(key) + "\": true") != std::string::npos ? "1" : "0"; };
  const std::string row = std::string("| out | 1 | ") + flag("sbl_lct_beats_lct") + " | ";
  EXPECT_NE(summary.out.find(row), std::string::npos) << summary.out;
  const std::string verdicts = std::string(" | ") + flag("sbl_lct_reaches_papers_margin") + " | " + flag("sbl_closest") + " | " +
                               flag("sbl_narrowest") + " | " + flag("sbl_closest_and_narrowest") + " | " +
                               flag("sbl_width_nearest_truth") + " | " + flag("sbl_shape_nearest_truth") + " | ";
  EXPECT_NE(summary.out.find(verdicts), std::string::npos) << summary.out << json;
  EXPECT_NE(summary.out.find("| behind the measured IRF | 1 | "), std::string::npos) << summary.out;
  EXPECT_NE(summary.out.find("| behind other IRFs | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 |"),
            std::string::npos)
      << summary.out;
}

// nlos_summarise_scenes on hand-written runs whose verdicts are known: a broad-IRF scene SBL
// wins in every respect, and a measured-IRF one where LCT scores above ideal-LCT and the
// truth is wider than RL's and Tikhonov's. One row per run (named by its folder), the totals,
// and the split by IRF; bad runs end in one line and exit 2.
TEST(Cli, SummariseScenesCountsRunsOfTheEvaluation) {
  const std::string dir = test::scratch_dir("summarise");
  auto method = [](double ssim, double psnr, double shift, double fwhm, double fwhm_error, double transient_ssim) {
    char b[256];
    std::snprintf(b, sizeof b,
                  "{\"ssim\": %g, \"psnr_db\": %g, \"mean_abs_shift_bins\": %g, \"mean_fwhm_bins\": %g, "
                  "\"mean_abs_fwhm_error_bins\": %g, \"mean_transient_ssim\": %g}",
                  ssim, psnr, shift, fwhm, fwhm_error, transient_ssim);
    return std::string(b);
  };
  // One scene of a scenes.json: its spec, IRF, the four methods' figures, ideal-LCT, gated-LCT, the truth's FWHM.
  auto scene = [](const std::string& spec, const std::string& irf, const std::array<std::string, 4>& methods, double ideal_ssim,
                  double ideal_psnr, double gated_ssim, double gated_psnr, double truth_fwhm) {
    std::string j = "{\"name\": \"" + spec + "\", \"scene\": \"" + spec + "\", \"photons\": 2e5, \"background_per_bin\": 0.01, \"irf\": \"" + irf + "\"";
    const char* names[] = {"LCT", "SBL-LCT", "RL-LCT", "TK-LCT"};
    for (int k = 0; k < 4; ++k) j += ", \"" + std::string(names[k]) + "\": " + methods[k];
    char tail[256];
    std::snprintf(tail, sizeof tail,
                  ", \"ideal-LCT\": {\"ssim\": %g, \"psnr_db\": %g}, \"gated-LCT\": {\"ssim\": %g, \"psnr_db\": %g}, "
                  "\"truth_mean_fwhm_bins\": %g, \"capture\": {\"bin_ps\": 16}, \"sbl_cpu_seconds_per_pixel\": 0.005}",
                  ideal_ssim, ideal_psnr, gated_ssim, gated_psnr, truth_fwhm);
    return j + tail;
  };
  const std::string won = scene("letter:L,depth=0.6", "gauss:500",
                                {method(0.20, 12, 9, 4, 3, 0.6), method(0.26, 13, 3, 8, 2, 0.9), method(0.25, 12.8, 14, 12, 6, 0.8),
                                 method(0.22, 12.5, 15, 20, 14, 0.7)},
                                0.32, 14, 0.2, 12, 6);
  const std::string bound = scene("letter:6,depth=0.3", "measured",
                                  {method(0.30, 16.5, 3, 8, 3, 0.88), method(0.29, 16.4, 2.0, 8, 3.3, 0.9),
                                   method(0.28, 16, 1.8, 2.3, 2.4, 0.88), method(0.27, 15.9, 2.5, 2.1, 2.6, 0.83)},
                                  0.29, 16.3, 0.28, 16.2, 4.7);
  fs::create_directories(dir + "/setA");
  fs::create_directories(dir + "/setB");
  std::ofstream(dir + "/setA/scenes.json") << "[" << won << ", " << bound << "]\n";
  std::ofstream(dir + "/setB/scenes.json") << "[" << won << "]\n";
  const auto r = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/setA", dir + "/setB/scenes.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Columns: scenes, above LCT, above gated-LCT, paper's margin, closest, narrowest, both, width,
  // shape, RL-LCT or TK-LCT higher, ideal above LCT, SBL there, room for the margin, reached
  // there, the truth narrower, SBL narrowest there.
  for (const char* row : {"| setA | 2 | 1 | 2 | 1 | 1 | 1 | 1 | 1 | 2 | 0 | 1 | 1 | 1 | 1 | 1 | 1 |",
                          "| setB | 1 | 1 | 1 | 1 | 1 | 1 | 1 | 1 | 1 | 0 | 1 | 1 | 1 | 1 | 1 | 1 |",
                          "| all 2 runs | 3 | 2 | 3 | 2 | 2 | 2 | 2 | 2 | 3 | 0 | 2 | 2 | 2 | 2 | 2 | 2 |",
                          "| behind the measured IRF | 1 | 0 | 1 | 0 | 0 | 0 | 0 | 0 | 1 | 0 | 0 | 0 | 0 | 0 | 0 | 0 |",
                          "| behind other IRFs | 2 | 2 | 2 | 2 | 2 | 2 | 2 | 2 | 2 | 0 | 2 | 2 | 2 | 2 | 2 | 2 |"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
  // The paper's Table 2 margins, in ps of the 16 ps bins: the letter's SBL is 11 bins closer
  // than RL (176 ps, the paper's 144 reached, RL's 14 bins leaving room for it) and 4 bins
  // narrower (64 ps, the paper's 55.68 reached, RL 6 bins wider than the truth leaving room;
  // the ratio 1.5, short of 3.74); the 6's SBL is 0.2 bins farther than RL's and 5.9 bins wider
  // than Tikhonov's, with room for neither. Columns: scenes, closest, shift margin reached, room,
  // reached there, median shift margin, narrowest, FWHM margin reached, room, reached there,
  // median FWHM margin, FWHM ratio reached.
  for (const char* row : {"| setA | 2 | 1 | 1 | 1 | 1 | +86 | 1 | 1 | 1 | 1 | -15.2 | 0 |",
                          "| setB | 1 | 1 | 1 | 1 | 1 | +176 | 1 | 1 | 1 | 1 | +64.0 | 0 |",
                          "| all 2 runs | 3 | 2 | 2 | 2 | 2 | +176 | 2 | 2 | 2 | 2 | +64.0 | 0 |",
                          "| behind the measured IRF | 1 | 0 | 0 | 0 | 0 | -3 | 0 | 0 | 0 | 0 | -94.4 | 0 |",
                          "| behind other IRFs | 2 | 2 | 2 | 2 | 2 | +176 | 2 | 2 | 2 | 2 | +64.0 | 0 |"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
  EXPECT_EQ(r.out.find("| regime |"), std::string::npos) << "the regime table only with --by-regime";
  // By regime, every run's scenes together: the letter of both runs is one flat object behind a
  // broad IRF (margin 0.26 - 0.20, half of ideal-LCT's room of 0.12), the 6 behind the measured IRF
  // at 0.01 background (below LCT by 0.01, above gated-LCT by 0.01, no room to share); regimes
  // without scenes are left out.
  const auto regimes = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {"--by-regime", dir + "/setA", dir + "/setB"});
  ASSERT_EQ(regimes.exit_code, 0) << regimes.err;
  for (const char* row : {"| broad or EMG IRF, one flat object | 2 | 2 | +0.060 ... +0.060 | 2 (2) | +0.060 ... +0.060 | 0 | 2 | 2 | 50% ... 50% |",
                          "| measured IRF, background <= 0.1 counts per bin | 1 | 0 | -0.010 ... -0.010 | 0 (0) | +0.010 ... +0.010 | 0 | 0 | 0 | - |"})
    EXPECT_NE(regimes.out.find(row), std::string::npos) << row << "\n" << regimes.out;
  EXPECT_EQ(regimes.out.find("tilted surface"), std::string::npos) << regimes.out;

  std::ofstream(dir + "/broken.json") << "[" << won << ", {\"name\": \"x\"";
  std::ofstream(dir + "/short.json") << "[{\"name\": \"x\", \"irf\": \"measured\"}]";
  std::ofstream(dir + "/empty.json") << "[]";
  // The transient margins are in picoseconds: a scene without its capture's bin width is named.
  std::string no_bin = won;
  no_bin.replace(no_bin.find("\"bin_ps\": 16"), 12, "\"bins\": 512");
  std::ofstream(dir + "/no_bin.json") << "[" << no_bin << "]";
  fs::create_directories(dir + "/no_run");
  for (const auto& [arg, says] : {std::pair{dir + "/absent", "no scenes.json"}, {dir + "/no_run", "no scenes.json in this folder"},
                                  {dir + "/broken.json", "not JSON at line 1"}, {dir + "/short.json", "scene 1: no \"LCT\""},
                                  {dir + "/empty.json", "holds no scene"}, {dir + "/no_bin.json", "scene 1 capture: no \"bin_ps\""}}) {
    const auto bad = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/setA", arg});
    EXPECT_EQ(bad.exit_code, 2) << arg;
    EXPECT_NE(bad.err.find(says), std::string::npos) << bad.err;
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
    EXPECT_TRUE(bad.out.empty()) << "nothing printed before every run was read: " << bad.out;
  }
  // A scene without the fields the regimes need (an older scenes.json) is named under --by-regime.
  std::string old_scene = bound;
  old_scene.erase(old_scene.find("\"scene\""), old_scene.find("\"irf\"") - old_scene.find("\"scene\""));
  std::ofstream(dir + "/old.json") << "[" << old_scene << "]";
  EXPECT_EQ(test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/old.json"}).exit_code, 0) << "the counts need no regime";
  const auto old = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {"--by-regime", dir + "/old.json"});
  EXPECT_EQ(old.exit_code, 2);
  EXPECT_NE(old.err.find("scene 1: --by-regime needs"), std::string::npos) << old.err;
  EXPECT_EQ(test::run_program(NLOS_SUMMARISE_SCENES_EXE, {}).exit_code, 2);
}

// A scene line's optional CAPTURE field simulates another scan grid, bin width, histogram
// length, wall or falloff: the table and the JSON say which, and SBL deconvolves on that grid.
TEST(Cli, EvaluateScenesSimulatesTheCaptureAScenesLineAsks) {
  const std::string dir = test::scratch_dir("scenes-capture");
  std::ofstream(dir + "/scenes.txt")
      << "letter L | letter:L,depth=0.5,size=0.4 | gauss:500 | 1e5 | 0.01 | 3 | grid=16, bins=256, bin_ps=32, wall_width=0.4, falloff=retro\n";
  const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream md(dir + "/out/scenes.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("| letter L | gauss:500 | 16x16, 256 x 32 ps, wall 0.8 m, retro | 1e5 | 0.01 | "), std::string::npos) << table;
  std::ifstream js(dir + "/out/scenes.json");
  const std::string json((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"grid\": 16", "\"bins\": 256", "\"bin_ps\": 32", "\"wall_half_width_m\": 0.4", "\"falloff\": \"retro\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  const std::size_t k = json.find("\"sbl_pixels_deconvolved\": ");
  ASSERT_NE(k, std::string::npos) << json;
  const int deconvolved = std::stoi(json.substr(k + 27));
  EXPECT_GT(deconvolved, 0);
  EXPECT_LE(deconvolved, 16 * 16) << "the 16 x 16 grid, not the default 32 x 32";
  // The paper's Table 2 margins are in picoseconds of this capture's 32 ps bins: SBL's mean
  // |shift| and FWHM under the better of RL's and Tikhonov's, times 32.
  const Json scene = (*nlos::read_json_file(dir + "/out/scenes.json").items())[0];
  auto figure = [&](const char* method, const char* key) { return *scene.find(method)->find(key)->number(); };
  auto best_baseline = [&](const char* key) { return std::min(figure("RL-LCT", key), figure("TK-LCT", key)); };
  const double shift_margin = (best_baseline("mean_abs_shift_bins") - figure("SBL-LCT", "mean_abs_shift_bins")) * 32;
  const double fwhm_margin = (best_baseline("mean_fwhm_bins") - figure("SBL-LCT", "mean_fwhm_bins")) * 32;
  EXPECT_NEAR(*scene.find("sbl_shift_margin_ps")->number(), shift_margin, 1e-6);
  EXPECT_NEAR(*scene.find("sbl_fwhm_margin_ps")->number(), fwhm_margin, 1e-6);
  EXPECT_NEAR(*scene.find("sbl_fwhm_ratio")->number(), best_baseline("mean_fwhm_bins") / figure("SBL-LCT", "mean_fwhm_bins"), 1e-9);
  EXPECT_EQ(*scene.find("sbl_reaches_papers_shift_margin")->boolean(), shift_margin >= 144);
  EXPECT_EQ(*scene.find("sbl_reaches_papers_fwhm_margin")->boolean(), fwhm_margin >= 55.68);
  EXPECT_EQ(*scene.find("ideal_leaves_papers_shift_margin")->boolean(), best_baseline("mean_abs_shift_bins") * 32 >= 144);
  EXPECT_EQ(*scene.find("ideal_leaves_papers_fwhm_margin")->boolean(),
            (best_baseline("mean_fwhm_bins") - *scene.find("truth_mean_fwhm_bins")->number()) * 32 >= 55.68);
  // --seed-offset draws the same scenes again with every seed moved: another capture.
  const auto again = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/again", "--seed-offset", "2"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  std::ifstream js2(dir + "/again/scenes.json");
  const std::string json2((std::istreambuf_iterator<char>(js2)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"seed\": 3,"), std::string::npos) << json;
  EXPECT_NE(json2.find("\"seed\": 5,"), std::string::npos) << json2;
  const std::size_t lct = json.find("\"LCT\": {"), lct2 = json2.find("\"LCT\": {");
  ASSERT_NE(lct2, std::string::npos);
  EXPECT_NE(json.substr(lct, 60), json2.substr(lct2, 60)) << "another Poisson draw scores otherwise";
  const auto refused = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/bad", "--seed-offset", "-1"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--seed-offset"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir + "/bad"));
}

TEST(Cli, EvaluateScenesRejectsABadScenesFile) {
  const std::string dir = test::scratch_dir("scenes-bad");
  std::ofstream(dir + "/short.txt") << "# header\nletter L | letter:L | gauss:500\n";
  std::ofstream(dir + "/nan.txt") << "letter L | letter:L | gauss:500 | many | 0.01\n";
  std::ofstream(dir + "/typo.txt") << "letter L | letter:L | gauss:500 | 2e5 | 0.01\nbad | letter:L,dpth=1 | gauss:500 | 2e5 | 0.01\n";
  // A missing mask is found before the first scene runs, not when its own scene comes.
  std::ofstream(dir + "/mask.txt") << "letter L | letter:L | gauss:500 | 2e5 | 0.01\nring | mask:no_such_ring.png | gauss:500 | 2e5 | 0.01\n";
  std::ofstream(dir + "/grid.txt") << "letter L | letter:L | gauss:500 | 2e5 | 0.01 | 1 | grid=6\n";
  std::ofstream(dir + "/key.txt") << "letter L | letter:L | gauss:500 | 2e5 | 0.01 | 1 | gird=64\n";
  std::ofstream(dir + "/bin.txt") << "letter L | letter:L | gauss:500 | 2e5 | 0.01 | | bin_ps=16ps\n";
  std::ofstream(dir + "/falloff.txt") << "letter L | letter:L | gauss:500 | 2e5 | 0.01 | 1 | falloff=shiny\n";
  const struct {
    std::string file, message;
  } cases[] = {{dir + "/short.txt", "short.txt:2: expected NAME | SCENE | IRF | PHOTONS | BACKGROUND"},
               {dir + "/nan.txt", "must be numbers"},
               {dir + "/typo.txt", "typo.txt:2: --scene: unknown key 'dpth'"},
               {dir + "/mask.txt", "mask.txt:2: " + dir + "/no_such_ring.png: not a readable PNG"},
               {dir + "/missing.txt", "cannot open the scene file"},
               {dir + "/grid.txt", "grid.txt:1: CAPTURE: grid must be a whole number from 8 to 128, got '6'"},
               {dir + "/key.txt", "key.txt:1: CAPTURE: unknown key 'gird'"},
               {dir + "/bin.txt", "bin.txt:1: CAPTURE: bin_ps expects a number, got '16ps'"},
               {dir + "/falloff.txt", "falloff.txt:1: CAPTURE: falloff must be diffuse or retro, got 'shiny'"}};
  for (const auto& c : cases) {
    const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", c.file, "--out", dir + "/out"});
    EXPECT_EQ(r.exit_code, 2) << c.file;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const auto flag = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--first", "two", "--out", dir + "/out"});
  EXPECT_EQ(flag.exit_code, 2);
  EXPECT_NE(flag.err.find("--first expects"), std::string::npos) << flag.err;
  const auto radius = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--sbl-neighbours", "-1", "--out", dir + "/out"});
  EXPECT_EQ(radius.exit_code, 2);
  EXPECT_NE(radius.err.find("--sbl-neighbours expects"), std::string::npos) << radius.err;
  // Numbers are parsed whole: a typo must not run the minutes of a scene file with a 0.
  const auto coupling = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--sbl-coupling", "8x", "--out", dir + "/out"});
  EXPECT_EQ(coupling.exit_code, 2);
  EXPECT_NE(coupling.err.find("--sbl-coupling expects a number, got '8x'"), std::string::npos) << coupling.err;
  const auto unknown = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--sbl-couplng", "8", "--out", dir + "/out"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown flag --sbl-couplng"), std::string::npos) << unknown.err;
  const auto prune = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--sbl-prune", "2", "--out", dir + "/out"});
  EXPECT_EQ(prune.exit_code, 2);
  EXPECT_NE(prune.err.find("--sbl-prune expects"), std::string::npos) << prune.err;
  const auto beam = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--sbl-beam", "-0.5", "--out", dir + "/out"});
  EXPECT_EQ(beam.exit_code, 2);
  EXPECT_NE(beam.err.find("--sbl-beam"), std::string::npos) << beam.err;
  const auto model_error = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--sbl-model-error", "1", "--out", dir + "/out"});
  EXPECT_EQ(model_error.exit_code, 2);
  EXPECT_NE(model_error.err.find("--sbl-model-error expects a fraction"), std::string::npos) << model_error.err;
  const auto residual = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--sbl-residual", "yes", "--out", dir + "/out"});
  EXPECT_EQ(residual.exit_code, 2);
  EXPECT_NE(residual.err.find("--sbl-residual expects on or off"), std::string::npos) << residual.err;
  EXPECT_EQ(test::count_files(dir + "/out"), 0) << "nothing written on bad input";
}

// Every scene set the README reports on is valid as shipped (--check reads every line, its
// mask files and IRFs, and runs nothing), and a mask or IRF file named in a scene file is
// found beside the file whatever the working directory.
TEST(Cli, ShippedSceneFilesAreValid) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(NLOS_SOURCE_DIR) + "/assets/scenes")) {
    if (entry.path().extension() != ".txt") continue;
    ++files;
    const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", entry.path().string(), "--check"});
    EXPECT_EQ(r.exit_code, 0) << entry.path() << ": " << r.err;
    EXPECT_NE(r.out.find("every line valid"), std::string::npos) << r.out;
  }
  EXPECT_GE(files, 10);
  const std::string dir = test::scratch_dir("scenes-mask");
  std::filesystem::copy_file(std::string(NLOS_SOURCE_DIR) + "/assets/masks/ring.png", dir + "/ring.png",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(std::string(NLOS_SOURCE_DIR) + "/assets/spad_jitter_4ps_system.mat", dir + "/irf.mat",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir + "/ring.txt") << "ring | mask:ring.png,depth=0.6,size=0.5 | irf.mat | 2e5 | 0.01\n";
  const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/ring.txt", "--check"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(": 1 scene, every line valid"), std::string::npos) << r.out;
}

// The paper reproduction's flags (its run itself is the README's, 30 s): numbers parsed whole,
// unknown flags refused, one line, exit 2, nothing written.
TEST(Cli, ReproducePaperRejectsBadFlags) {
  const std::string dir = test::scratch_dir("paper-bad");
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {{{"--photons", "2e5x"}, "--photons expects a number, got '2e5x'"},
               {{"--photons", "0"}, "--photons must be > 0"},
               {{"--background", "-1"}, "--background must be >= 0"},
               {{"--photon", "2e5"}, "unknown flag --photon"},
               {{"E"}, "unexpected argument 'E'"}};
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--out", dir + "/out"});
    const auto r = test::run_program(NLOS_REPRODUCE_PAPER_EXE, args);
    EXPECT_EQ(r.exit_code, 2) << c.message;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

// The benchmarks check their flags like nlos: a typo ends in one line and exit 2 before any
// timing starts.
TEST(Cli, BenchmarksRejectBadFlags) {
  std::vector<std::string> exes;
  std::stringstream list(NLOS_BENCH_EXES);
  for (std::string exe; std::getline(list, exe, '|');) exes.push_back(exe);  // '|': CMake splits definitions at ';'
  ASSERT_EQ(exes.size(), 3u);
  for (const std::string& exe : exes) {
    const auto r = test::run_program(exe, {"--threds", "2"});
    EXPECT_EQ(r.exit_code, 2) << exe;
    EXPECT_NE(r.err.find("unknown flag --threds"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const auto repeats = test::run_program(exes[0], {"--repeats", "3x"});
  EXPECT_EQ(repeats.exit_code, 2);
  EXPECT_NE(repeats.err.find("--repeats expects an integer, got '3x'"), std::string::npos) << repeats.err;
  const auto threads = test::run_program(exes[1], {"--threads", "0"});
  EXPECT_EQ(threads.exit_code, 2);
  EXPECT_NE(threads.err.find("--threads must be >= 1"), std::string::npos) << threads.err;
  const auto too_many = test::run_program(exes[1], {"--threads", "5000"});
  EXPECT_EQ(too_many.exit_code, 2);
  EXPECT_NE(too_many.err.find("--threads must be at most 1024"), std::string::npos) << too_many.err;
}

// ---- bad input: one line, exit 2, nothing written ------------------------------------------

struct BadCase {
  std::string name;
  std::vector<std::string> args;  // "{dir}" is replaced by a scratch folder
  std::string expect_in_message;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, OneLineExitTwoNoOutput) {
  const BadCase& c = GetParam();
  const std::string dir = test::scratch_dir("bad");
  // Files the cases refer to.
  {
    std::ofstream(dir + "/junk.bin", std::ios::binary) << std::string("\x01\x02\xff\xfe\x00\x10", 6);
    MatFile::write(dir + "/only_width.mat", {{"width", NumericArray{{1, 1}, {0.35}}}}, false);
    MatFile::write(dir + "/no_width.mat", {{"rect_data", NumericArray{{2, 2, 4}, std::vector<double>(16, 1)}}}, false);
    MatFile::write(dir + "/zero_width.mat",
                   {{"rect_data", NumericArray{{2, 2, 4}, std::vector<double>(16, 1)}}, {"width", NumericArray{{1, 1}, {0.0}}}},
                   false);
    MatFile::write(dir + "/rank2.mat",
                   {{"rect_data", NumericArray{{4, 4}, std::vector<double>(16, 1)}}, {"width", NumericArray{{1, 1}, {0.3}}}},
                   false);
    std::vector<float> cube(4 * 4 * 8, 1.0f);
    cube[17] = std::numeric_limits<float>::quiet_NaN();
    write_npy_f32(dir + "/nan.npy", {4, 4, 8}, cube.data());
    cube[17] = std::numeric_limits<float>::infinity();
    write_npy_f32(dir + "/inf.npy", {4, 4, 8}, cube.data());
    std::fill(cube.begin(), cube.end(), 0.0f);
    write_npy_f32(dir + "/zeros.npy", {4, 4, 8}, cube.data());
    write_npy_f32(dir + "/empty.npy", {0, 4, 8}, cube.data());
    cube[3] = 1.0f;
    write_npy_f32(dir + "/ok.npy", {4, 4, 8}, cube.data());
    std::ofstream(dir + "/a_file") << "x";
    std::ofstream(dir + "/coarse_irf.csv") << "0,1\n64e-12,3\n128e-12,1\n";
  }
  std::vector<std::string> args;
  for (std::string a : c.args) {
    for (std::size_t p; (p = a.find("{dir}")) != std::string::npos;) a.replace(p, 5, dir);
    args.push_back(a);
  }
  const int files_before = test::count_files(dir);
  const auto r = run_nlos(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("nlos: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(c.expect_in_message), std::string::npos) << r.err;
  EXPECT_EQ(test::count_files(dir), files_before) << "no output may be written";
  EXPECT_FALSE(fs::exists(dir + "/out")) << "the output folder must not be left behind";
}

const std::vector<std::string> kNpyFlags = {"--bin-ps", "16", "--wall-width", "0.5"};

std::vector<std::string> rec(std::vector<std::string> a, bool npy_flags = false) {
  std::vector<std::string> v = {"reconstruct"};
  v.insert(v.end(), a.begin(), a.end());
  if (npy_flags) v.insert(v.end(), kNpyFlags.begin(), kNpyFlags.end());
  return v;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadInput,
    ::testing::Values(
        BadCase{"MissingFile", rec({"{dir}/nope.mat", "--out", "{dir}/out"}), "no such file"},
        BadCase{"UnknownFormat", rec({"{dir}/junk.bin", "--out", "{dir}/out"}), "unknown file format"},
        BadCase{"UnknownFormatName", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--format", "tiff"}, true), "unknown --format"},
        BadCase{"MissingRectData", rec({"{dir}/only_width.mat", "--out", "{dir}/out"}), "rect_data"},
        BadCase{"MissingWidth", rec({"{dir}/no_width.mat", "--out", "{dir}/out"}), "no variable 'width'"},
        BadCase{"ZeroWallWidthInFile", rec({"{dir}/zero_width.mat", "--out", "{dir}/out"}), "wall half-width must be > 0"},
        BadCase{"ZeroWallWidthFlag", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--bin-ps", "16", "--wall-width", "0"}), "--wall-width must be > 0"},
        BadCase{"WrongRank", rec({"{dir}/rank2.mat", "--out", "{dir}/out"}), "rank 2"},
        BadCase{"NaN", rec({"{dir}/nan.npy", "--out", "{dir}/out"}, true), "NaN"},
        BadCase{"Inf", rec({"{dir}/inf.npy", "--out", "{dir}/out"}, true), "Inf"},
        BadCase{"EmptyCube", rec({"{dir}/empty.npy", "--out", "{dir}/out"}, true), "empty cube"},
        BadCase{"AllZeroCube", rec({"{dir}/zeros.npy", "--out", "{dir}/out"}, true), "no photon counts"},
        BadCase{"ZeroBinWidth", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--bin-ps", "0", "--wall-width", "0.5"}), "--bin-ps must be > 0"},
        BadCase{"NegativeBinWidth", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--bin-ps", "-4", "--wall-width", "0.5"}), "--bin-ps must be > 0"},
        BadCase{"NpyWithoutBinWidth", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--wall-width", "0.5"}), "--bin-ps"},
        BadCase{"OutputUnderAFile", rec({"{dir}/ok.npy", "--out", "{dir}/a_file/out"}, true), "cannot create output folder"},
        BadCase{"OutputIsAFile", rec({"{dir}/ok.npy", "--out", "{dir}/a_file"}, true), "not a folder"},
        BadCase{"OutputNotCreatable", rec({"{dir}/ok.npy", "--out", "/proc/nlos-out"}, true), "cannot create output folder"},
        BadCase{"TrimEverything", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--trim-bins", "8"}, true), "zeroes every time bin"},
        BadCase{"TofForANonFkCapture", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--tof", "{dir}/ok.npy"}, true), "f-k layout captures only"},
        BadCase{"NegativeDepthCrop", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--zmin", "-0.2"}, true), "--zmin must be >= 0"},
        BadCase{"BadMethod", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--method", "fbp"}, true), "unknown --method"},
        BadCase{"BadBinning", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--binning", "3"}, true), "power of two"},
        BadCase{"TooManyThreads", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--threads", "100000"}, true), "--threads must be at most 1024"},
        BadCase{"NoOut", rec({"{dir}/ok.npy"}, true), "--out"},
        BadCase{"UnknownFlag", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--frobnicate"}, true), "unknown flag"},
        BadCase{"UnknownDeconv", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "wiener"}, true), "unknown --deconv"},
        BadCase{"BadIrfSpec", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "sbl", "--irf", "gauss:-3"}, true), "positive number"},
        BadCase{"HugeIrfSpec", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "sbl", "--irf", "gauss:1e9"}, true), "longer than a synthetic IRF may be"},
        BadCase{"MissingIrfFile", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "sbl", "--irf", "{dir}/no_irf.csv"}, true), "no such file"},
        BadCase{"MismatchedIrfBinWidth", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "rl", "--irf", "{dir}/coarse_irf.csv"}, true), "mismatched bin width"},
        BadCase{"WindowOutOfRange", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "sbl", "--irf", "gauss:16", "--window", "4:100"}, true), "ends past"},
        BadCase{"OverlappingWindows", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "sbl", "--irf", "gauss:16", "--window", "1:3,2:3"}, true), "overlaps"},
        BadCase{"BadWindowSyntax", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "sbl", "--window", "4-100"}, true), "START:LEN"},
        BadCase{"DeconvNone", {"deconv", "{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "none", "--bin-ps", "16", "--wall-width", "0.5"}, "needs --deconv"},
        BadCase{"DeconvPixelOutside", {"deconv", "{dir}/ok.npy", "--out", "{dir}/out", "--irf", "gauss:16", "--pixels", "9,9", "--bin-ps", "16", "--wall-width", "0.5"}, "outside"},
        BadCase{"SimulateNoScene", {"simulate", "--out", "{dir}/out/s.mat"}, "--scene"},
        BadCase{"SimulateBadScene", {"simulate", "--scene", "cube,depth=1", "--out", "{dir}/out/s.mat"}, "unknown object"},
        BadCase{"SimulateOutOfRange", {"simulate", "--scene", "letter:E,depth=9", "--irf", "none", "--out", "{dir}/out/s.mat"}, "beyond the histogram"},
        BadCase{"SimulateNotAMatFile", {"simulate", "--scene", "letter:E", "--out", "{dir}/out/s.txt"}, "give DIR/NAME.mat"},
        BadCase{"SimulateTrailingPlus", {"simulate", "--scene", "letter:E+", "--out", "{dir}/out/s.mat"}, "empty object"},
        BadCase{"SimulateTiltedAway", {"simulate", "--scene", "plane,tilt_x=95", "--out", "{dir}/out/s.mat"}, "between -90 and 90"},
        BadCase{"SimulateTooManyPhotons", {"simulate", "--scene", "letter:E", "--photons", "1e30", "--out", "{dir}/out/s.mat"}, "at most 1e15"},
        BadCase{"SimulateTooMuchBackground", {"simulate", "--scene", "letter:E", "--background", "1e20", "--out", "{dir}/out/s.mat"}, "at most 1e12"},
        BadCase{"MetricsNothing", {"metrics"}, "nothing to score"},
        BadCase{"MetricsNaNCube", {"metrics", "--truth-cube", "{dir}/ok.npy", "--cube", "a={dir}/nan.npy"}, "NaN"},
        BadCase{"MetricsInfVolume", {"metrics", "--volume", "a={dir}/inf.npy"}, "Inf"},
        BadCase{"MetricsWindowPastTheEnd", {"metrics", "--cube", "a={dir}/ok.npy", "--window", "4:100"}, "ends past"},
        BadCase{"MetricsBadVolume", {"metrics", "--volume", "{dir}/ok.npy"}, "NAME=PATH"},
        BadCase{"MetricsBrightestWithoutTruth", {"metrics", "--cube", "a={dir}/ok.npy", "--brightest", "4"}, "--truth-cube"},
        BadCase{"InfoMissingFile", {"info", "{dir}/nope.mat"}, "no such file"},
        BadCase{"UnknownCommand", {"render"}, "unknown command"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

}  // namespace
}  // namespace nlos
