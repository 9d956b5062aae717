#include "scene_score.hpp"

#include <algorithm>
#include <array>
#include <cstdio>

#include "core/errors.hpp"

namespace nlos {

std::string wiener_sweep_text(const std::string& last) {
  std::string text;
  for (std::size_t k = 0; k < kWienerSweepFactors.size(); ++k) {
    const double f = kWienerSweepFactors[k];
    char b[16];
    std::snprintf(b, sizeof b, f < 1 ? "1/%g" : "%g", f < 1 ? 1 / f : f);
    text += (k == 0 ? "" : k + 1 == kWienerSweepFactors.size() ? " " + last + " " : ", ") + b;
  }
  return text;
}

const char* lct_wiener_json_name(LctWienerPolicy p) {
  switch (p) {
    case LctWienerPolicy::Reference: return "reference";
    case LctWienerPolicy::Gcv: return "gcv_irf_convolved";
    case LctWienerPolicy::GcvUnconvolved: return "gcv";
    case LctWienerPolicy::RestoredByGcv: return "reference_capture_gcv_restored";
    case LctWienerPolicy::Shipped: return "shipped";
  }
  return "reference";
}

LctWienerPolicy lct_wiener_from_json_name(const std::string& name, const std::string& where) {
  for (LctWienerPolicy p : {LctWienerPolicy::Reference, LctWienerPolicy::Gcv, LctWienerPolicy::GcvUnconvolved,
                            LctWienerPolicy::RestoredByGcv, LctWienerPolicy::Shipped})
    if (name == lct_wiener_json_name(p)) return p;
  throw InputError(where +
                   ": \"lct_wiener\" must be \"reference\", \"gcv_irf_convolved\", \"gcv\", "
                   "\"reference_capture_gcv_restored\" or \"shipped\", got \"" + name + "\"");
}

const char* lct_wiener_description(LctWienerPolicy p) {
  switch (p) {
    case LctWienerPolicy::Reference: return "the reference's, 0.08 diffuse and 0.8 retroreflective";
    case LctWienerPolicy::Gcv:
      return "chosen for each cube by GCV, a restoration's scored convolved with the IRF (--lct-snr auto, as nlos "
             "reconstruct --snr auto)";
    case LctWienerPolicy::GcvUnconvolved:
      return "chosen for each cube by GCV, restorations scored as they are (--lct-snr auto-unconvolved)";
    case LctWienerPolicy::RestoredByGcv:
      return "the capture's at the reference's (0.08 diffuse, 0.8 retroreflective, as nlos reconstruct without "
             "--snr), a restoration's by GCV on it convolved with the IRF (as --snr auto), ideal-LCT's by GCV "
             "(--lct-snr restored-auto)";
    case LctWienerPolicy::Shipped:
      return "as nlos reconstruct chooses it without --snr: the capture's at the reference's (0.08 diffuse, 0.8 "
             "retroreflective), a restoration's by GCV on it convolved with the IRF and never below the "
             "reference's, ideal-LCT's by GCV (--lct-snr shipped)";
  }
  return "";
}

bool constant_by_gcv(LctWienerPolicy policy, ScoredCube kind) {
  switch (policy) {
    case LctWienerPolicy::Reference: return false;
    case LctWienerPolicy::Gcv:
    case LctWienerPolicy::GcvUnconvolved: return true;
    case LctWienerPolicy::RestoredByGcv:
    case LctWienerPolicy::Shipped: return kind != ScoredCube::Capture;
  }
  return false;
}

bool floored_at_reference(LctWienerPolicy policy, ScoredCube kind) {
  return policy == LctWienerPolicy::Shipped && kind == ScoredCube::Restoration;
}

bool scored_convolved_with_irf(LctWienerPolicy policy, ScoredCube kind) {
  return kind == ScoredCube::Restoration && (policy == LctWienerPolicy::Gcv || policy == LctWienerPolicy::RestoredByGcv ||
                                             policy == LctWienerPolicy::Shipped);
}

void decide_verdicts(SceneScore& s) {
  const MethodScore &lct = s.methods[0], &sbl = s.methods[1], &rl = s.methods[2], &tk = s.methods[3];
  s.image_verdict = sbl.ssim > lct.ssim && sbl.psnr_db > lct.psnr_db;
  s.closest = sbl.transients.mean_abs_shift < std::min(rl.transients.mean_abs_shift, tk.transients.mean_abs_shift);
  s.narrowest = sbl.transients.mean_fwhm < std::min(rl.transients.mean_fwhm, tk.transients.mean_fwhm);
  s.width_nearest_truth =
      sbl.transients.mean_abs_fwhm_error < std::min(rl.transients.mean_abs_fwhm_error, tk.transients.mean_abs_fwhm_error);
  s.shape_nearest_truth = sbl.transients.mean_ssim > std::max(rl.transients.mean_ssim, tk.transients.mean_ssim);
}

namespace {

const Json& member(const Json& object, const std::string& key, const std::string& where) {
  const Json* v = object.find(key);
  if (!v) throw InputError(where + ": no \"" + key + "\"");
  return *v;
}

double number_of(const Json& object, const std::string& key, const std::string& where) {
  const double* v = member(object, key, where).number();
  if (!v) throw InputError(where + ": \"" + key + "\" is not a number");
  return *v;
}

// The "best_wiener" object under `owner`, where the scene was swept.
std::optional<BestWiener> best_wiener_from_json(const Json& owner, const std::string& where) {
  const Json* best = owner.find("best_wiener");
  if (!best) return std::nullopt;
  const std::string in = where + " best_wiener";
  return BestWiener{number_of(*best, "ssim", in), number_of(*best, "ssim_snr", in), number_of(*best, "psnr_db", in),
                    number_of(*best, "psnr_snr", in)};
}

}  // namespace

SceneScore scene_score_from_json(const Json& scene, const std::string& where) {
  SceneScore s;
  for (const char* name : {"LCT", "SBL-LCT", "RL-LCT", "TK-LCT"}) {
    const Json& m = member(scene, name, where);
    const std::string at = where + " " + name;
    MethodScore score;
    score.name = name;
    score.ssim = number_of(m, "ssim", at);
    score.psnr_db = number_of(m, "psnr_db", at);
    score.transients.mean_abs_shift = number_of(m, "mean_abs_shift_bins", at);
    score.transients.mean_fwhm = number_of(m, "mean_fwhm_bins", at);
    score.transients.mean_abs_fwhm_error = number_of(m, "mean_abs_fwhm_error_bins", at);
    score.transients.mean_ssim = number_of(m, "mean_transient_ssim", at);
    score.best_wiener = best_wiener_from_json(m, at);
    s.methods.push_back(score);
  }
  // Runs before --lct-snr auto held neither member: all at the reference's constant.
  if (const Json* policy = scene.find("lct_wiener")) {
    if (!policy->text()) throw InputError(where + ": \"lct_wiener\" must be a name");
    s.lct_wiener = lct_wiener_from_json_name(*policy->text(), where);
  }
  const Json& ideal = member(scene, "ideal-LCT", where);
  s.ideal_ssim = number_of(ideal, "ssim", where + " ideal-LCT");
  s.ideal_psnr_db = number_of(ideal, "psnr_db", where + " ideal-LCT");
  s.ideal_best_wiener = best_wiener_from_json(ideal, where + " ideal-LCT");
  const Json& gated = member(scene, "gated-LCT", where);
  s.gated_ssim = number_of(gated, "ssim", where + " gated-LCT");
  s.gated_psnr_db = number_of(gated, "psnr_db", where + " gated-LCT");
  s.truth_fwhm = number_of(scene, "truth_mean_fwhm_bins", where);
  const Json& capture = member(scene, "capture", where);
  s.bin_ps = number_of(capture, "bin_ps", where + " capture");
  s.surface_step = "scan";  // runs before the surface step followed the bins did not record it
  if (const Json* step = capture.find("surface_step")) {
    if (!step->text()) throw InputError(where + " capture: \"surface_step\" must be a name");
    s.surface_step = *step->text();
  }
  const std::string* irf = member(scene, "irf", where).text();
  if (!irf) throw InputError(where + ": \"irf\" is not a string");
  s.measured_irf = *irf == "measured";
  s.sbl_cpu_seconds_per_pixel = number_of(scene, "sbl_cpu_seconds_per_pixel", where);
  const bool any_swept = std::any_of(s.methods.begin(), s.methods.end(), [](const MethodScore& m) { return m.best_wiener.has_value(); });
  const bool all_swept = std::all_of(s.methods.begin(), s.methods.end(), [](const MethodScore& m) { return m.best_wiener.has_value(); });
  if (any_swept && !all_swept) throw InputError(where + ": \"best_wiener\" on some methods only");
  if (s.ideal_best_wiener && !all_swept) throw InputError(where + ": \"best_wiener\" on ideal-LCT but not on the methods");
  decide_verdicts(s);
  return s;
}

void SceneTally::add(const SceneScore& s) {
  scenes += 1;
  image_wins += s.image_verdict;
  over_gated_wins += s.above_gated();
  margin_wins += s.reaches_papers_margin();
  closest_wins += s.closest;
  narrowest_wins += s.narrowest;
  transient_wins += s.transient_verdict();
  width_wins += s.width_nearest_truth;
  shape_wins += s.shape_nearest_truth;
  baseline_picture_higher += s.baseline_picture_higher();
  ideal_image_wins += s.ideal_beats_lct();
  image_wins_there += s.ideal_beats_lct() && s.image_verdict;
  ideal_margin_room += s.ideal_leaves_papers_margin();
  margin_wins_there += s.ideal_leaves_papers_margin() && s.reaches_papers_margin();
  truth_narrowest += s.truth_narrower_than_baselines();
  narrowest_wins_there += s.truth_narrower_than_baselines() && s.narrowest;
  const TransientMargins m = s.transient_margins_over_baselines();
  shift_margin_wins += m.reaches_shift();
  shift_margin_room += s.ideal_leaves_papers_shift_margin();
  shift_margin_wins_there += s.ideal_leaves_papers_shift_margin() && m.reaches_shift();
  fwhm_margin_wins += m.reaches_fwhm();
  fwhm_margin_room += s.ideal_leaves_papers_fwhm_margin();
  fwhm_margin_wins_there += s.ideal_leaves_papers_fwhm_margin() && m.reaches_fwhm();
  fwhm_ratio_wins += m.reaches_fwhm_ratio();
  if (s.swept()) {
    swept += 1;
    swept_image_wins += s.image_verdict;
    image_wins_at_best_wiener += s.image_verdict_at_best_wiener();
    swept_margin_wins += s.reaches_papers_margin();
    margin_wins_at_best_wiener += s.reaches_papers_margin_at_best_wiener();
    swept_baseline_higher += s.baseline_picture_higher();
    baseline_higher_at_best_wiener += s.baseline_picture_higher_at_best_wiener();
    lct_best_elsewhere += s.methods[0].best_wiener->ssim > s.methods[0].ssim;
    if (s.ideal_best_wiener) {
      ideal_swept += 1;
      ideal_swept_wins += s.ideal_beats_lct();
      ideal_wins_at_best_wiener += s.ideal_beats_lct_at_best_wiener();
    }
  }
}

// Every count of the tally, summed: a count added to SceneTally belongs here as well.
void SceneTally::add(const SceneTally& t) {
  const std::array<std::pair<int*, int>, 34> sums = {{{&scenes, t.scenes},
                                                      {&image_wins, t.image_wins},
                                                      {&over_gated_wins, t.over_gated_wins},
                                                      {&margin_wins, t.margin_wins},
                                                      {&closest_wins, t.closest_wins},
                                                      {&narrowest_wins, t.narrowest_wins},
                                                      {&transient_wins, t.transient_wins},
                                                      {&width_wins, t.width_wins},
                                                      {&shape_wins, t.shape_wins},
                                                      {&baseline_picture_higher, t.baseline_picture_higher},
                                                      {&ideal_image_wins, t.ideal_image_wins},
                                                      {&image_wins_there, t.image_wins_there},
                                                      {&ideal_margin_room, t.ideal_margin_room},
                                                      {&margin_wins_there, t.margin_wins_there},
                                                      {&truth_narrowest, t.truth_narrowest},
                                                      {&narrowest_wins_there, t.narrowest_wins_there},
                                                      {&shift_margin_wins, t.shift_margin_wins},
                                                      {&shift_margin_room, t.shift_margin_room},
                                                      {&shift_margin_wins_there, t.shift_margin_wins_there},
                                                      {&fwhm_margin_wins, t.fwhm_margin_wins},
                                                      {&fwhm_margin_room, t.fwhm_margin_room},
                                                      {&fwhm_margin_wins_there, t.fwhm_margin_wins_there},
                                                      {&fwhm_ratio_wins, t.fwhm_ratio_wins},
                                                      {&swept, t.swept},
                                                      {&swept_image_wins, t.swept_image_wins},
                                                      {&image_wins_at_best_wiener, t.image_wins_at_best_wiener},
                                                      {&swept_margin_wins, t.swept_margin_wins},
                                                      {&margin_wins_at_best_wiener, t.margin_wins_at_best_wiener},
                                                      {&swept_baseline_higher, t.swept_baseline_higher},
                                                      {&baseline_higher_at_best_wiener, t.baseline_higher_at_best_wiener},
                                                      {&lct_best_elsewhere, t.lct_best_elsewhere},
                                                      {&ideal_swept, t.ideal_swept},
                                                      {&ideal_swept_wins, t.ideal_swept_wins},
                                                      {&ideal_wins_at_best_wiener, t.ideal_wins_at_best_wiener}}};
  for (const auto& [sum, part] : sums) *sum += part;
}

}  // namespace nlos
