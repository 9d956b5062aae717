// The evaluation tools as a user meets them: nlos_evaluate_scenes on scene files (its table,
// JSON, picture and verdicts, the capture a line asks for, bad files), nlos_summarise_scenes
// on hand-written runs, the shipped scene files' validity, and the flags of
// nlos_reproduce_paper and the benchmarks (one line, exit 2, nothing written).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/json_reader.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {
namespace fs = std::filesystem;
using test::run_nlos;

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
  // The fit to the counts: the truth's own transients explain them to the photon noise, and
  // SBL's at least as well (it follows a little of the noise); the sentence under the table
  // gives both.
  const double truth_fit = json_number("truth_fit_reduced_chi2_median");
  double sbl_fit = -1;
  const std::size_t sbl_at = json.find("\"fit_reduced_chi2_median\": ", json.find("\"SBL-LCT\": {"));
  ASSERT_NE(sbl_at, std::string::npos) << json;
  std::sscanf(json.c_str() + sbl_at + 27, "%lf", &sbl_fit);
  EXPECT_NEAR(truth_fit, 1.0, 0.1) << json;
  EXPECT_GT(sbl_fit, 0.5) << json;
  EXPECT_LE(sbl_fit, truth_fit + 0.02) << json;
  EXPECT_NE(table.find("SBL's at most the truth's on " + std::string(sbl_fit <= truth_fit ? "1" : "0") + " of 1"),
            std::string::npos)
      << table;
  EXPECT_NE(r.out.find("fit to the counts (median reduced chi2): SBL "), std::string::npos) << r.out;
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
  // Sampled at a quarter of the scan step, this near 6 leaves a perfect restoration no win over
  // LCT; sampled as the bins ask ideal-LCT edges above it (0.236 against 0.225).
  std::ofstream(dir + "/scenes.txt") << "digit 6 at 0.3 m | letter:6,depth=0.3,size=0.35 | measured | 2e5 | 0.01 | 37 | surface_step=scan\n";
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
  // Runs that did not record their surface step were simulated at a quarter of the scan step;
  // scenes sampled at two steps do not add up to one count, within a run or across runs.
  EXPECT_NE(r.out.find("Surfaces sampled: at a quarter of the scan step"), std::string::npos) << r.out;
  std::string finer = won;
  finer.replace(finer.find("\"bin_ps\": 16"), 12, "\"bin_ps\": 16, \"surface_step\": \"auto\"");
  fs::create_directories(dir + "/setC");
  std::ofstream(dir + "/setC/scenes.json") << "[" << finer << "]\n";
  const auto alone = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/setC"});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_NE(alone.out.find("Surfaces sampled: at the finer of a quarter of the scan step and c dt / 4"), std::string::npos) << alone.out;
  const auto across = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/setA", dir + "/setC"});
  EXPECT_EQ(across.exit_code, 2);
  EXPECT_NE(across.err.find("sampled the scenes' surfaces differently (--surface-step auto and scan)"), std::string::npos) << across.err;
  std::ofstream(dir + "/mixed_steps.json") << "[" << won << ", " << finer << "]";
  const auto within = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/mixed_steps.json"});
  EXPECT_EQ(within.exit_code, 2);
  EXPECT_NE(within.err.find("scene 2: its surfaces were sampled unlike the first scene's"), std::string::npos) << within.err;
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

