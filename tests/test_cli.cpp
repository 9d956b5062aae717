// The nlos program as a user meets it: help, info, a small reconstruction, the simulate ->
// deconv -> reconstruct -> metrics workflow, and every kind of bad input giving one line on
// stderr, exit status 2 and no output files. SBL's flags are in test_cli_sbl, the evaluation
// tools (scene evaluation, summary, paper reproduction, benchmarks) in test_cli_evaluation.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "io/json_reader.hpp"
#include "io/mat_file.hpp"
#include "metrics/metrics.hpp"
#include "io/npy.hpp"
#include "sim/confocal_forward.hpp"
#include "cli_captures.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {
namespace fs = std::filesystem;
using test::run_nlos;
using test::simulated_capture;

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

// --snr auto: the constant chosen by GCV is reported with every candidate's score, and a run
// given that constant reconstructs the same volume.
TEST(Cli, SnrAutoChoosesTheWienerConstantAndReportsIt) {
  const std::string dir = test::scratch_dir("snr_auto");
  const std::string input = small_npy_capture(dir);
  const std::vector<std::string> common = {"--bin-ps", "16", "--wall-width", "0.5", "--backend", "cpu"};
  std::vector<std::string> args = {"reconstruct", input, "--out", dir + "/auto", "--snr", "auto"};
  args.insert(args.end(), common.begin(), common.end());
  const auto r = run_nlos(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("LCT Wiener constant chosen by GCV: snr "), std::string::npos) << r.out;
  const Json report = read_json_file(dir + "/auto/report.json");
  const Json& params = *report.find("parameters");
  EXPECT_EQ(*params.find("snr_chosen_by")->text(), "gcv");
  const Json& gcv = *params.find("snr_gcv");
  const double chosen = *params.find("snr")->number();
  EXPECT_EQ(*gcv.find("chosen")->number(), chosen);
  const Json::Array& candidates = *gcv.find("candidates")->items();
  const Json::Array& scores = *gcv.find("score_over_best")->items();
  ASSERT_EQ(candidates.size(), 49u);
  ASSERT_EQ(scores.size(), candidates.size());
  for (std::size_t k = 0; k < scores.size(); ++k) {
    EXPECT_GE(*scores[k].number(), 1.0) << k;
    if (*candidates[k].number() == chosen) {
      EXPECT_EQ(*scores[k].number(), 1.0);
    }
  }
  args = {"reconstruct", input, "--out", dir + "/fixed", "--snr", std::to_string(chosen), "--quiet"};
  args.insert(args.end(), common.begin(), common.end());
  ASSERT_EQ(run_nlos(args).exit_code, 0);
  const NpyArray automatic = read_npy(dir + "/auto/volume.npy"), fixed = read_npy(dir + "/fixed/volume.npy");
  const std::vector<float> automatic_f(automatic.values.begin(), automatic.values.end());
  EXPECT_LE(relative_l2(automatic_f, fixed.values), 1e-5);
  EXPECT_EQ(*read_json_file(dir + "/fixed/report.json").find("parameters")->find("snr_chosen_by")->text(), "flag");
}

