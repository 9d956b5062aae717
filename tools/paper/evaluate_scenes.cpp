// The restoration judged on scenes beyond the paper's: for each scene of a scene file, a
// simulated capture restored by SBL, RL and Tikhonov and reconstructed by LCT, scored against
// the ground truth the way the paper scores its Tables 2 and 3 — front-view SSIM and PSNR of
// SBL-LCT against plain LCT (and RL-LCT, TK-LCT), and the transients' peak shift and FWHM
// averaged over the 64 brightest pixels (one pixel's peak is at the mercy of its noise).
// Each row ends with the two verdicts: SBL-LCT above LCT in both SSIM and PSNR, and SBL's
// transients closer and narrower than both RL's and Tikhonov's. Two references bracket the
// restorations: ideal-LCT (LCT of the noise-free transients before the IRF) above, and
// gated-LCT (the capture gated and background-subtracted, their common input) beside them.
//
//   nlos_evaluate_scenes [--scenes FILE] [--out DIR] [--first N] [--seed-offset N] [--check] [--surface-step S]
//                        [--lct-snr P] [--lct-snr-sweep] [the --sbl-* flags of nlos deconv]
//                        (--help lists them)
// Writes DIR/scenes.md, DIR/scenes.json and DIR/scenes.png (truth, LCT, SBL-LCT and RL-LCT front
// views; default DIR: out/scenes).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "arguments.hpp"
#include "sbl_flags.hpp"
#include "core/errors.hpp"
#include "core/number_text.hpp"
#include "deconv/convolution_model.hpp"
#include "deconv/irf_model.hpp"
#include "deconv/restoration.hpp"
#include "deconv/restoration_fit.hpp"
#include "report_format.hpp"
#include "scene_score.hpp"
#include "io/atomic_output.hpp"
#include "io/json_writer.hpp"
#include "io/png_writer.hpp"
#include "metrics/metrics.hpp"
#include "metrics/transient_summary.hpp"
#include "pipeline/reconstruction.hpp"
#include "pipeline/restoration_stage.hpp"
#include "recon/light_cone_transform.hpp"
#include "render/plot.hpp"
#include "sim/capture_simulator.hpp"

namespace {
using namespace nlos;

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

struct SceneCase {
  std::string name, scene, irf;  // scene and irf as written (irf: gauss:..., emg:..., measured or a file)
  std::vector<SceneObject> objects;  // the scene, its mask files resolved beside the scene file
  std::string irf_path;              // what the simulation and restorations load
  double photons = 0, background = 0;
  unsigned seed = 1;
  ScanSettings scan = paper_letter_settings().scan;  // the optional CAPTURE field overrides it
  bool surface_step_given = false;                   // CAPTURE named surface_step: --surface-step leaves it
};

// "grid=64,bins=1024,bin_ps=8,wall_width=0.5,falloff=retro": the capture a scene is simulated
// as, the keys named like nlos simulate's flags (wall_width the wall's HALF-width in metres,
// surface_step auto, scan or millimetres); keys not given keep paper_letter_settings()
// (diffuse returns, surfaces sampled as the bins ask). Bounds keep a typo from running for hours.
void apply_capture_spec(const std::string& spec, SceneCase& c) {
  ScanSettings& scan = c.scan;
  std::stringstream ss(spec);
  for (std::string item; std::getline(ss, item, ',');) {
    item = trim(item);
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("CAPTURE expects KEY=VALUE items, got '" + item + "'");
    const std::string key = item.substr(0, eq), text = item.substr(eq + 1);
    if (key == "falloff") {  // the one word among numbers: nlos simulate --falloff
      if (text == "diffuse") scan.falloff = Falloff::Diffuse;
      else if (text == "retro") scan.falloff = Falloff::Retroreflective;
      else throw InputError("CAPTURE: falloff must be diffuse or retro, got '" + text + "'");
      continue;
    }
    if (key == "surface_step") {  // nlos simulate --surface-step
      set_surface_step(text, "CAPTURE: surface_step", scan);
      c.surface_step_given = true;
      continue;
    }
    const std::optional<double> number = finite_number(text);
    if (!number) throw InputError("CAPTURE: " + key + " expects a number, got '" + text + "'");
    const double v = *number;
    auto whole = [&](double lo, double hi) {
      if (v != std::floor(v) || v < lo || v > hi)
        throw InputError("CAPTURE: " + key + " must be a whole number from " + std::to_string(static_cast<int>(lo)) + " to " +
                         std::to_string(static_cast<int>(hi)) + ", got '" + text + "'");
      return static_cast<int>(v);
    };
    if (key == "grid") scan.n = whole(8, 128);
    else if (key == "bins") scan.nt = whole(64, 4096);
    else if (key == "bin_ps") {
      if (!(v > 0 && v <= 1000)) throw InputError("CAPTURE: bin_ps must lie in (0, 1000], got '" + text + "'");
      scan.bin_width_s = v * 1e-12;
    } else if (key == "wall_width") {
      if (!(v > 0 && v <= 5)) throw InputError("CAPTURE: wall_width (the half-width, m) must lie in (0, 5], got '" + text + "'");
      scan.wall_half_width_m = v;
    } else
      throw InputError("CAPTURE: unknown key '" + key + "' (grid, bins, bin_ps, wall_width, falloff, surface_step)");
  }
}

// For the table: "32x32, 512 x 16 ps, wall 1 m" (", retro" for retroreflective returns, and
// the surface step where it is not the default's).
std::string capture_text(const ScanSettings& scan) {
  char b[160];
  const std::string step = scan.surface_step == SurfaceStep::FollowBins ? "" : ", surface step " + surface_step_name(scan);
  std::snprintf(b, sizeof b, "%dx%d, %d x %g ps, wall %g m%s%s", scan.n, scan.n, scan.nt, scan.bin_width_s * 1e12,
                2 * scan.wall_half_width_m, scan.falloff == Falloff::Retroreflective ? ", retro" : "", step.c_str());
  return b;
}

// A file named inside a scene file (a mask PNG, an IRF) is relative to the scene file's
// folder, so that a scene set runs from any working directory.
std::string beside(const std::string& scene_file, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(scene_file).parent_path() / path).string();
}