// --lct-snr-sweep scores every method again at 1/4, 4, 16 and 64 times the reference's LCT Wiener
// constant (0.08 for a diffuse capture): each method's best SSIM and best PSNR, each at its own
// constant, are at least its reference scores, lie at a constant of the sweep, and behind a
// broad IRF some method is best elsewhere (a sparse restoration and the raw capture differ in
// the regularisation they want). scenes.md counts the verdicts there; without the flag the
// JSON holds no sweep.
TEST(Cli, EvaluateScenesSweepsTheLctWienerConstant) {
  const std::string dir = test::scratch_dir("scenes-sweep");
  std::ofstream(dir + "/scenes.txt")
      << "letter L | letter:L,depth=0.5,size=0.4 | gauss:500 | 1e5 | 0.01 | 3 | grid=16, bins=256, bin_ps=32, wall_width=0.4\n";
  const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE,
                                   {"--scenes", dir + "/scenes.txt", "--out", dir + "/out", "--lct-snr-sweep"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json doc = read_json_file(dir + "/out/scenes.json");
  ASSERT_TRUE(doc.items() && doc.items()->size() == 1);
  const Json& scene = (*doc.items())[0];
  int best_elsewhere = 0;
  for (const char* name : {"LCT", "SBL-LCT", "RL-LCT", "TK-LCT"}) {
    const Json* m = scene.find(name);
    ASSERT_TRUE(m) << name;
    const Json* best = m->find("best_wiener");
    ASSERT_TRUE(best) << name;
    const double ssim = *m->find("ssim")->number(), psnr = *m->find("psnr_db")->number();
    const double best_ssim = *best->find("ssim")->number(), best_psnr = *best->find("psnr_db")->number();
    EXPECT_GE(best_ssim, ssim) << name;
    EXPECT_GE(best_psnr, psnr) << name;
    for (const char* at : {"ssim_snr", "psnr_snr"}) {
      const double snr = *best->find(at)->number();
      const bool in_sweep = std::abs(snr - 0.02) < 1e-9 || std::abs(snr - 0.08) < 1e-9 || std::abs(snr - 0.32) < 1e-9 ||
                            std::abs(snr - 1.28) < 1e-9 || std::abs(snr - 5.12) < 1e-9;
      EXPECT_TRUE(in_sweep) << name << " " << at << " " << snr;
      best_elsewhere += std::abs(snr - 0.08) > 1e-9;
    }
    if (std::abs(*best->find("ssim_snr")->number() - 0.08) < 1e-9) {
      EXPECT_EQ(best_ssim, ssim) << name << ": the reference's own";
    }
  }
  EXPECT_GT(best_elsewhere, 0) << "behind a broad IRF some method is best at another constant";
  // ideal-LCT (the transients before the IRF and the noise) is swept beside them.
  const Json* ideal_best = scene.find("ideal-LCT")->find("best_wiener");
  ASSERT_TRUE(ideal_best);
  EXPECT_GE(*ideal_best->find("ssim")->number(), *scene.find("ideal-LCT")->find("ssim")->number());
  EXPECT_GE(*ideal_best->find("psnr_db")->number(), *scene.find("ideal-LCT")->find("psnr_db")->number());
  std::ifstream md(dir + "/out/scenes.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("Every method at its best LCT Wiener constant (1/4, 1, 4, 16 and 64 times the reference's"), std::string::npos)
      << table;
  const auto plain = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/plain"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  std::ifstream js(dir + "/plain/scenes.json");
  const std::string json((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_EQ(json.find("best_wiener"), std::string::npos) << "no sweep without the flag";
}

// --lct-snr auto: every LCT of a scene at the constant GCV chooses for its cube, a
// restoration's from it convolved with the IRF, as nlos reconstruct --snr auto does. Each
// constant is one of the candidates, the noise-free cube (ideal-LCT) gets a larger one than
// the capture, the run says so, and the summary names the policy and refuses to add its
// verdicts to those of a run at the reference's constant or of one that scored every cube as
// it is (--lct-snr auto-unconvolved), whose capture and ideal-LCT constants are auto's.
TEST(Cli, EvaluateScenesChoosesEachCubesWienerConstantByGcv) {
  const std::string dir = test::scratch_dir("scenes-gcv");
  std::ofstream(dir + "/scenes.txt")
      << "letter L | letter:L,depth=0.5,size=0.4 | gauss:500 | 1e5 | 0.01 | 3 | grid=16, bins=256, bin_ps=32, wall_width=0.4\n";
  const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE,
                                   {"--scenes", dir + "/scenes.txt", "--out", dir + "/gcv", "--lct-snr", "auto"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("LCT Wiener constants chosen by GCV: LCT "), std::string::npos) << r.out;
  const Json doc = read_json_file(dir + "/gcv/scenes.json");
  ASSERT_TRUE(doc.items() && doc.items()->size() == 1);
  const Json& scene = (*doc.items())[0];
  EXPECT_EQ(*scene.find("lct_wiener")->text(), "gcv_irf_convolved");
  for (const char* name : {"LCT", "SBL-LCT", "RL-LCT", "TK-LCT", "ideal-LCT", "gated-LCT"}) {
    const double snr = *scene.find(name)->find("lct_snr")->number();
    const double half_octaves = 2 * std::log2(snr);
    EXPECT_NEAR(half_octaves, std::round(half_octaves), 1e-9) << name << " " << snr;
    EXPECT_GE(half_octaves, -20.5) << name;
    EXPECT_LE(half_octaves, 28.5) << name;
  }
  EXPECT_GT(*scene.find("ideal-LCT")->find("lct_snr")->number(), *scene.find("LCT")->find("lct_snr")->number());
  std::ifstream md(dir + "/gcv/scenes.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("the Wiener constant chosen for each cube by GCV"), std::string::npos) << table;

  const auto reference = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/ref"});
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const Json ref_doc = read_json_file(dir + "/ref/scenes.json");
  const Json& ref_scene = (*ref_doc.items())[0];
  EXPECT_EQ(*ref_scene.find("lct_wiener")->text(), "reference");
  EXPECT_EQ(*ref_scene.find("LCT")->find("lct_snr")->number(), 0.08);
  const auto alone = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/gcv"});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_NE(alone.out.find("LCT's Wiener constant: chosen for each cube by GCV"), std::string::npos) << alone.out;
  const auto mixed = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/gcv", dir + "/ref"});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("chose LCT's Wiener constant differently"), std::string::npos) << mixed.err;

  const auto unconvolved = test::run_program(
      NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/unconvolved", "--lct-snr", "auto-unconvolved"});
  ASSERT_EQ(unconvolved.exit_code, 0) << unconvolved.err;
  const Json un_doc = read_json_file(dir + "/unconvolved/scenes.json");
  const Json& un_scene = (*un_doc.items())[0];
  EXPECT_EQ(*un_scene.find("lct_wiener")->text(), "gcv");
  for (const char* name : {"LCT", "ideal-LCT", "gated-LCT"})
    EXPECT_EQ(*un_scene.find(name)->find("lct_snr")->number(), *scene.find(name)->find("lct_snr")->number()) << name;
  const auto both_gcv = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/gcv", dir + "/unconvolved"});
  EXPECT_EQ(both_gcv.exit_code, 2);
  EXPECT_NE(both_gcv.err.find("chose LCT's Wiener constant differently"), std::string::npos) << both_gcv.err;

  // --lct-snr restored-auto: the capture's LCTs (LCT, gated-LCT) at the reference's constant,
  // as nlos reconstruct's default, the restorations' and ideal-LCT's as under auto (the same
  // restorations, so the same choices).
  const auto restored_only = test::run_program(
      NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/restored", "--lct-snr", "restored-auto"});
  ASSERT_EQ(restored_only.exit_code, 0) << restored_only.err;
  EXPECT_NE(restored_only.out.find("the restorations' and ideal-LCT's chosen by GCV: LCT 0.08,"), std::string::npos)
      << restored_only.out;
  const Json ra_doc = read_json_file(dir + "/restored/scenes.json");
  const Json& ra_scene = (*ra_doc.items())[0];
  EXPECT_EQ(*ra_scene.find("lct_wiener")->text(), "reference_capture_gcv_restored");
  for (const char* name : {"LCT", "gated-LCT"}) {
    EXPECT_EQ(*ra_scene.find(name)->find("lct_snr")->number(), 0.08) << name;
    EXPECT_EQ(*ra_scene.find(name)->find("ssim")->number(), *ref_scene.find(name)->find("ssim")->number()) << name;
  }
  for (const char* name : {"SBL-LCT", "RL-LCT", "TK-LCT", "ideal-LCT"}) {
    EXPECT_EQ(*ra_scene.find(name)->find("lct_snr")->number(), *scene.find(name)->find("lct_snr")->number()) << name;
    EXPECT_EQ(*ra_scene.find(name)->find("ssim")->number(), *scene.find(name)->find("ssim")->number()) << name;
  }
  const auto with_auto = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/restored", dir + "/gcv"});
  EXPECT_EQ(with_auto.exit_code, 2);
  EXPECT_NE(with_auto.err.find("chose LCT's Wiener constant differently"), std::string::npos) << with_auto.err;
  // --lct-snr shipped, nlos reconstruct's defaults: as restored-auto, each restoration's
  // constant raised to the reference's where GCV's lies below it.
  const auto shipped = test::run_program(
      NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/shipped", "--lct-snr", "shipped"});
  ASSERT_EQ(shipped.exit_code, 0) << shipped.err;
  const Json sh_doc = read_json_file(dir + "/shipped/scenes.json");
  const Json& sh_scene = (*sh_doc.items())[0];
  EXPECT_EQ(*sh_scene.find("lct_wiener")->text(), "shipped");
  for (const char* name : {"LCT", "gated-LCT"}) EXPECT_EQ(*sh_scene.find(name)->find("lct_snr")->number(), 0.08) << name;
  for (const char* name : {"SBL-LCT", "RL-LCT", "TK-LCT"})
    EXPECT_EQ(*sh_scene.find(name)->find("lct_snr")->number(), std::max(0.08, *scene.find(name)->find("lct_snr")->number()))
        << name;
  EXPECT_EQ(*sh_scene.find("ideal-LCT")->find("lct_snr")->number(), *scene.find("ideal-LCT")->find("lct_snr")->number());
  const auto restored_alone = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/restored"});
  ASSERT_EQ(restored_alone.exit_code, 0) << restored_alone.err;
  EXPECT_NE(restored_alone.out.find("LCT's Wiener constant: the capture's at the reference's"), std::string::npos)
      << restored_alone.out;
}

// nlos_summarise_scenes on hand-written swept runs: the image verdicts at the reference's
// constant and with every method at its best, side by side, and a scene swept on some
// methods only refused. The letter's SBL-LCT is above LCT at the reference's (0.26 / 13
// against 0.20 / 12) and at the best (0.27 / 13.5 against LCT's best 0.24 / 12.6), where
// RL-LCT's best (0.28) rises above it; the T's SBL-LCT wins at the reference's but not at
// the best, where LCT reaches 0.27 in SSIM.
TEST(Cli, SummariseScenesCountsTheWienerSweep) {
  const std::string dir = test::scratch_dir("summarise-sweep");
  auto method = [](double ssim, double psnr, double best_ssim, double best_psnr) {
    char b[320];
    std::snprintf(b, sizeof b,
                  "{\"ssim\": %g, \"psnr_db\": %g, \"mean_abs_shift_bins\": 5, \"mean_fwhm_bins\": 8, "
                  "\"mean_abs_fwhm_error_bins\": 3, \"mean_transient_ssim\": 0.8, \"best_wiener\": {\"ssim\": %g, "
                  "\"ssim_snr\": 0.32, \"psnr_db\": %g, \"psnr_snr\": 0.32}}",
                  ssim, psnr, best_ssim, best_psnr);
    return std::string(b);
  };
  // ideal-LCT 0.35 / 15 at the reference's, `ideal_best` its best.
  auto scene = [](const std::string& name, const std::array<std::string, 4>& methods, const std::string& ideal_best) {
    std::string j = "{\"name\": \"" + name + "\", \"irf\": \"gauss:500\"";
    const char* names[] = {"LCT", "SBL-LCT", "RL-LCT", "TK-LCT"};
    for (int k = 0; k < 4; ++k) j += ", \"" + std::string(names[k]) + "\": " + methods[k];
    return j + ", \"ideal-LCT\": {\"ssim\": 0.35, \"psnr_db\": 15, \"best_wiener\": " + ideal_best +
           "}, \"gated-LCT\": {\"ssim\": 0.2, \"psnr_db\": 12}, \"truth_mean_fwhm_bins\": 6, \"capture\": {\"bin_ps\": 16}, "
           "\"sbl_cpu_seconds_per_pixel\": 0.005}";
  };
  const std::string letter = scene("L", {method(0.20, 12, 0.24, 12.6), method(0.26, 13, 0.27, 13.5), method(0.25, 12.8, 0.28, 13.2),
                                         method(0.22, 12.5, 0.23, 12.7)},
                                     "{\"ssim\": 0.36, \"ssim_snr\": 1.28, \"psnr_db\": 15.5, \"psnr_snr\": 1.28}");
  const std::string t = scene("T", {method(0.20, 12, 0.27, 13.4), method(0.25, 13, 0.26, 13.5), method(0.21, 12.1, 0.22, 12.2),
                                    method(0.21, 12.2, 0.22, 12.3)},
                                "{\"ssim\": 0.26, \"ssim_snr\": 0.32, \"psnr_db\": 13.0, \"psnr_snr\": 0.32}");
  fs::create_directories(dir + "/swept");
  std::ofstream(dir + "/swept/scenes.json") << "[" << letter << ", " << t << "]\n";
  const auto r = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/swept"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Columns: swept, above LCT at the reference's, at the best, the paper's margin at the
  // reference's (0.06 and 0.05), at the best (0.03, none), RL-LCT or TK-LCT higher at the
  // reference's, at the best, LCT best elsewhere.
  EXPECT_NE(r.out.find("| swept | 2 | 2 | 1 | 2 | 0 | 0 | 1 | 2 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| behind other IRFs | 2 | 2 | 1 | 2 | 0 | 0 | 1 | 2 |"), std::string::npos) << r.out;
  // ideal-LCT at its best: above LCT's best on the letter (0.36 / 15.5 against 0.24 / 12.6),
  // not on the T (0.26 / 13.0 against 0.27 / 13.4); at the reference's above it on both.
  EXPECT_NE(r.out.find("ideal-LCT swept too on 2 scenes: above LCT in SSIM and PSNR on 1 with both at their best (2 at "
                       "the reference's)."),
            std::string::npos)
      << r.out;
  // Runs written without the sweep print no such table.
  std::string unswept = letter;
  for (std::size_t at; (at = unswept.find(", \"best_wiener\"")) != std::string::npos;)
    unswept.erase(at, unswept.find('}', at) + 1 - at);
  fs::create_directories(dir + "/plain");
  std::ofstream(dir + "/plain/scenes.json") << "[" << unswept << "]\n";
  const auto plain = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/plain"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.out.find("scenes swept"), std::string::npos) << plain.out;
  // Swept on some methods only: named, one line, exit 2.
  std::string partial = letter;
  const std::size_t first = partial.find(", \"best_wiener\"");
  partial.erase(first, partial.find('}', first) + 1 - first);
  std::ofstream(dir + "/partial.json") << "[" << partial << "]\n";
  const auto bad = test::run_program(NLOS_SUMMARISE_SCENES_EXE, {dir + "/partial.json"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("\"best_wiener\" on some methods only"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

// A scene line's optional CAPTURE field simulates another scan grid, bin width, histogram
// length, wall or falloff: the table and the JSON say which, and SBL deconvolves on that grid.
// --with-volume-em scores LCT of the restoration across pixels beside the others, in a table of
// its own and under "VEM-LCT" in scenes.json, outside the verdicts: the SBL-LCT figures are those
// of a run without it, and the table's verdict cells follow its figures.
TEST(Cli, EvaluateScenesScoresTheRestorationAcrossPixelsApart) {
  const std::string dir = test::scratch_dir("scenes-vem");
  std::ofstream(dir + "/scenes.txt")
      << "letter L | letter:L,depth=0.5,size=0.4 | gauss:500 | 1e5 | 0.01 | 3 | grid=16, bins=256, bin_ps=32, wall_width=0.4\n";
  const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE,
                                   {"--scenes", dir + "/scenes.txt", "--out", dir + "/vem", "--with-volume-em"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("VEM-LCT "), std::string::npos) << r.out;
  const auto plain = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/scenes.txt", "--out", dir + "/plain"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const Json with = (*nlos::read_json_file(dir + "/vem/scenes.json").items())[0];
  const Json without = (*nlos::read_json_file(dir + "/plain/scenes.json").items())[0];
  ASSERT_NE(with.find("VEM-LCT"), nullptr);
  EXPECT_EQ(without.find("VEM-LCT"), nullptr);
  auto figure = [](const Json& scene, const char* method, const char* key) { return *scene.find(method)->find(key)->number(); };
  for (const char* key : {"ssim", "psnr_db"}) {
    EXPECT_EQ(figure(with, "SBL-LCT", key), figure(without, "SBL-LCT", key)) << key;
    EXPECT_EQ(figure(with, "LCT", key), figure(without, "LCT", key)) << key;
  }
  EXPECT_GE(figure(with, "VEM-LCT", "iterations"), 1);
  EXPECT_LE(figure(with, "VEM-LCT", "iterations"), 100);
  EXPECT_GT(figure(with, "VEM-LCT", "fit_reduced_chi2_median"), 0);
  std::ifstream md(dir + "/vem/scenes.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  const bool over_lct = figure(with, "VEM-LCT", "ssim") > figure(with, "LCT", "ssim") &&
                        figure(with, "VEM-LCT", "psnr_db") > figure(with, "LCT", "psnr_db");
  EXPECT_NE(table.find("VEM-LCT above LCT in SSIM and PSNR on " + std::to_string(over_lct ? 1 : 0) + " of 1 scenes"),
            std::string::npos) << table;
  EXPECT_NE(table.find("| letter L | gauss:500 | "), table.rfind("| letter L | gauss:500 | ")) << "a row in each table";
}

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
  // Surfaces are sampled as the bins ask unless --surface-step or a line's CAPTURE says
  // otherwise; the line wins over the flag, and both are recorded.
  EXPECT_NE(json.find("\"surface_step\": \"auto\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"surface_step_mm\": 2.4"), std::string::npos) << "c dt / 4 at 32 ps: " << json;
  std::ofstream(dir + "/steps.txt")
      << "own step | letter:L,depth=0.5,size=0.4 | gauss:500 | 1e5 | 0.01 | 3 | grid=16, bins=256, bin_ps=32, surface_step=5\n"
      << "the flag's | letter:L,depth=0.5,size=0.4 | gauss:500 | 1e5 | 0.01 | 3 | grid=16, bins=256, bin_ps=32\n";
  const auto steps = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", dir + "/steps.txt", "--out", dir + "/steps", "--surface-step", "scan"});
  ASSERT_EQ(steps.exit_code, 0) << steps.err;
  const Json steps_json = nlos::read_json_file(dir + "/steps/scenes.json");
  const Json::Array& stepped = *steps_json.items();
  EXPECT_EQ(*stepped[0].find("capture")->find("surface_step")->text(), "5");
  EXPECT_NEAR(*stepped[0].find("capture")->find("surface_step_mm")->number(), 5, 1e-9);
  EXPECT_EQ(*stepped[1].find("capture")->find("surface_step")->text(), "scan");
  EXPECT_NEAR(*stepped[1].find("capture")->find("surface_step_mm")->number(), 1.0 / 15 / 4 * 1e3, 1e-6);
  std::ifstream steps_md(dir + "/steps/scenes.md");
  const std::string steps_table((std::istreambuf_iterator<char>(steps_md)), std::istreambuf_iterator<char>());
  EXPECT_NE(steps_table.find("| the flag's | gauss:500 | 16x16, 256 x 32 ps, wall 1 m, surface step scan |"), std::string::npos) << steps_table;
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
  std::ofstream(dir + "/step.txt") << "letter L | letter:L | gauss:500 | 2e5 | 0.01 | 1 | surface_step=fine\n";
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
               {dir + "/falloff.txt", "falloff.txt:1: CAPTURE: falloff must be diffuse or retro, got 'shiny'"},
               {dir + "/step.txt", "step.txt:1: CAPTURE: surface_step fine: expected auto, scan or a positive step in millimetres"}};
  for (const auto& c : cases) {
    const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE, {"--scenes", c.file, "--out", dir + "/out"});
    EXPECT_EQ(r.exit_code, 2) << c.file;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // Bad flags; numbers are parsed whole: a typo must not run the minutes of a scene file with a 0.
  const struct {
    std::vector<std::string> flag;
    std::string message;
  } flags[] = {{{"--first", "two"}, "--first expects"},
               {{"--sbl-neighbours", "-1"}, "--sbl-neighbours expects"},
               {{"--sbl-coupling", "8x"}, "--sbl-coupling expects a number, got '8x'"},
               {{"--sbl-couplng", "8"}, "unknown flag --sbl-couplng"},
               {{"--sbl-prune", "2"}, "--sbl-prune expects"},
               {{"--sbl-beam", "-0.5"}, "--sbl-beam"},
               {{"--sbl-model-error", "1"}, "--sbl-model-error expects a fraction"},
               {{"--sbl-residual", "yes"}, "--sbl-residual expects on or off"},
               {{"--lct-snr", "best"}, "--lct-snr must be reference, auto, auto-unconvolved, restored-auto or shipped, got 'best'"},
               {{"--lct-snr", "auto", "--lct-snr-sweep"}, "not with --lct-snr auto"},
               {{"--surface-step", "0"}, "--surface-step 0: expected auto, scan or a positive step"}};
  for (const auto& f : flags) {
    std::vector<std::string> args = f.flag;
    args.insert(args.end(), {"--out", dir + "/out"});
    const auto r = test::run_program(NLOS_EVALUATE_SCENES_EXE, args);
    EXPECT_EQ(r.exit_code, 2) << f.flag[0];
    EXPECT_NE(r.err.find(f.message), std::string::npos) << r.err;
  }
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

}  // namespace
}  // namespace nlos
