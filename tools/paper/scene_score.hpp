// A scene's scores and the verdicts the restoration is judged by, shared by the scene
// evaluation (evaluate_scenes.cpp, which computes them) and the summary of its runs
// (summarise_scenes.cpp, which reads them back from scenes.json), so that both count alike.
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "io/json_writer.hpp"
#include "metrics/transient_summary.hpp"
#include "papers_margins.hpp"

namespace nlos {

// The LCT Wiener constants the evaluation's sweep tries (nlos_evaluate_scenes
// --lct-snr-sweep), as multiples of the reference's (0.08 for diffuse captures, 0.8 for
// retroreflective ones: algorithms.md), at which every other score is taken. The best
// constant differs by scene and by method (a sparse restoration wants more regularisation
// than a smooth one), so a verdict that holds only at the reference's could be its artefact.
inline constexpr std::array<double, 5> kWienerSweepFactors = {0.25, 1, 4, 16, 64};

// A method's best front view over the sweep: the best SSIM and the best PSNR, each at its
// own constant, so that every method, LCT of the capture included, is scored at its best.
struct BestWiener {
  double ssim = 0, ssim_snr = 0, psnr_db = 0, psnr_snr = 0;
};

// kWienerSweepFactors as text, joined by `last` before the final one: "1/4, 1, 4, 16 and 64".
std::string wiener_sweep_text(const std::string& last = "and");

struct MethodScore {
  std::string name;
  double ssim = 0, psnr_db = 0;
  double lct_snr = 0;  // the LCT Wiener constant of those scores: the reference's, or its cube's GCV choice
  TransientSummary transients;        // of the restoration (raw for LCT)
  std::optional<BestWiener> best_wiener;  // with the sweep only
  // A restoration's fit to the counts: the median over the pixels of its reduced chi-square
  // (deconv/restoration_fit.hpp); none for LCT.
  std::optional<double> fit_reduced_chi2;
};

// LCT's Wiener constant for every score of a run (--lct-snr):
//   Reference:      the reference's, 0.08 diffuse and 0.8 retroreflective;
//   Gcv:            GCV's for each cube, a restoration's scored convolved back with the IRF,
//                   as nlos reconstruct --snr auto chooses (--lct-snr auto);
//   GcvUnconvolved: GCV's for each cube as it is, restorations too (--lct-snr auto-unconvolved:
//                   --snr auto before restorations were scored convolved with the IRF);
//   RestoredByGcv:  the capture's (LCT, gated-LCT) at the reference's, as nlos reconstruct
//                   without --snr; a restoration's as under Gcv, as nlos reconstruct --deconv
//                   METHOD --snr auto; ideal-LCT's as under Gcv (--lct-snr restored-auto);
//   Shipped:        as nlos reconstruct chooses without --snr: as RestoredByGcv, but no
//                   restoration's constant below the reference's (--lct-snr shipped).
enum class LctWienerPolicy { Reference, Gcv, GcvUnconvolved, RestoredByGcv, Shipped };
// Its name in scenes.json ("reference", "gcv_irf_convolved", "gcv", "reference_capture_gcv_restored",
// "shipped":
// the name of the unconvolved policy is the one runs before the convolution wrote) and a phrase for tables.
const char* lct_wiener_json_name(LctWienerPolicy p);
LctWienerPolicy lct_wiener_from_json_name(const std::string& name, const std::string& where);
const char* lct_wiener_description(LctWienerPolicy p);

// The kinds of cube a scene's LCTs reconstruct: the capture (LCT; gated-LCT, the capture
// gated with its background removed, as --deconv none gives it), a restoration (SBL, RL,
// Tikhonov) and the simulation's transients before the IRF and the noise (ideal-LCT).
enum class ScoredCube { Capture, Restoration, Ideal };
// Whether `policy` reconstructs a cube of `kind` at GCV's constant, and whether GCV then
// scores it convolved with the IRF.
bool constant_by_gcv(LctWienerPolicy policy, ScoredCube kind);
bool scored_convolved_with_irf(LctWienerPolicy policy, ScoredCube kind);
// Whether GCV's choice for a cube of `kind` is raised to the reference's constant where it lies below.
bool floored_at_reference(LctWienerPolicy policy, ScoredCube kind);

struct SceneScore {
  std::vector<MethodScore> methods;  // LCT, SBL-LCT, RL-LCT, TK-LCT
  // How every LCT of the scene got its Wiener constant (nlos_evaluate_scenes --lct-snr).
  LctWienerPolicy lct_wiener = LctWienerPolicy::Reference;
  // LCT of the transients before the IRF and the noise (the simulation's impulse cube): what
  // a perfect restoration would score, so ideal - LCT is all any restoration can gain.
  double ideal_ssim = 0, ideal_psnr_db = 0, ideal_lct_snr = 0;
  std::optional<BestWiener> ideal_best_wiener;  // with the sweep (runs before it swept the four methods only)
  // LCT of the capture gated and with its background removed (nlos deconv's `none`): the
  // input every restoration starts from, so SBL-LCT minus gated-LCT is what the restoration
  // itself adds, and gated-LCT minus LCT what the gating and the background removal cost.
  double gated_ssim = 0, gated_psnr_db = 0, gated_lct_snr = 0;
  // The truth's own mean FWHM over the same pixels and window: an extended surface returns
  // over a run of bins, so a restoration far narrower than this is sharper than the truth.
  double truth_fwhm = 0;
  // The same fit for the truth's own transients (the simulation's before the IRF): what a
  // restoration that explains the counts exactly as well as the truth scores.
  double truth_fit_reduced_chi2 = 0;
  double bin_ps = 0;          // the capture's bin width: the transient margins are in picoseconds
  // How the simulator sampled the scene's surfaces (nlos simulate --surface-step): "auto", or
  // "scan" for runs before the step followed the bins, which did not record it.
  std::string surface_step = "auto";
  bool measured_irf = false;  // behind the bundled measured IRF (the tallies split on it)
  double sbl_cpu_seconds_per_pixel = 0;
  // SBL's convergence: the pixels it deconvolved, those stopped at the iteration cap (the
  // decay atoms leave many there, README), and the mean iterations.
  int sbl_pixels_deconvolved = 0, sbl_pixels_at_cap = 0;
  double sbl_mean_iterations = 0;
  // Pixels restored as photon-starved (--sbl-starved-photons); a scene with none is restored
  // exactly as without the option.
  int sbl_pixels_starved = 0;
  // Pixels left as their input (a posterior that failed, or a restoration that ran away).
  int sbl_pixels_fallback = 0;
  // With nlos_evaluate_scenes --with-volume-em: LCT of the restoration across pixels
  // (deconv/volume_em.hpp), scored as the others but outside the verdicts, and its seconds.
  std::optional<MethodScore> volume_em;
  double volume_em_seconds = 0;
  int volume_em_iterations = 0;