std::vector<SceneCase> read_scene_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the scene file");
  std::vector<SceneCase> cases;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string item; std::getline(ss, item, '|');) f.push_back(trim(item));
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (f.size() < 5 || f.size() > 7)
      throw InputError(where + "expected NAME | SCENE | IRF | PHOTONS | BACKGROUND [| SEED [| CAPTURE]], got " +
                       std::to_string(f.size()) + " fields");
    SceneCase c;
    c.name = f[0];
    c.scene = f[1];
    c.irf = f[2];
    try {
      c.photons = std::stod(f[3]);
      c.background = std::stod(f[4]);
      if (f.size() >= 6 && !f[5].empty()) c.seed = static_cast<unsigned>(std::stoul(f[5]));
    } catch (...) {
      throw InputError(where + "PHOTONS, BACKGROUND and SEED must be numbers");
    }
    if (!(c.photons > 0) || !(c.background >= 0)) throw InputError(where + "PHOTONS must be > 0 and BACKGROUND >= 0");
    // Every line is checked before the first scene runs, so a typo on the last line does not
    // cost the minutes of the others.
    try {
      if (f.size() == 7) apply_capture_spec(f[6], c);
      c.objects = parse_scene(c.scene);
      for (SceneObject& o : c.objects)
        if (o.kind == SceneObject::Kind::Mask) {
          o.name = beside(path, o.name);
          read_png(o.name);  // readable now, not minutes into the run
        }
      c.irf_path = c.irf == "measured"              ? default_irf_path()
                   : is_synthetic_irf_spec(c.irf) ? c.irf
                                                  : beside(path, c.irf);
      load_irf(c.irf_path);
    } catch (const InputError& e) {
      throw InputError(where + e.what());
    }
    cases.push_back(c);
  }
  if (cases.empty()) throw InputError(path + ": holds no scene");
  return cases;
}

// The front views scenes.png shows for each scene, in order: RL-LCT beside SBL-LCT, since
// RL-LCT is the better picture of some scene classes (README: choosing a restoration).
const std::array<const char*, 4> kPictureLabels = {"truth", "LCT", "SBL-LCT", "RL-LCT"};

// With the sweep, every method's best front view over kWienerSweepFactors (the reference's
// constant was scored already: `methods` in the order LCT, SBL-LCT, RL-LCT, TK-LCT, then
// ideal-LCT, `cubes` beside them).
void sweep_wiener_constant(const ConfocalGeometry& geometry, const LctSettings& reference,
                           const std::vector<const TransientCube*>& cubes, const std::vector<double>& truth, int n,
                           std::vector<MethodScore>& methods) {
  for (MethodScore& m : methods) m.best_wiener = BestWiener{m.ssim, reference.snr, m.psnr_db, reference.snr};
  for (double factor : kWienerSweepFactors) {
    if (factor == 1) continue;
    LctSettings settings = reference;
    settings.snr = reference.snr * factor;
    LightConeTransform lct;
    lct.prepare(geometry, settings);
    for (std::size_t k = 0; k < methods.size(); ++k) {
      const ImageMetrics m = image_metrics(max_over_depth(lct.run(*cubes[k])), &truth, n, n);
      BestWiener& best = *methods[k].best_wiener;
      if (*m.ssim > best.ssim) best.ssim = *m.ssim, best.ssim_snr = settings.snr;
      if (*m.psnr_db > best.psnr_db) best.psnr_db = *m.psnr_db, best.psnr_snr = settings.snr;
    }
  }
}

// A method's best over the sweep, as scenes.json holds it (scene_score_from_json reads it back).
Json best_wiener_json(const BestWiener& b) {
  Json best = Json::object();
  best["ssim"] = b.ssim;
  best["ssim_snr"] = b.ssim_snr;
  best["psnr_db"] = b.psnr_db;
  best["psnr_snr"] = b.psnr_snr;
  return best;
}