// Without --snr, LCT behind a restoration takes GCV's constant on the restored cube convolved
// with the IRF, never below the reference's: on the measured data_s_u (retroreflective, the
// reference's 0.8) GCV's best for the Tikhonov-restored cube lies below 0.8 and is raised to
// it, so the volume is --snr reference's; on a simulated diffuse letter behind a broad IRF
// GCV's best lies above the reference's 0.08 and the volume is --snr auto's. --snr reference
// keeps the reference's constant, and without a restoration the default is unchanged.
TEST(Cli, BehindARestorationTheConstantIsGcvsAtLeastTheReferences) {
  const std::string dir = test::scratch_dir("snr_restored_default");
  const std::string measured = std::string(NLOS_SOURCE_DIR) + "/assets/data_s_u.mat";
  auto reconstruct = [&](const std::string& input, const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args = {"reconstruct", input, "--deconv", "tikhonov", "--out", dir + "/" + name, "--backend", "cpu"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_nlos(args);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    return r;
  };
  auto params_of = [&](const std::string& name) { return *read_json_file(dir + "/" + name + "/report.json").find("parameters"); };
  auto volume_of = [&](const std::string& name) { return read_npy(dir + "/" + name + "/volume.npy").values; };

  const auto raised = reconstruct(measured, "measured_default", {});
  EXPECT_NE(raised.out.find("raised to the reference's constant (give --snr auto for GCV's own)"), std::string::npos) << raised.out;
  const Json p = params_of("measured_default");
  EXPECT_EQ(*p.find("snr_chosen_by")->text(), "gcv_at_least_reference");
  EXPECT_EQ(*p.find("snr")->number(), 0.8);
  const Json& gcv = *p.find("snr_gcv");
  EXPECT_EQ(*gcv.find("floor")->number(), 0.8);
  EXPECT_TRUE(*gcv.find("raised_to_floor")->boolean());
  EXPECT_LT(*gcv.find("best_candidate")->number(), 0.8);
  reconstruct(measured, "measured_reference", {"--snr", "reference", "--quiet"});
  const Json pr = params_of("measured_reference");
  EXPECT_EQ(*pr.find("snr_chosen_by")->text(), "reference");
  EXPECT_EQ(*pr.find("snr")->number(), 0.8);
  EXPECT_EQ(pr.find("snr_gcv"), nullptr);
  EXPECT_EQ(volume_of("measured_default"), volume_of("measured_reference"));

  const auto sim = run_nlos({"simulate", "--scene", "letter:L,depth=0.5,size=0.4", "--grid", "16", "--bins", "256", "--bin-ps",
                             "32", "--irf", "gauss:500", "--photons", "1e5", "--seed", "3", "--out", dir + "/l.mat", "--quiet"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  reconstruct(dir + "/l.mat", "diffuse_default", {"--diffuse", "--irf", "gauss:500", "--quiet"});
  reconstruct(dir + "/l.mat", "diffuse_auto", {"--diffuse", "--irf", "gauss:500", "--snr", "auto", "--quiet"});
  const Json pd = params_of("diffuse_default"), pa = params_of("diffuse_auto");
  EXPECT_FALSE(*pd.find("snr_gcv")->find("raised_to_floor")->boolean());
  EXPECT_GT(*pd.find("snr")->number(), 0.08);
  EXPECT_EQ(*pd.find("snr")->number(), *pa.find("snr")->number());
  EXPECT_EQ(*pa.find("snr_chosen_by")->text(), "gcv");
  EXPECT_EQ(pa.find("snr_gcv")->find("floor")->number(), nullptr) << "--snr auto has no floor";
  EXPECT_EQ(volume_of("diffuse_default"), volume_of("diffuse_auto"));

  const auto plain = run_nlos({"reconstruct", dir + "/l.mat", "--diffuse", "--out", dir + "/plain", "--quiet"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(*params_of("plain").find("snr_chosen_by")->text(), "default");
  EXPECT_EQ(*params_of("plain").find("snr")->number(), 0.08);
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

TEST(Cli, SimulateWritesCaptureAndGroundTruth) {
  const std::string dir = test::scratch_dir("sim");
  simulated_capture(dir);
  for (const char* f : {"t.mat", "t_clean.npy", "t_impulse.npy", "t_albedo.npy", "t_albedo.png", "t_depth.npy",
                        "t_depth.png", "t_irf.csv", "t_scene.json"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  EXPECT_EQ(test::count_files(dir), 9);
  std::ifstream scene_json(dir + "/t_scene.json");
  const std::string scene((std::istreambuf_iterator<char>(scene_json)), std::istreambuf_iterator<char>());
  EXPECT_NE(scene.find("\"surface_step\": \"auto\""), std::string::npos) << scene;
  EXPECT_NE(scene.find("\"surface_step_mm\": 1.2"), std::string::npos) << "c dt / 4 at 16 ps: " << scene;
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
  ASSERT_EQ(status.shape, (std::vector<std::size_t>{16, 16, 8}));
  const std::size_t c = status.shape[2];
  std::vector<int> per_state(5, 0);
  std::vector<double> fits;  // the last channel: the fit's reduced chi-square where assessed
  for (std::size_t p = 0; p < 256; ++p) {
    const double state = status.values[p * c], iterations = status.values[p * c + 1];
    const double fit = status.values[p * c + 7];
    if (state == 0) {
      EXPECT_EQ(fit, 0.0) << "an empty pixel has no fit, pixel " << p;
    }
    if (fit > 0) fits.push_back(fit);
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
  // The report's fit summary is that of the status channel: as many pixels, the same median
  // (the nearest rank), and SBL explains this capture's counts to the photon noise.
  const auto fit_at = report.find("\"fit_reduced_chi2\"");
  ASSERT_NE(fit_at, std::string::npos) << report;
  EXPECT_EQ(reported("pixels_assessed"), static_cast<int>(fits.size()));
  ASSERT_GT(fits.size(), 20u);
  std::sort(fits.begin(), fits.end());
  const double median = fits[static_cast<std::size_t>(0.5 * (fits.size() - 1) + 0.5)];
  const auto median_at = report.find("\"median\": ", fit_at);
  ASSERT_NE(median_at, std::string::npos);
  EXPECT_NEAR(std::stod(report.substr(median_at + 10)), median, 1e-5 * median);
  EXPECT_GT(median, 0.6);
  EXPECT_LT(median, 1.5);
  EXPECT_NE(dec.out.find("fit reduced chi2 median"), std::string::npos) << dec.out;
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

// The restoration across pixels: every pixel with an echo restored at once, each taking the
// volume's iterations; its settings and the light-cone weighting in the report, the
// iterations in the progress lines, and a picture through nlos reconstruct.
TEST(Cli, VolumeEmRestoresEveryPixelAtOnceAndReportsItsIterations) {
  const std::string dir = test::scratch_dir("volume_em");
  const std::string capture = simulated_capture(dir);
  const auto dec = run_nlos({"deconv", capture, "--deconv", "volume-em", "--diffuse", "--em-iterations", "20",
                             "--em-tolerance", "0", "--irf", dir + "/t_irf.csv", "--out", dir + "/dec"});
  ASSERT_EQ(dec.exit_code, 0) << dec.err;
  EXPECT_NE(dec.out.find("volume-em: 20/20 iterations"), std::string::npos) << dec.out;
  EXPECT_EQ(read_npy(dir + "/dec/restored.npy").shape, (std::vector<std::size_t>{16, 16, 256}));
  std::ifstream rep(dir + "/dec/report.json");
  const std::string report((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"method\": \"volume-em\"", "\"support_fraction\": 0.1", "\"weighting\": \"t4\"",
                          "\"max_iterations\": 20", "volume EM: 20 iterations"})
    EXPECT_NE(report.find(key), std::string::npos) << key << "\n" << report;
  const NpyArray status = read_npy(dir + "/dec/status.npy");
  int restored = 0;
  for (std::size_t p = 0; p < 256; ++p) {
    const double state = status.values[p * 8], iterations = status.values[p * 8 + 1];
    if (state == 0) continue;
    ++restored;
    EXPECT_EQ(state, 2.0) << "at the cap of 20 with no tolerance, pixel " << p;
    EXPECT_EQ(iterations, 20.0) << "pixel " << p;
  }
  EXPECT_GT(restored, 0);
  // nlos reconstruct fits with its own weighting: t^2 without --diffuse.
  const auto rec = run_nlos({"reconstruct", capture, "--deconv", "volume-em", "--em-iterations", "5", "--irf",
                             dir + "/t_irf.csv", "--out", dir + "/rec"});
  ASSERT_EQ(rec.exit_code, 0) << rec.err;
  EXPECT_TRUE(fs::exists(dir + "/rec/front.png"));
  std::ifstream rrep(dir + "/rec/report.json");
  const std::string rreport((std::istreambuf_iterator<char>(rrep)), std::istreambuf_iterator<char>());
  const std::size_t restoration_at = rreport.find("\"deconvolution\": {");
  ASSERT_NE(restoration_at, std::string::npos) << rreport;
  const std::string restoration = rreport.substr(restoration_at, rreport.find("\"pixels\"", restoration_at) - restoration_at);
  EXPECT_NE(restoration.find("\"weighting\": \"t2\""), std::string::npos) << restoration;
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
        BadCase{"SnrAutoWithFk", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--method", "fk", "--snr", "auto"}, true), "not with --method fk"},
        BadCase{"SnrAutoWithBackprojection", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--backprojection", "--snr", "auto"}, true), "not with --backprojection"},
        BadCase{"SnrNeitherNumberNorAuto", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--snr", "best"}, true), "--snr"},
        BadCase{"BadMethod", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--method", "fbp"}, true), "unknown --method"},
        BadCase{"BadBinning", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--binning", "3"}, true), "power of two"},
        BadCase{"TooManyThreads", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--threads", "100000"}, true), "--threads must be at most 1024"},
        BadCase{"NoOut", rec({"{dir}/ok.npy"}, true), "--out"},
        BadCase{"UnknownFlag", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--frobnicate"}, true), "unknown flag"},
        BadCase{"UnknownDeconv", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "wiener"}, true), "unknown --deconv"},
        BadCase{"VolumeEmSupportAtOne", rec({"{dir}/ok.npy", "--out", "{dir}/out", "--deconv", "volume-em", "--irf", "gauss:16", "--em-support", "1"}, true), "--em-support must be below 1"},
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
        BadCase{"SimulateBadSurfaceStep", {"simulate", "--scene", "letter:E", "--surface-step", "fine", "--out", "{dir}/out/s.mat"}, "expected auto, scan or a positive step"},
        BadCase{"SimulateSurfaceStepTooFine", {"simulate", "--scene", "plane,size=0.4", "--surface-step", "0.00001", "--out", "{dir}/out/s.mat"}, "give a larger --surface-step"},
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