  // The verdicts (decide_verdicts sets them from the figures above).
  bool image_verdict = false;      // SBL-LCT above LCT in SSIM and PSNR
  bool closest = false, narrowest = false;  // the transient verdict's two halves
  // Two views of the transients beside the verdict: SBL's widths nearest the truth's (per
  // pixel, where "narrowest" rewards a restoration sharper than the truth), and SBL's shapes
  // most like the truth's (1-D SSIM).
  bool width_nearest_truth = false, shape_nearest_truth = false;

  double ssim_margin_over_lct() const { return methods[1].ssim - methods[0].ssim; }
  bool reaches_papers_margin() const { return image_verdict && ssim_margin_over_lct() >= kPaperSsimMarginOverLct; }
  bool above_gated() const { return methods[1].ssim > gated_ssim && methods[1].psnr_db > gated_psnr_db; }
  bool transient_verdict() const { return closest && narrowest; }
  // What a perfect restoration would win, so that a verdict lost where no restoration can win
  // it reads apart from one lost where there was room: ideal-LCT above LCT in SSIM and PSNR
  // (behind a narrow IRF at some backgrounds LCT of the capture scores above it, README), by
  // the paper's margin or more, and the truth's own transients narrower than RL's and
  // Tikhonov's (behind a narrow IRF theirs are sharper than the truth). A perfect restoration
  // is always closest (its shift is 0), so that half has no such bound.
  bool ideal_beats_lct() const { return ideal_ssim > methods[0].ssim && ideal_psnr_db > methods[0].psnr_db; }
  bool ideal_leaves_papers_margin() const {
    return ideal_beats_lct() && ideal_ssim - methods[0].ssim >= kPaperSsimMarginOverLct;
  }
  // The better of RL's and Tikhonov's transients: the nearer mean |shift|, the narrower mean FWHM.
  double best_baseline_shift() const { return std::min(methods[2].transients.mean_abs_shift, methods[3].transients.mean_abs_shift); }
  double best_baseline_fwhm() const { return std::min(methods[2].transients.mean_fwhm, methods[3].transients.mean_fwhm); }
  bool truth_narrower_than_baselines() const { return truth_fwhm < best_baseline_fwhm(); }
  // SBL's transient margins over the better of RL and Tikhonov, against the paper's Table 2
  // (papers_margins.hpp), and where a perfect restoration would reach them: its shift is 0
  // and its width the truth's.
  TransientMargins transient_margins_over_baselines() const {
    const TransientSummary &sbl = methods[1].transients, &rl = methods[2].transients, &tk = methods[3].transients;
    return transient_margins(sbl.mean_abs_shift, sbl.mean_fwhm, rl.mean_abs_shift, rl.mean_fwhm, tk.mean_abs_shift,
                             tk.mean_fwhm, bin_ps);
  }
  bool ideal_leaves_papers_shift_margin() const { return best_baseline_shift() * bin_ps >= kPaperShiftMarginPs; }
  bool ideal_leaves_papers_fwhm_margin() const { return (best_baseline_fwhm() - truth_fwhm) * bin_ps >= kPaperFwhmMarginPs; }
  bool baseline_picture_higher() const { return std::max(methods[2].ssim, methods[3].ssim) > methods[1].ssim; }
  // The image verdicts with every method at its best Wiener constant (kWienerSweepFactors);
  // only where the scene was swept (every method then holds best_wiener).
  bool swept() const { return methods[0].best_wiener.has_value(); }
  bool image_verdict_at_best_wiener() const {
    return methods[1].best_wiener->ssim > methods[0].best_wiener->ssim &&
           methods[1].best_wiener->psnr_db > methods[0].best_wiener->psnr_db;
  }
  bool reaches_papers_margin_at_best_wiener() const {
    return image_verdict_at_best_wiener() &&
           methods[1].best_wiener->ssim - methods[0].best_wiener->ssim >= kPaperSsimMarginOverLct;
  }
  bool ideal_beats_lct_at_best_wiener() const {
    return ideal_best_wiener->ssim > methods[0].best_wiener->ssim && ideal_best_wiener->psnr_db > methods[0].best_wiener->psnr_db;
  }
  bool baseline_picture_higher_at_best_wiener() const {
    return std::max(methods[2].best_wiener->ssim, methods[3].best_wiener->ssim) > methods[1].best_wiener->ssim;
  }
};

// Sets the verdicts of `s` from its figures (methods in the order LCT, SBL-LCT, RL-LCT, TK-LCT).
void decide_verdicts(SceneScore& s);

// One scene of a scenes.json (an element of its array) read back, its verdicts decided again
// from its figures; InputError naming `where` and the member missing.
SceneScore scene_score_from_json(const Json& scene, const std::string& where);

// The counts of the summary line and of the summary table, over any number of scenes.
struct SceneTally {
  int scenes = 0, image_wins = 0, over_gated_wins = 0, margin_wins = 0, closest_wins = 0, narrowest_wins = 0,
      transient_wins = 0, width_wins = 0, shape_wins = 0, baseline_picture_higher = 0;
  // The same verdicts where a perfect restoration would win them (SceneScore::ideal_beats_lct).
  int ideal_image_wins = 0, image_wins_there = 0, ideal_margin_room = 0, margin_wins_there = 0, truth_narrowest = 0,
      narrowest_wins_there = 0;
  // The paper's Table 2 margins (SceneScore::transient_margins_over_baselines): reached, where
  // a perfect restoration would reach them, and reached there; the width's also as a ratio.
  int shift_margin_wins = 0, shift_margin_room = 0, shift_margin_wins_there = 0, fwhm_margin_wins = 0, fwhm_margin_room = 0,
      fwhm_margin_wins_there = 0, fwhm_ratio_wins = 0;
  // The swept scenes (SceneScore::swept): the image verdicts there at the reference's Wiener
  // constant and with every method at its best, and where LCT of the capture is best at
  // another constant than the reference's (in SSIM).
  int swept = 0, swept_image_wins = 0, image_wins_at_best_wiener = 0, swept_margin_wins = 0,
      margin_wins_at_best_wiener = 0, swept_baseline_higher = 0, baseline_higher_at_best_wiener = 0,
      lct_best_elsewhere = 0;
  // The swept scenes whose ideal-LCT was swept too: a perfect restoration above LCT at the
  // reference's constant and with both at their best.
  int ideal_swept = 0, ideal_swept_wins = 0, ideal_wins_at_best_wiener = 0;
  void add(const SceneScore& s);
  void add(const SceneTally& t);
};

}  // namespace nlos
