// Our analogues of the paper's Tables 2 and 3 and Figure 5 (../shared/paper): simulated
// letters E and F behind a broad IRF (a 500 ps FWHM laser pulse), restored by SBL, RL and
// Tikhonov, reconstructed by LCT and f-k, scored against ground truth.
//
//   nlos_reproduce_paper [--out DIR] [--irf SPEC] [--photons N] [--background B]   (--help lists them)
// Writes DIR/tables.md, DIR/figure5.png and DIR/results.json (default DIR: out/paper).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "arguments.hpp"
#include "core/errors.hpp"
#include "papers_margins.hpp"
#include "report_format.hpp"
#include "core/parallel.hpp"
#include "deconv/convolution_model.hpp"
#include "deconv/restoration.hpp"
#include "io/atomic_output.hpp"
#include "io/json_writer.hpp"
#include "metrics/metrics.hpp"
#include "metrics/transient_summary.hpp"
#include "pipeline/reconstruction.hpp"
#include "recon/fk_migration.hpp"
#include "recon/light_cone_transform.hpp"
#include "recon/wiener_gcv.hpp"
#include "render/plot.hpp"
#include "render/projections.hpp"
#include "sim/capture_simulator.hpp"

namespace {
using namespace nlos;

struct SceneResult {
  std::string letter;
  Json json = Json::object();
  std::string table2, table3;
  std::vector<RgbImage> pictures;
};

SceneResult run_scene(const std::string& letter, const SimulationSettings& sim_settings) {
  SceneResult out;
  out.letter = letter;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:" + letter + ",depth=0.6,size=0.5"), sim_settings);
  const TransientCube& noisy = sim.noisy;
  const std::vector<double> truth(sim.truth.albedo.begin(), sim.truth.albedo.end());
  const int n = noisy.nx;

  // Restorations
  struct Restored {
    const char* name;
    DeconvMethod method;
    RestorationResult result;
  };
  std::vector<Restored> restored;
  for (auto [name, m] : {std::pair{"SBL", DeconvMethod::Sbl}, {"RL", DeconvMethod::RichardsonLucy}, {"TK", DeconvMethod::Tikhonov}}) {
    RestorationSettings s;
    s.method = m;
    restored.push_back({name, m, restore_cube(noisy, 0, sim.irf, s)});
  }
  const TemporalWindow w = restored[0].result.span();

  // Table 2: the transient of the truth's brightest pixel over the window.
  std::size_t best = 0;
  double best_sum = -1;
  for (std::size_t p = 0; p < noisy.pixel_count(); ++p) {
    double s = 0;
    for (int t = 0; t < noisy.nt; ++t) s += sim.impulse.counts[p * noisy.nt + t];
    if (s > best_sum) { best_sum = s; best = p; }
  }
  auto window_of = [&](const TransientCube& c) {
    return std::vector<double>(c.counts.begin() + best * c.nt + w.start, c.counts.begin() + best * c.nt + w.start + w.length);
  };
  const std::vector<double> truth_trace = window_of(sim.impulse);
  std::ostringstream t2;
  t2 << "| " << letter << " | Method | Peak location | Shift | FWHM | BG_STD | SNR (dB) | SSIM |\n|---|---|---|---|---|---|---|---|\n";
  Json j2 = Json::object();
  // |shift| and FWHM of SBL, RL and Tikhonov (in that order) on the pixel and over 64 pixels,
  // for the margins against the paper's Table 2.
  std::vector<std::pair<double, double>> on_pixel, over_64;
  auto row2 = [&](const char* name, const std::vector<double>& trace) {
    const TransientMetrics m = transient_metrics(trace, &truth_trace);
    on_pixel.emplace_back(std::abs(*m.shift), m.fwhm);
    t2 << "| | " << name << " | " << m.peak + w.start << " | " << *m.shift << " | " << fixed_digits(m.fwhm, 2) << " | " << fixed_digits(m.bg_std, 5)
       << " | " << fixed_digits(m.snr_db, 2) << " | " << fixed_digits(*m.ssim, 4) << " |\n";
    Json j = Json::object();
    j["peak_bin"] = m.peak + w.start;
    j["shift_bins"] = *m.shift;
    j["fwhm_bins"] = m.fwhm;
    j["bg_std"] = m.bg_std;
    j["snr_db"] = m.snr_db;
    j["ssim"] = *m.ssim;
    j2[name] = j;
  };
  row2("GT", truth_trace);
  row2("Raw", window_of(noisy));
  for (const Restored& r : restored) row2(r.name, window_of(r.result.cube));
  // The same measures averaged over the 64 brightest ground-truth pixels: one pixel's peak
  // shift is at the mercy of its noise.
  const std::vector<std::size_t> bright = brightest_pixels(sim.impulse.counts, noisy.nt, 64);
  t2 << "\nMean over the 64 brightest pixels:\n\n| " << letter << " | Method | mean abs shift | mean FWHM | mean SSIM |\n|---|---|---|---|---|\n";
  Json jm = Json::object();
  auto mean_row = [&](const char* name, const TransientCube& c) {
    const TransientSummary m = summarise_transients(c.counts, sim.impulse.counts, c.nt, bright, w.start, w.length);
    over_64.emplace_back(m.mean_abs_shift, m.mean_fwhm);
    t2 << "| | " << name << " | " << fixed_digits(m.mean_abs_shift, 2) << " | " << fixed_digits(m.mean_fwhm, 2) << " | " << fixed_digits(m.mean_ssim, 4) << " |\n";
    Json j = Json::object();
    j["mean_abs_shift_bins"] = m.mean_abs_shift;
    j["mean_fwhm_bins"] = m.mean_fwhm;
    j["mean_ssim"] = m.mean_ssim;
    jm[name] = j;
  };
  mean_row("GT", sim.impulse);
  mean_row("Raw", noisy);
  for (const Restored& r : restored) mean_row(r.name, r.result.cube);
  out.json["table2_mean_over_64_pixels"] = jm;
  // The paper's transient margins: SBL over the better of RL and Tikhonov (papers_margins.hpp).
  // on_pixel and over_64 hold GT and Raw first, then SBL, RL, TK.
  const double bin_ps = noisy.bin_width_s * 1e12;
  Json jmargins = Json::object();
  t2 << "\nSBL's margins over the better of RL and Tikhonov (the paper's: " << fixed_digits(kPaperShiftMarginPs / kPaperBinPs, 0)
     << " bins of shift, " << fixed_digits(kPaperFwhmMarginPs / kPaperBinPs, 2) << " bins of FWHM, the FWHM ratio "
     << fixed_digits(kPaperFwhmRatio, 2) << ", in its 16 ps bins):";
  for (const auto& [label, key, rows, end] : {std::tuple{"on this pixel", "pixel", &on_pixel, ";"},
                                              {"over the 64 brightest pixels", "mean_over_64_pixels", &over_64, ".\n"}}) {
    const auto& v = *rows;
    const TransientMargins m = transient_margins(v[2].first, v[2].second, v[3].first, v[3].second, v[4].first, v[4].second, bin_ps);
    t2 << " " << label << " shift " << fixed_digits(m.shift_ps / bin_ps, 2) << " bins, FWHM " << fixed_digits(m.fwhm_ps / bin_ps, 2)
       << " bins (ratio " << fixed_digits(m.fwhm_ratio, 2) << "), the paper's shift margin " << (m.reaches_shift() ? "reached" : "not reached")
       << ", its FWHM margin " << (m.reaches_fwhm() ? "reached" : "not reached") << end;
    Json j = Json::object();
    j["shift_margin_bins"] = m.shift_ps / bin_ps;
    j["fwhm_margin_bins"] = m.fwhm_ps / bin_ps;
    j["fwhm_ratio"] = m.fwhm_ratio;
    j["reaches_papers_shift_margin"] = m.reaches_shift();
    j["reaches_papers_fwhm_margin"] = m.reaches_fwhm();
    jmargins[key] = j;
  }
  out.json["table2_margins"] = jmargins;
  out.table2 = t2.str();
  out.json["pixel"] = Json(Json::Array{static_cast<int>(best / n), static_cast<int>(best % n)});
  out.json["table2"] = j2;

  // Table 3: reconstructions.
  const ConfocalGeometry g = ConfocalGeometry::of(noisy, "LCT");
  LightConeTransform lct;
  LctSettings ls;
  ls.falloff = Falloff::Diffuse;
  ls.snr = 0.08;
  lct.prepare(g, ls);
  FkMigration fk;
  fk.prepare(g);
  std::ostringstream t3;
  Json j3 = Json::object();
  // One row of the table and its results.json object (under `key`), from a front view.
  auto table3_row = [&](const std::string& label, const std::string& key, const std::vector<double>& f) -> Json& {
    const ImageMetrics m = image_metrics(f, &truth, n, n);
    t3 << "| " << letter << " | " << label << " | " << fixed_digits(*m.ssim, 4) << " | " << fixed_digits(*m.psnr_db, 4) << " | " << fixed_digits(m.std, 4) << " |\n";
    Json j = Json::object();
    j["ssim"] = *m.ssim;
    j["psnr_db"] = *m.psnr_db;
    j["std"] = m.std;
    j3[key] = j;
    return j3[key];
  };
  auto row3 = [&](const std::string& name, const Volume& v) {
    const std::vector<double> f = max_over_depth(v);
    table3_row(name, name, f);
    out.pictures.push_back(front_view_picture(f, n));
  };
  out.pictures.push_back(front_view_picture(truth, n));
  row3("SBL-LCT", lct.run(restored[0].result.cube));
  // The paper reconstructs every cube at one constant, and so does the table above; nlos
  // reconstruct --deconv sbl --diffuse gives the restored cube GCV's choice on it convolved
  // with the IRF, never below 0.08 (resolve_lct). That row too, so that the table shows what
  // the engine ships beside the paper's protocol; no picture of it, the figure stays the paper's.
  {
    ReconstructionJob shipped;
    shipped.diffuse = true;
    shipped.deconv.settings.method = DeconvMethod::Sbl;
    LightConeTransform lct_shipped;
    lct_shipped.prepare(g, resolve_lct(shipped));
    const TransientCube convolved = convolve_cube_with_irf(restored[0].result.cube, sim.irf);
    WienerGcv choice;
    const std::vector<double> f = max_over_depth(lct_shipped.run(restored[0].result.cube, nullptr, &choice, &convolved));
    Json& j = table3_row("SBL-LCT, as shipped (constant " + fixed_digits(choice.chosen_snr(), 3) + ")", "SBL-LCT shipped", f);
    j["lct_snr"] = choice.chosen_snr();
    j["lct_snr_raised_to_floor"] = choice.raised_to_floor();
  }
  row3("LCT", lct.run(noisy));
  row3("f-k", fk.run(noisy));
  row3("RL-LCT", lct.run(restored[1].result.cube));
  row3("TK-LCT", lct.run(restored[2].result.cube));
  // LCT of the transients before the IRF and the noise: what a perfect restoration would
  // score, the ceiling of every restoration's margin over LCT.
  row3("ideal-LCT", lct.run(sim.impulse));
  out.table3 = t3.str();
  out.json["table3"] = j3;
  const RestorationResult& sbl = restored[0].result;
  Json timing = Json::object();
  timing["sbl_wall_seconds"] = sbl.seconds;
  timing["sbl_cpu_seconds_per_pixel"] = sbl.seconds_per_pixel;
  timing["sbl_pixels"] = static_cast<long>(noisy.pixel_count() - sbl.empty);
  timing["sbl_converged"] = sbl.converged;
  timing["window_bins"] = w.length;
  timing["rl_cpu_seconds_per_pixel"] = restored[1].result.seconds_per_pixel;
  timing["tk_cpu_seconds_per_pixel"] = restored[2].result.seconds_per_pixel;
  out.json["timing"] = timing;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = "out/paper";
  SimulationSettings s = paper_letter_settings();
  try {
    const std::vector<cli::FlagSpec> specs = {
        {"out", "DIR", "output folder (default out/paper)"},
        {"irf", "SPEC", "IRF of the simulation and the restorations (default gauss:500)"},
        {"photons", "N", "expected signal photons per capture (default 2e5)"},
        {"background", "B", "expected background counts per bin and pixel (default 0.01)"},
        {"surface-step", "auto|scan|MM", "how finely the letters are sampled, as nlos simulate --surface-step (default auto; scan: the simulator of the figures before the step followed the bins)"},
    };
    const auto parsed = cli::Arguments::for_program(
        "Usage: nlos_reproduce_paper [flags]\n\nOur analogues of the paper's Tables 2 and 3 and Figure 5.", specs, argc, argv);
    if (!parsed) return 0;
    const cli::Arguments& a = *parsed;
    if (auto v = a.text("out")) out_dir = *v;
    if (auto v = a.text("irf")) s.irf = *v;
    if (auto v = a.number_above("photons", 0)) s.photons = *v;
    if (auto v = a.number_at_least("background", 0)) s.background_per_bin = *v;
    if (auto v = a.text("surface-step")) set_surface_step(*v, "--surface-step", s.scan);
    nlos::OutputFolder out(out_dir);
    std::string table2, table3;
    Json results = Json::object();
    std::vector<RgbImage> pictures;
    std::vector<std::string> captions;
    unsigned seed = 1;
    for (const char* letter : {"E", "F"}) {
      std::printf("simulating and reconstructing letter %s...\n", letter);
      std::fflush(stdout);
      s.seed = seed++;
      SceneResult r = run_scene(letter, s);
      table2 += r.table2 + "\n";
      table3 += r.table3;
      results[letter] = r.json;
      for (std::size_t i = 0; i < 4; ++i) {
        pictures.push_back(r.pictures[i]);
        captions.push_back(std::string(letter) + " " + std::vector<std::string>{"GT", "SBL-LCT", "LCT", "F-K"}[i]);
      }
    }
    std::ostringstream md;
    md << "# Reproduction of the paper's Tables 2 and 3\n\n"
       << "Simulated letters E and F (0.5 m tall, 0.6 m from a 1 m x 1 m wall, 32 x 32 scan points, 512 bins of "
       << "16 ps, diffuse 1/r^4 returns), IRF `" << s.irf << "`, " << s.photons << " signal photons, "
       << s.background_per_bin << " background counts per bin and pixel, Poisson noise; surfaces sampled every "
       << surface_sample_step(s.scan) * 1e3 << " mm (--surface-step " << surface_step_name(s.scan) << ").\n\n"
       << "## Table 2 analogue: one transient (the ground truth's brightest pixel), bins of the deconvolution window\n\n"
       << table2
       << "## Table 3 analogue: reconstructions (front view, normalised) against the ground-truth albedo\n\n"
       << "| Target | Algorithm | SSIM | PSNR (dB) | STD |\n|---|---|---|---|---|\n"
       << table3 << "\n";
    {
      std::ofstream f(out.stage("tables.md"));
      f << md.str();
    }
    write_png(out.stage("figure5.png"), labelled_grid(pictures, captions, 4));
    results["surface_step"] = surface_step_name(s.scan);
    write_json_file(out.stage("results.json"), results);
    for (const auto& f : out.commit()) std::printf("wrote %s\n", f.c_str());
    std::printf("\n%s", md.str().c_str());
  } catch (const nlos::InputError& e) {
    std::fprintf(stderr, "nlos_reproduce_paper: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