// Simulates, restores, reconstructs and scores one scene (with `sweep`, also at every Wiener
// constant of the sweep; every LCT at the constant `policy` gives it); its front views
// (kPictureLabels) go to `pictures`.
SceneScore evaluate(const SceneCase& c, const SblSettings& sbl_settings, bool sweep, LctWienerPolicy policy,
                    bool with_volume_em, std::vector<RgbImage>& pictures) {
  SimulationSettings s = paper_letter_settings();
  s.scan = c.scan;
  s.irf = c.irf_path;
  s.photons = c.photons;
  s.background_per_bin = c.background;
  s.seed = c.seed;
  const SimulatedCapture sim = simulate_capture(c.objects, s);
  const TransientCube& noisy = sim.noisy;
  const int n = noisy.nx;
  const std::vector<double> truth(sim.truth.albedo.begin(), sim.truth.albedo.end());

  // As nlos reconstruct reconstructs each kind: with --diffuse for diffuse returns, with the
  // reference's retroreflective defaults otherwise; one LCT at the reference's constant (a
  // capture without --snr), one choosing it by GCV (--snr auto), one by GCV at least the
  // reference's (a restoration without --snr), each prepared where the policy uses it.
  ReconstructionJob as_reconstructed;
  as_reconstructed.diffuse = c.scan.falloff == Falloff::Diffuse;
  const LctSettings lct_settings = resolve_lct(as_reconstructed);
  ReconstructionJob restored_job = as_reconstructed;
  restored_job.deconv.settings.method = DeconvMethod::Sbl;
  const LctSettings floored_settings = resolve_lct(restored_job);
  as_reconstructed.snr_by_gcv = true;
  const LctSettings gcv_settings = resolve_lct(as_reconstructed);
  const ConfocalGeometry geometry = ConfocalGeometry::of(noisy, "LCT");
  std::optional<LightConeTransform> lct_at_reference, lct_by_gcv, lct_by_gcv_floored;
  // The front view of LCT of `cube` and the Wiener constant it was reconstructed with, as
  // `policy` gives it to a cube of that kind; a restored cube's chosen, under Gcv and
  // RestoredByGcv, from it convolved with the IRF, as nlos reconstruct --snr auto chooses it.
  auto front_view = [&](const TransientCube& cube, double* snr, ScoredCube kind) {
    const bool by_gcv = constant_by_gcv(policy, kind), floored = by_gcv && floored_at_reference(policy, kind);
    std::optional<LightConeTransform>& lct = floored ? lct_by_gcv_floored : by_gcv ? lct_by_gcv : lct_at_reference;
    if (!lct) lct.emplace().prepare(geometry, floored ? floored_settings : by_gcv ? gcv_settings : lct_settings);
    std::optional<TransientCube> as_captured;
    if (scored_convolved_with_irf(policy, kind)) as_captured = convolve_cube_with_irf(cube, sim.irf);
    WienerGcv choice;
    const std::vector<double> front = max_over_depth(lct->run(cube, nullptr, &choice, as_captured ? &*as_captured : nullptr));
    *snr = by_gcv ? choice.chosen_snr() : lct_settings.snr;
    return front;
  };

  std::vector<std::pair<std::string, RestorationResult>> restored;
  for (auto [name, method] : {std::pair{"SBL-LCT", DeconvMethod::Sbl}, {"RL-LCT", DeconvMethod::RichardsonLucy},
                              {"TK-LCT", DeconvMethod::Tikhonov}}) {
    RestorationSettings rs;
    rs.method = method;
    rs.sbl = sbl_settings;
    restored.emplace_back(name, restore_cube(noisy, 0, sim.irf, rs));
    assess_restoration_fit(noisy, sim.irf, restored.back().second);
  }
  const TemporalWindow window = restored[0].second.span();  // every method gates the same data the same way

  SceneScore out;
  out.lct_wiener = policy;
  const std::vector<std::size_t> bright = brightest_pixels(sim.impulse.counts, noisy.nt, 64);
  // A cube's scores as `name` (LCT of the capture, else a restoration), and its front view.
  auto score_of = [&](const std::string& name, const TransientCube& cube, std::vector<double>* front_out = nullptr) {
    MethodScore r;
    const std::vector<double> front = front_view(cube, &r.lct_snr, name == "LCT" ? ScoredCube::Capture : ScoredCube::Restoration);
    const ImageMetrics m = image_metrics(front, &truth, n, n);
    r.name = name;
    r.ssim = *m.ssim;
    r.psnr_db = *m.psnr_db;
    r.transients = summarise_transients(cube.counts, sim.impulse.counts, cube.nt, bright, window.start, window.length);
    if (front_out) *front_out = front;
    return r;
  };
  auto score = [&](const std::string& name, const TransientCube& cube) {
    std::vector<double> front;
    out.methods.push_back(score_of(name, cube, &front));
    if (std::find(kPictureLabels.begin(), kPictureLabels.end(), name) != kPictureLabels.end())
      pictures.push_back(front_view_picture(front, n));
  };
  pictures.push_back(front_view_picture(truth, n));
  score("LCT", noisy);
  for (const auto& [name, r] : restored) {
    score(name, r.cube);
    out.methods.back().fit_reduced_chi2 = r.fit_reduced_chi2_median;
  }
  {
    RestorationResult truth_as_restored = restored[0].second;  // SBL's windows and backgrounds
    truth_as_restored.cube = sim.impulse;
    assess_restoration_fit(noisy, sim.irf, truth_as_restored);
    out.truth_fit_reduced_chi2 = truth_as_restored.fit_reduced_chi2_median;
  }
  if (with_volume_em) {
    RestorationSettings rs;
    rs.method = DeconvMethod::VolumeEm;
    rs.volume_em.falloff = c.scan.falloff;
    RestorationResult vem = restore_cube(noisy, 0, sim.irf, rs);
    assess_restoration_fit(noisy, sim.irf, vem);
    out.volume_em = score_of("VEM-LCT", vem.cube);
    out.volume_em->fit_reduced_chi2 = vem.fit_reduced_chi2_median;
    out.volume_em_seconds = vem.seconds;
    out.volume_em_iterations = static_cast<int>(vem.mean_iterations + 0.5);
  }
  const RestorationResult& sbl_run = restored[0].second;
  out.sbl_cpu_seconds_per_pixel = sbl_run.seconds_per_pixel;
  out.sbl_pixels_deconvolved = sbl_run.converged + sbl_run.not_converged + sbl_run.fallback;
  out.sbl_pixels_at_cap = sbl_run.not_converged;
  out.sbl_pixels_starved = sbl_run.starved;
  out.sbl_pixels_fallback = sbl_run.fallback;
  out.sbl_mean_iterations = sbl_run.mean_iterations;
  const ImageMetrics ideal = image_metrics(front_view(sim.impulse, &out.ideal_lct_snr, ScoredCube::Ideal), &truth, n, n);
  out.truth_fwhm =
      summarise_transients(sim.impulse.counts, sim.impulse.counts, noisy.nt, bright, window.start, window.length).mean_fwhm;
  out.ideal_ssim = *ideal.ssim;
  out.ideal_psnr_db = *ideal.psnr_db;
  if (sweep) {
    // ideal-LCT swept beside the four methods, then kept apart.
    std::vector<MethodScore> swept = out.methods;
    MethodScore ideal_score;
    ideal_score.ssim = out.ideal_ssim;
    ideal_score.psnr_db = out.ideal_psnr_db;
    swept.push_back(ideal_score);
    sweep_wiener_constant(geometry, lct_settings,
                          {&noisy, &restored[0].second.cube, &restored[1].second.cube, &restored[2].second.cube, &sim.impulse},
                          truth, n, swept);
    out.ideal_best_wiener = swept.back().best_wiener;
    swept.pop_back();
    out.methods = std::move(swept);
  }
  RestorationSettings gating_only;
  gating_only.method = DeconvMethod::None;
  const ImageMetrics gated =
      image_metrics(front_view(restore_cube(noisy, 0, sim.irf, gating_only).cube, &out.gated_lct_snr, ScoredCube::Capture), &truth, n, n);
  out.gated_ssim = *gated.ssim;
  out.gated_psnr_db = *gated.psnr_db;

  out.measured_irf = c.irf == "measured";
  out.bin_ps = c.scan.bin_width_s * 1e12;
  decide_verdicts(out);
  return out;
}

// Each restoration's fit to the counts over the scenes of a run (its median reduced chi-square
// per scene, SceneScore), against the truth's: whether each explains the counts at least as
// well as the simulation's own transients do.
struct FitSpread {
  std::array<double, 4> lo{1e300, 1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300, -1e300};  // SBL, RL, TK, the truth
  int scenes = 0, sbl_at_most_truth = 0;
  void add(const SceneScore& r) {
    const std::array<double, 4> v = {*r.methods[1].fit_reduced_chi2, *r.methods[2].fit_reduced_chi2,
                                     *r.methods[3].fit_reduced_chi2, r.truth_fit_reduced_chi2};
    for (std::size_t k = 0; k < v.size(); ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
    ++scenes;
    sbl_at_most_truth += v[0] <= v[3] ? 1 : 0;
  }
  std::string sentence() const {
    if (scenes == 0) return "";
    auto range = [&](std::size_t k) { return fixed_digits(lo[k], 3) + "-" + fixed_digits(hi[k], 3); };
    return "The fit to the counts (each restoration's transients convolved back with the IRF against the capture: the "
           "median over the pixels of the reduced chi-square, about 1 where they explain the counts to the photon noise, "
           "README: the fit to the counts), over the scenes: SBL " + range(0) + ", RL " + range(1) + ", TK " + range(2) +
           ", the truth's own transients " + range(3) + "; SBL's at most the truth's on " + std::to_string(sbl_at_most_truth) +
           " of " + std::to_string(scenes) + " (it explains the counts at least as well as the truth does).";
  }
};

// A method's scores as scenes.json holds them (read back by scene_score_from_json).
Json method_score_json(const MethodScore& m) {
  Json jm = Json::object();
  jm["ssim"] = m.ssim;
  jm["psnr_db"] = m.psnr_db;
  jm["lct_snr"] = m.lct_snr;
  jm["mean_abs_shift_bins"] = m.transients.mean_abs_shift;
  jm["mean_fwhm_bins"] = m.transients.mean_fwhm;
  jm["mean_abs_fwhm_error_bins"] = m.transients.mean_abs_fwhm_error;
  jm["mean_transient_ssim"] = m.transients.mean_ssim;
  if (m.best_wiener) jm["best_wiener"] = best_wiener_json(*m.best_wiener);
  if (m.fit_reduced_chi2) jm["fit_reduced_chi2_median"] = *m.fit_reduced_chi2;
  return jm;
}

std::string photons_text(double p) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0e", p);
  std::string s = b;  // "2e+05" -> "2e5"
  const auto e = s.find("e+0");
  return e == std::string::npos ? s : s.substr(0, e) + "e" + s.substr(e + 3);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenes_path = std::string(NLOS_SOURCE_DIR) + "/assets/scenes/evaluation_scenes.txt";
  std::string out_dir = "out/scenes";
  std::size_t first = 0;  // 0 = all scenes
  SblSettings sbl;
  try {
    std::vector<cli::FlagSpec> specs = {
        {"scenes", "FILE", "scene file, one scene per line (default assets/scenes/evaluation_scenes.txt)"},
        {"out", "DIR", "output folder (default out/scenes)"},
        {"first", "N", "only the first N scenes"},
        {"seed-offset", "N", "add N to every scene's seed: another Poisson draw of the same scenes (the README's second draws: 1)"},
        {"check", "", "check every line of the scene file (objects, mask files, IRFs) and exit"},
        {"surface-step", "auto|scan|MM", "how finely every scene's surfaces are sampled, as nlos simulate --surface-step, where a line's CAPTURE does not say: auto (default), the finer of a quarter of the scan step and c dt / 4; scan, a quarter of the scan step, the simulator of every run before the step followed the bins"},
        {"lct-snr", "reference|auto|auto-unconvolved|restored-auto|shipped", "LCT's Wiener constant for every score: the reference's (default: 0.08 diffuse, 0.8 retroreflective); with shipped, as nlos reconstruct chooses it without --snr: the capture's at the reference's, each restoration's by GCV on it convolved with the IRF and never below the reference's (ideal-LCT's by GCV); with restored-auto, the capture's at the reference's (nlos reconstruct's default) and each restoration's by GCV on it convolved with the IRF (nlos reconstruct --snr auto; ideal-LCT's by GCV); with auto, the one GCV chooses for each cube, a restoration's from it convolved with the IRF, as nlos reconstruct --snr auto does: chosen from the capture, without the truth; with auto-unconvolved, GCV's for every cube as it is (--snr auto before restorations were scored convolved with the IRF)"},
        {"with-volume-em", "", "also score VEM-LCT, LCT of the restoration across pixels (nlos deconv --deconv volume-em, its defaults), against LCT and SBL-LCT, in a table of its own (CPU: about 0.2 s an iteration at 32 x 32 x 512)"},
        {"lct-snr-sweep", "", "also score LCT, SBL-LCT, RL-LCT, TK-LCT and ideal-LCT each at its best LCT Wiener constant of " + wiener_sweep_text() + " times the reference's (0.08 diffuse, 0.8 retroreflective; every other score is at 1), in SSIM and in PSNR: whether a verdict holds with every method at its best"},
    };
    const std::vector<cli::FlagSpec> sbl_specs = cli::sbl_flag_specs();  // the SBL settings of nlos deconv
    specs.insert(specs.end(), sbl_specs.begin(), sbl_specs.end());
    const auto parsed = cli::Arguments::for_program(
        "Usage: nlos_evaluate_scenes [flags]\n\nScores SBL-LCT, RL-LCT and TK-LCT against LCT on simulated scenes.", specs, argc, argv);
    if (!parsed) return 0;
    const cli::Arguments& a = *parsed;
    if (auto v = a.text("scenes")) scenes_path = *v;
    if (auto v = a.text("out")) out_dir = *v;
    if (auto n = a.integer("first")) {
      if (*n < 1) throw InputError("--first expects a positive number of scenes, got '" + *a.text("first") + "'");
      first = static_cast<std::size_t>(*n);
    }
    cli::apply_sbl_flags(a, sbl);
    std::vector<SceneCase> cases = read_scene_file(scenes_path);
    if (auto offset = a.integer_between("seed-offset", 0, 1000000))
      for (SceneCase& c : cases) c.seed += static_cast<unsigned>(*offset);
    if (auto step = a.text("surface-step"))
      for (SceneCase& c : cases)
        if (!c.surface_step_given) set_surface_step(*step, "--surface-step", c.scan);
    const bool sweep = a.flag("lct-snr-sweep");
    const bool with_volume_em = a.flag("with-volume-em");
    const std::string policy_name = a.text("lct-snr").value_or("reference");
    static constexpr std::pair<std::string_view, LctWienerPolicy> kPolicies[] = {
        {"reference", LctWienerPolicy::Reference},
        {"auto", LctWienerPolicy::Gcv},
        {"auto-unconvolved", LctWienerPolicy::GcvUnconvolved},
        {"restored-auto", LctWienerPolicy::RestoredByGcv},
        {"shipped", LctWienerPolicy::Shipped}};
    const auto* named = std::find_if(std::begin(kPolicies), std::end(kPolicies),
                                     [&](const auto& p) { return p.first == policy_name; });
    if (named == std::end(kPolicies))
      throw InputError("--lct-snr must be reference, auto, auto-unconvolved, restored-auto or shipped, got '" + policy_name + "'");
    const LctWienerPolicy policy = named->second;
    const bool gcv = policy != LctWienerPolicy::Reference;
    if (gcv && sweep)
      throw InputError("--lct-snr-sweep sweeps around the reference's constant: not with --lct-snr " + policy_name);
    if (a.flag("check")) {
      std::printf("%s: %zu scene%s, every line valid\n", scenes_path.c_str(), cases.size(), cases.size() == 1 ? "" : "s");
      return 0;
    }
    if (first && first < cases.size()) cases.resize(first);
    nlos::OutputFolder out(out_dir);
    std::ostringstream md;
    md << "| scene | IRF | capture | photons | bg/bin | ideal-LCT | LCT SSIM / PSNR | gated-LCT | SBL-LCT | RL-LCT | TK-LCT | SBL-LCT > LCT | mean abs shift SBL / RL / TK (raw) | "
          "mean FWHM SBL / RL / TK (raw, truth) | SBL closest and narrowest | FWHM error SBL / RL / TK | transient SSIM SBL / RL / TK (raw) |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::ostringstream vem_md;  // --with-volume-em: its table
    vem_md << "| scene | IRF | LCT | SBL-LCT | VEM-LCT | VEM-LCT > LCT | VEM-LCT > SBL-LCT | mean abs shift VEM / SBL | mean FWHM VEM / SBL (truth) | fit VEM / SBL | VEM iterations, seconds |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n";
    int vem_over_lct = 0, vem_over_sbl = 0;
    Json results = Json::array();
    std::vector<RgbImage> pictures;
    std::vector<std::string> captions;
    SceneTally tally;
    FitSpread fits;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const SceneCase& c = cases[i];
      std::printf("[%zu/%zu] %s ...\n", i + 1, cases.size(), c.name.c_str());
      std::fflush(stdout);
      std::vector<RgbImage> scene_pictures;
      const SceneScore r = evaluate(c, sbl, sweep, policy, with_volume_em, scene_pictures);
      tally.add(r);
      fits.add(r);
      md << "| " << c.name << " | " << c.irf << " | " << capture_text(c.scan) << " | " << photons_text(c.photons) << " | " << c.background << " | "
         << fixed_digits(r.ideal_ssim, 3) << " / " << fixed_digits(r.ideal_psnr_db, 1);
      auto image_cell = [&](double ssim, double psnr_db) { md << " | " << fixed_digits(ssim, 3) << " / " << fixed_digits(psnr_db, 1); };
      image_cell(r.methods[0].ssim, r.methods[0].psnr_db);  // LCT, then gated-LCT beside it, then the restorations
      image_cell(r.gated_ssim, r.gated_psnr_db);
      for (std::size_t k = 1; k < r.methods.size(); ++k) image_cell(r.methods[k].ssim, r.methods[k].psnr_db);
      const TransientSummary &raw = r.methods[0].transients, &sbl = r.methods[1].transients, &rl = r.methods[2].transients,
                             &tk = r.methods[3].transients;
      md << " | " << (r.image_verdict ? "yes" : "**no**") << (r.ideal_beats_lct() ? "" : " (ideal-LCT not either)") << " | " << fixed_digits(sbl.mean_abs_shift, 2) << " / " << fixed_digits(rl.mean_abs_shift, 2)
         << " / " << fixed_digits(tk.mean_abs_shift, 2) << " (" << fixed_digits(raw.mean_abs_shift, 2) << ") | " << fixed_digits(sbl.mean_fwhm, 2)
         << " / " << fixed_digits(rl.mean_fwhm, 2) << " / " << fixed_digits(tk.mean_fwhm, 2) << " (" << fixed_digits(raw.mean_fwhm, 2) << ", "
         << fixed_digits(r.truth_fwhm, 2) << ") | " << (r.transient_verdict() ? "yes" : "**no**")
         << (r.truth_narrower_than_baselines() ? "" : " (the truth wider than RL's or TK's)") << " | "
         << fixed_digits(sbl.mean_abs_fwhm_error, 2) << " / " << fixed_digits(rl.mean_abs_fwhm_error, 2) << " / "
         << fixed_digits(tk.mean_abs_fwhm_error, 2) << " | " << fixed_digits(sbl.mean_ssim, 3) << " / " << fixed_digits(rl.mean_ssim, 3)
         << " / " << fixed_digits(tk.mean_ssim, 3) << " (" << fixed_digits(raw.mean_ssim, 3) << ") |\n";
      std::printf("    LCT %.3f / %.1f dB, SBL-LCT %.3f / %.1f dB; shift SBL %.2f RL %.2f TK %.2f; FWHM SBL %.2f RL %.2f TK %.2f\n",
                  r.methods[0].ssim, r.methods[0].psnr_db, r.methods[1].ssim, r.methods[1].psnr_db, sbl.mean_abs_shift,
                  rl.mean_abs_shift, tk.mean_abs_shift, sbl.mean_fwhm, rl.mean_fwhm, tk.mean_fwhm);
      if (gcv)
        std::printf(!constant_by_gcv(policy, ScoredCube::Capture)
                        ? "    LCT Wiener constants, the restorations' and ideal-LCT's chosen by GCV: LCT %.3g, SBL-LCT %.3g, "
                          "RL-LCT %.3g, TK-LCT %.3g, ideal-LCT %.3g\n"
                        : "    LCT Wiener constants chosen by GCV: LCT %.3g, SBL-LCT %.3g, RL-LCT %.3g, TK-LCT %.3g, ideal-LCT %.3g\n",
                    r.methods[0].lct_snr, r.methods[1].lct_snr, r.methods[2].lct_snr, r.methods[3].lct_snr, r.ideal_lct_snr);
      std::printf("    fit to the counts (median reduced chi2): SBL %.3f, RL %.3f, TK %.3f, the truth %.3f\n",
                  *r.methods[1].fit_reduced_chi2, *r.methods[2].fit_reduced_chi2, *r.methods[3].fit_reduced_chi2,
                  r.truth_fit_reduced_chi2);
      if (r.volume_em) {
        const MethodScore& v = *r.volume_em;
        const MethodScore &lct = r.methods[0], &sbl_lct = r.methods[1];
        const bool over_lct = v.ssim > lct.ssim && v.psnr_db > lct.psnr_db;
        const bool over_sbl = v.ssim > sbl_lct.ssim && v.psnr_db > sbl_lct.psnr_db;
        vem_over_lct += over_lct;
        vem_over_sbl += over_sbl;
        std::printf("    VEM-LCT %.3f / %.1f dB (%d iterations, %.1f s); fit %.3f\n", v.ssim, v.psnr_db, r.volume_em_iterations,
                    r.volume_em_seconds, *v.fit_reduced_chi2);
        auto pair = [](double a, double b) { return fixed_digits(a, 3) + " / " + fixed_digits(b, 1); };
        vem_md << "| " << c.name << " | " << c.irf << " | " << pair(lct.ssim, lct.psnr_db) << " | " << pair(sbl_lct.ssim, sbl_lct.psnr_db)
               << " | " << pair(v.ssim, v.psnr_db) << " | " << (over_lct ? "yes" : "**no**") << " | " << (over_sbl ? "yes" : "no")
               << " | " << fixed_digits(v.transients.mean_abs_shift, 2) << " / " << fixed_digits(sbl_lct.transients.mean_abs_shift, 2)
               << " | " << fixed_digits(v.transients.mean_fwhm, 2) << " / " << fixed_digits(sbl_lct.transients.mean_fwhm, 2) << " ("
               << fixed_digits(r.truth_fwhm, 2) << ") | " << fixed_digits(*v.fit_reduced_chi2, 3) << " / "
               << fixed_digits(*sbl_lct.fit_reduced_chi2, 3) << " | " << r.volume_em_iterations << ", "
               << fixed_digits(r.volume_em_seconds, 1) << " |\n";
      }
      if (r.sbl_pixels_fallback > 0)
        std::printf("    SBL left %d pixel%s as %s input: a restoration that ran away or failed\n", r.sbl_pixels_fallback,
                    r.sbl_pixels_fallback == 1 ? "" : "s", r.sbl_pixels_fallback == 1 ? "its" : "their");
      if (r.sbl_pixels_at_cap > 0)
        std::printf("    SBL stopped at the iteration cap on %d of %d pixels (--sbl-iterations)\n", r.sbl_pixels_at_cap,
                    r.sbl_pixels_deconvolved);
      Json j = Json::object();
      j["name"] = c.name;
      j["scene"] = c.scene;
      j["irf"] = c.irf;
      j["photons"] = c.photons;
      j["background_per_bin"] = c.background;
      j["seed"] = static_cast<double>(c.seed);
      Json capture = Json::object();
      capture["grid"] = c.scan.n;
      capture["bins"] = c.scan.nt;
      capture["bin_ps"] = c.scan.bin_width_s * 1e12;
      capture["wall_half_width_m"] = c.scan.wall_half_width_m;
      capture["falloff"] = c.scan.falloff == Falloff::Diffuse ? "diffuse" : "retro";
      capture["surface_step"] = surface_step_name(c.scan);
      capture["surface_step_mm"] = surface_sample_step(c.scan) * 1e3;
      j["capture"] = capture;
      j["lct_wiener"] = lct_wiener_json_name(policy);
      for (const MethodScore& m : r.methods) j[m.name] = method_score_json(m);
      Json ideal = Json::object();
      ideal["ssim"] = r.ideal_ssim;
      ideal["psnr_db"] = r.ideal_psnr_db;
      ideal["lct_snr"] = r.ideal_lct_snr;
      if (r.ideal_best_wiener) ideal["best_wiener"] = best_wiener_json(*r.ideal_best_wiener);
      j["ideal-LCT"] = ideal;
      Json gated = Json::object();
      gated["ssim"] = r.gated_ssim;
      gated["psnr_db"] = r.gated_psnr_db;
      gated["lct_snr"] = r.gated_lct_snr;
      j["gated-LCT"] = gated;
      j["truth_mean_fwhm_bins"] = r.truth_fwhm;
      j["truth_fit_reduced_chi2_median"] = r.truth_fit_reduced_chi2;
      j["sbl_cpu_seconds_per_pixel"] = r.sbl_cpu_seconds_per_pixel;
      j["sbl_pixels_deconvolved"] = r.sbl_pixels_deconvolved;
      j["sbl_pixels_at_iteration_cap"] = r.sbl_pixels_at_cap;
      j["sbl_pixels_starved"] = r.sbl_pixels_starved;
      j["sbl_pixels_fallback"] = r.sbl_pixels_fallback;
      j["sbl_mean_iterations"] = r.sbl_mean_iterations;
      j["sbl_lct_beats_lct"] = r.image_verdict;
      j["sbl_lct_ssim_margin_over_lct"] = r.ssim_margin_over_lct();
      j["sbl_lct_reaches_papers_margin"] = r.reaches_papers_margin();
      j["sbl_closest"] = r.closest;
      j["sbl_narrowest"] = r.narrowest;
      j["sbl_closest_and_narrowest"] = r.transient_verdict();
      j["sbl_width_nearest_truth"] = r.width_nearest_truth;
      j["sbl_shape_nearest_truth"] = r.shape_nearest_truth;
      j["ideal_lct_beats_lct"] = r.ideal_beats_lct();
      j["ideal_lct_leaves_papers_margin"] = r.ideal_leaves_papers_margin();
      j["truth_narrower_than_rl_and_tk"] = r.truth_narrower_than_baselines();
      const TransientMargins margins = r.transient_margins_over_baselines();
      j["sbl_shift_margin_ps"] = margins.shift_ps;
      j["sbl_fwhm_margin_ps"] = margins.fwhm_ps;
      j["sbl_fwhm_ratio"] = margins.fwhm_ratio;
      j["sbl_reaches_papers_shift_margin"] = margins.reaches_shift();
      j["sbl_reaches_papers_fwhm_margin"] = margins.reaches_fwhm();
      j["ideal_leaves_papers_shift_margin"] = r.ideal_leaves_papers_shift_margin();
      j["ideal_leaves_papers_fwhm_margin"] = r.ideal_leaves_papers_fwhm_margin();
      if (r.volume_em) {
        Json jm = method_score_json(*r.volume_em);
        jm["iterations"] = r.volume_em_iterations;
        jm["seconds"] = r.volume_em_seconds;
        j[r.volume_em->name] = jm;
      }
      results.push_back(j);
      for (std::size_t k = 0; k < kPictureLabels.size(); ++k) {
        pictures.push_back(scene_pictures[k]);
        captions.push_back(std::to_string(i + 1) + " " + kPictureLabels[k]);
      }
    }
    md << "\nSBL-LCT above LCT in SSIM and PSNR on " << tally.image_wins << " of " << cases.size()
       << " scenes (above gated-LCT on " << tally.over_gated_wins << "; by at least the paper's SSIM margin, +"
       << fixed_digits(kPaperSsimMarginOverLct, 4) << " on its F, on " << tally.margin_wins << "); SBL's transients closest and narrowest (mean over the 64 brightest pixels) on " << tally.transient_wins << " of "
       << cases.size() << " (closest on " << tally.closest_wins << ", narrowest on " << tally.narrowest_wins
       << "); SBL's widths nearest the truth's (mean |FWHM - the truth's| per pixel) on " << tally.width_wins
       << ", its shapes most like the truth's (mean 1-D SSIM) on " << tally.shape_wins
       << ". Where a perfect restoration would win: ideal-LCT is above LCT in SSIM and PSNR on " << tally.ideal_image_wins
       << " scenes and SBL-LCT on " << tally.image_wins_there << " of them; ideal-LCT leaves the paper's margin on " << tally.ideal_margin_room
       << " and SBL-LCT reaches it on " << tally.margin_wins_there << " of them; the truth's transients are narrower than RL's and Tikhonov's on "
       << tally.truth_narrowest << " and SBL's on " << tally.narrowest_wins_there << " of them (a perfect restoration is always closest). "
       << "The paper's Table 2 margins (SBL over the better of RL and Tikhonov, " << fixed_digits(kPaperShiftMarginPs, 0)
       << " ps of shift and " << fixed_digits(kPaperFwhmMarginPs, 2) << " ps of FWHM, " << fixed_digits(kPaperShiftMarginPs / kPaperBinPs, 0)
       << " and " << fixed_digits(kPaperFwhmMarginPs / kPaperBinPs, 2) << " of its " << fixed_digits(kPaperBinPs, 0)
       << " ps bins): the shift's reached on "
       << tally.shift_margin_wins << ", room for it on " << tally.shift_margin_room << " and reached on " << tally.shift_margin_wins_there
       << " of them; the FWHM's reached on " << tally.fwhm_margin_wins << ", room for it on " << tally.fwhm_margin_room
       << " and reached on " << tally.fwhm_margin_wins_there << " of them; the FWHM ratio at least the paper's "
       << fixed_digits(kPaperFwhmRatio, 2) << " on " << tally.fwhm_ratio_wins << ". ideal-LCT: LCT of the simulation's transients before the IRF and the noise, what a perfect "
          "restoration would score. gated-LCT: LCT of the capture gated to the restoration's windows with its background removed, what every restoration starts from. Transient columns: raw, the capture's own transients over the same window (background included); truth, the "
          "simulation's transients before the IRF and the noise.\n";
    md << "\n" << fits.sentence() << "\n";
    if (with_volume_em)
      md << "\nThe restoration across pixels (`--deconv volume-em`, its defaults; outside the verdicts above): VEM-LCT above LCT in SSIM and PSNR on "
         << vem_over_lct << " of " << cases.size() << " scenes, above SBL-LCT in both on " << vem_over_sbl << ".\n\n" << vem_md.str();
    if (tally.swept > 0)
      md << "\nEvery method at its best LCT Wiener constant (" << wiener_sweep_text()
         << " times the reference's; the best SSIM and the best PSNR each at its own): SBL-LCT above LCT in SSIM and PSNR on "
         << tally.image_wins_at_best_wiener << " of " << tally.swept << " (" << tally.swept_image_wins
         << " at the reference's), by the paper's margin on " << tally.margin_wins_at_best_wiener << " ("
         << tally.swept_margin_wins << "); RL-LCT or TK-LCT above SBL-LCT in SSIM on " << tally.baseline_higher_at_best_wiener
         << " (" << tally.swept_baseline_higher << "); LCT of the capture best at another constant than the reference's on "
         << tally.lct_best_elsewhere << "; ideal-LCT above LCT in SSIM and PSNR on " << tally.ideal_wins_at_best_wiener
         << " (" << tally.ideal_swept_wins << ").\n";
    {
      std::ofstream f(out.stage("scenes.md"));
      f << "# SBL-LCT on scenes beyond the paper's\n\nScenes: `" << scenes_path << "`. LCT: diffuse, " << (gcv ? std::string("t^4 (retroreflective captures: t^2), the Wiener constant ") + lct_wiener_description(policy) + ". " : std::string("snr 0.08 (retroreflective captures: t^2, snr 0.8). "))
        << "Restorations with the simulation's IRF and the defaults of `nlos deconv`; SBL coupling " << sbl.coupling << (sbl.coupling_later() == sbl.coupling_range ? " over +-" + std::to_string(sbl.coupling_range) : " over " + std::to_string(sbl.coupling_range) + " bins earlier and " + std::to_string(sbl.coupling_later()) + " later") << " bins" << (sbl.coupling_range_in_16ps_bins ? " of 16 ps (rescaled to each capture's bins)" : "") << (sbl.coupling_range_in_16ps_bins && sbl.narrow_peak_rise_ps > 0 ? " or +-1 behind an IRF that rises within " + std::to_string(static_cast<long>(sbl.narrow_peak_rise_ps)) + " ps and falls at least 2.25 times as slowly" : std::string())
        << " averaging their " << coupling_average_name(sbl.coupling_average) << (sbl.coupling_average == CouplingAverage::Certainty && sbl.certainty_power != 1 ? " (weight to the power " + fixed_digits(sbl.certainty_power, 2) + ")" : std::string()) << ", neighbourhood " << sbl.neighbourhood << (sbl.starved_photons > 0 ? " (one grid step more, the coupling range halved, where a window's neighbourhood holds fewer than " + std::to_string(static_cast<long>(sbl.starved_photons)) + " signal photons)" : std::string()) << ", prune " << sbl.prune_threshold << ", model error " << sbl.model_error << ", residual " << (sbl.keep_residual ? "on" : "off") << ", beam " << sbl.restoring_beam_bins << (sbl.restoring_beam_in_16ps_bins ? " bins of 16 ps" : " bins") << (sbl.restoring_beam_in_16ps_bins && sbl.narrow_peak_rise_ps > 0 ? " (none behind such a narrow peak)" : std::string()) << ", decay atoms " << (sbl.decay_atom_bins > 0 ? std::to_string(sbl.decay_atom_bins) + " bins" : std::string("off")) << ", step atoms " << (sbl.step_atom_bins > 0 ? std::to_string(sbl.step_atom_bins) + (sbl.step_atom_in_16ps_bins ? " bins of 16 ps" : " bins") : std::string("off")) << ", update " << sbl_update_name(sbl.update) << ", noise " << noise_model_name(sbl.noise) << ", at most " << sbl.max_iterations << " iterations, tolerance " << sbl.tolerance << ".\n\n"
        << md.str();
    }
    write_json_file(out.stage("scenes.json"), results);
    write_png(out.stage("scenes.png"), labelled_grid(pictures, captions, 2 * kPictureLabels.size()));
    for (const auto& f : out.commit()) std::printf("wrote %s\n", f.c_str());
    std::printf("\n%s", md.str().c_str());
  } catch (const nlos::InputError& e) {
    std::fprintf(stderr, "nlos_evaluate_scenes: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
