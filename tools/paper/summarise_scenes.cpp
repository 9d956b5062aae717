// Sums up runs of the scene evaluation: reads each run's scenes.json (what
// nlos_evaluate_scenes --out DIR wrote) and prints one Markdown row per run and the totals,
// split by IRF (the measured one, the others), with the verdicts decided again from the
// figures (scene_score.hpp), so runs written before a count was added are counted alike.
// A second table holds the paper's Table 2 margins (papers_margins.hpp): SBL's peak shift and
// FWHM over the better of RL and Tikhonov, in picoseconds, against the paper's.
// With --by-regime it also prints the scenes of every run together by regime (the IRF, then
// the kind of scene, from each scene's spec, photons and background). The README's tables of
// the hold-out sets are its output.
//
//   nlos_summarise_scenes [--by-regime] RUN [RUN ...]     (RUN: a folder holding scenes.json, or the file)
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "core/errors.hpp"
#include "io/json_reader.hpp"
#include "scene_score.hpp"

namespace {
using namespace nlos;

// The regimes of the README's regime table, in its order. Behind the measured IRF the photons
// and then the background decide; behind the others the photons, then points, tilts and
// several objects in the scene spec. A scene behind the measured IRF at a background between
// the classes joins the class above it (0.1-0.3 the 0.3-0.5 one, 0.5-1 the 1-2 one).
constexpr std::array<const char*, 9> kRegimes = {
    "broad or EMG IRF, one flat object",
    "broad or EMG IRF, objects at several depths",
    "broad or EMG IRF, tilted surface",
    "broad or EMG IRF, points (alone, or beside a plane or a letter)",
    "broad or EMG IRF, photon-starved (<= 2e4 photons)",
    "measured IRF, background <= 0.1 counts per bin",
    "measured IRF, photon-starved (<= 5e4 photons)",
    "measured IRF, background 0.3-0.5",
    "measured IRF, background 1-2",
};

std::size_t regime_of(const Json& scene, bool measured_irf, const std::string& where) {
  const double* photons = scene.find("photons") ? scene.find("photons")->number() : nullptr;
  const double* background = scene.find("background_per_bin") ? scene.find("background_per_bin")->number() : nullptr;
  const std::string* spec = scene.find("scene") ? scene.find("scene")->text() : nullptr;
  if (!photons || !background || !spec) throw InputError(where + ": --by-regime needs \"photons\", \"background_per_bin\" and \"scene\"");
  if (measured_irf) {
    if (*photons <= 5e4) return 6;
    if (*background <= 0.1) return 5;
    return *background <= 0.5 ? 7 : 8;
  }
  if (*photons <= 2e4) return 4;
  if (spec->find("point") != std::string::npos) return 3;
  if (spec->find("tilt") != std::string::npos) return 2;
  if (spec->find('+') != std::string::npos) return 1;
  return 0;
}

// A regime's scenes: the counts, and the ranges of the SSIM margins and of the share of the room.
struct RegimeRows {
  SceneTally tally;
  std::vector<double> margin_over_lct, margin_over_gated, share_of_room;
};

// SBL's transient margins over the baselines (ps), gathered for their medians.
struct MarginList {
  std::vector<double> shift_ps, fwhm_ps;
  void add(const TransientMargins& m) {
    shift_ps.push_back(m.shift_ps);
    fwhm_ps.push_back(m.fwhm_ps);
  }
  void add(const MarginList& o) {
    shift_ps.insert(shift_ps.end(), o.shift_ps.begin(), o.shift_ps.end());
    fwhm_ps.insert(fwhm_ps.end(), o.fwhm_ps.begin(), o.fwhm_ps.end());
  }
};

// Some scenes: their counts, and their transient margins for the margins table.
struct SceneGroup {
  SceneTally tally;
  MarginList margins;
  void add(const SceneScore& s) {
    tally.add(s);
    margins.add(s.transient_margins_over_baselines());
  }
  void add(const SceneGroup& g) {
    tally.add(g.tally);
    margins.add(g.margins);
  }
};

// The groups both tables print: every scene, those behind the measured IRF, the rest.
struct ByIrf {
  SceneGroup all, measured, other;
  void add(const SceneScore& s) {
    all.add(s);
    (s.measured_irf ? measured : other).add(s);
  }
  void add(const ByIrf& b) {
    all.add(b.all);
    measured.add(b.measured);
    other.add(b.other);
  }
};

struct Run {
  std::string label;
  LctWienerPolicy lct_wiener = LctWienerPolicy::Reference;  // every scene's alike, or refused
  std::string surface_step;                                  // likewise
  ByIrf scenes;
  std::array<RegimeRows, kRegimes.size()> regimes;
};

Run read_run(const std::string& arg, bool by_regime) {
  namespace fs = std::filesystem;
  const fs::path given(arg);
  const bool is_folder = fs::is_directory(given);
  const fs::path file = is_folder ? given / "scenes.json" : given;
  if (!fs::exists(file))
    throw InputError(arg + ": no scenes.json " + (is_folder ? "in this folder" : "(give a run's folder or its scenes.json)"));
  const Json doc = read_json_file(file.string());
  const Json::Array* scenes = doc.items();
  if (!scenes) throw InputError(file.string() + ": expected an array of scenes (nlos_evaluate_scenes's scenes.json)");
  if (scenes->empty()) throw InputError(file.string() + ": holds no scene");
  Run run;
  const fs::path folder = is_folder ? given : given.parent_path();
  run.label = fs::absolute(folder).lexically_normal().filename().string();
  if (run.label.empty()) run.label = fs::absolute(folder).lexically_normal().parent_path().filename().string();
  for (std::size_t i = 0; i < scenes->size(); ++i) {
    const std::string where = file.string() + ": scene " + std::to_string(i + 1);
    const SceneScore s = scene_score_from_json((*scenes)[i], where);
    if (i == 0) {
      run.lct_wiener = s.lct_wiener;
      run.surface_step = s.surface_step;
    }
    if (s.lct_wiener != run.lct_wiener)
      throw InputError(where + ": its LCT Wiener constant was chosen unlike the first scene's (--lct-snr)");
    if (s.surface_step != run.surface_step)
      throw InputError(where + ": its surfaces were sampled unlike the first scene's (--surface-step)");
    run.scenes.add(s);
    if (!by_regime) continue;
    RegimeRows& r = run.regimes[regime_of((*scenes)[i], s.measured_irf, where)];
    r.tally.add(s);
    r.margin_over_lct.push_back(s.ssim_margin_over_lct());
    r.margin_over_gated.push_back(s.methods[1].ssim - s.gated_ssim);
    // "Share of the room": what SBL-LCT gains of all a perfect restoration would, where that is
    // more than 0.02 SSIM (below it the ratio is noise).
    const double room = s.ideal_ssim - s.methods[0].ssim;
    if (room > 0.02) r.share_of_room.push_back(s.ssim_margin_over_lct() / room);
  }
  return run;
}

void print_row(const std::string& label, const SceneTally& t) {
  const int c[] = {t.scenes,           t.image_wins,       t.over_gated_wins,   t.margin_wins,       t.closest_wins,
                   t.narrowest_wins,   t.transient_wins,   t.width_wins,        t.shape_wins,        t.baseline_picture_higher,
                   t.ideal_image_wins, t.image_wins_there, t.ideal_margin_room, t.margin_wins_there, t.truth_narrowest,
                   t.narrowest_wins_there};
  std::printf("| %s |", label.c_str());
  for (int v : c) std::printf(" %d |", v);
  std::printf("\n");
}

// The median of v with `format`, "-" when v is empty.
std::string median_text(std::vector<double> v, const char* format) {
  if (v.empty()) return "-";
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  char b[32];
  std::snprintf(b, sizeof b, format, v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]));
  return b;
}

void print_margin_row(const std::string& label, const SceneGroup& g) {
  const SceneTally& t = g.tally;
  const MarginList& m = g.margins;
  std::printf("| %s | %d | %d | %d | %d | %d | %s | %d | %d | %d | %d | %s | %d |\n", label.c_str(), t.scenes, t.closest_wins,
              t.shift_margin_wins, t.shift_margin_room, t.shift_margin_wins_there, median_text(m.shift_ps, "%+.0f").c_str(),
              t.narrowest_wins, t.fwhm_margin_wins, t.fwhm_margin_room, t.fwhm_margin_wins_there,
              median_text(m.fwhm_ps, "%+.1f").c_str(), t.fwhm_ratio_wins);
}

void print_margins(const std::vector<Run>& runs, const ByIrf& totals) {
  std::printf(
      "\nThe paper's Table 2 margins: SBL's mean |peak shift| and mean FWHM over the better of RL and Tikhonov, in ps "
      "(the paper's: %.0f ps of shift, %.2f ps of FWHM, %.0f and %.2f of its %.0f ps bins; its FWHM ratio %.2f). Room: where a "
      "perfect restoration (shift 0, the truth's width) would reach it.\n\n"
      "| run | scenes | SBL closest | shift margin at least the paper's | room for it | reached there | median shift margin "
      "(ps) | SBL narrowest | FWHM margin at least the paper's | room for it | reached there | median FWHM margin (ps) | "
      "FWHM ratio at least the paper's |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      kPaperShiftMarginPs, kPaperFwhmMarginPs, kPaperShiftMarginPs / kPaperBinPs, kPaperFwhmMarginPs / kPaperBinPs, kPaperBinPs,
      kPaperFwhmRatio);
  for (const Run& r : runs) print_margin_row(r.label, r.scenes.all);
  if (runs.size() > 1) print_margin_row("all " + std::to_string(runs.size()) + " runs", totals.all);
  print_margin_row("behind the measured IRF", totals.measured);
  print_margin_row("behind other IRFs", totals.other);
}

// The image verdicts of the swept scenes (nlos_evaluate_scenes --lct-snr-sweep) at the
// reference's LCT Wiener constant and with every method at its best.
void print_wiener_row(const std::string& label, const SceneTally& t) {
  std::printf("| %s | %d | %d | %d | %d | %d | %d | %d | %d |\n", label.c_str(), t.swept, t.swept_image_wins,
              t.image_wins_at_best_wiener, t.swept_margin_wins, t.margin_wins_at_best_wiener, t.swept_baseline_higher,
              t.baseline_higher_at_best_wiener, t.lct_best_elsewhere);
}

void print_wiener_sweep(const std::vector<Run>& runs, const ByIrf& totals) {
  std::printf(
      "\nThe image verdicts with every method at its best LCT Wiener constant (%s times the reference's; the best SSIM and "
      "the best PSNR each at its own), on the scenes run with --lct-snr-sweep.\n\n"
      "| run | scenes swept | SBL-LCT above LCT, at the reference's | each at its best | by the paper's margin, at the "
      "reference's | each at its best | RL-LCT or TK-LCT above SBL-LCT, at the reference's | each at its best | LCT best at "
      "another constant |\n|---|---|---|---|---|---|---|---|---|\n",
      wiener_sweep_text("or").c_str());
  for (const Run& r : runs)
    if (r.scenes.all.tally.swept > 0) print_wiener_row(r.label, r.scenes.all.tally);
  if (runs.size() > 1) print_wiener_row("all " + std::to_string(runs.size()) + " runs", totals.all.tally);
  print_wiener_row("behind the measured IRF", totals.measured.tally);
  print_wiener_row("behind other IRFs", totals.other.tally);
  const SceneTally& t = totals.all.tally;
  if (t.ideal_swept > 0)
    std::printf("\nideal-LCT swept too on %d scenes: above LCT in SSIM and PSNR on %d with both at their best (%d at the "
                "reference's).\n",
                t.ideal_swept, t.ideal_wins_at_best_wiener, t.ideal_swept_wins);
}

std::string range_text(std::vector<double> v, double scale, const char* format, const char* unit) {
  if (v.empty()) return "-";
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  char b[64];
  char lo_text[24], hi_text[24];
  std::snprintf(lo_text, sizeof lo_text, format, *lo * scale);
  std::snprintf(hi_text, sizeof hi_text, format, *hi * scale);
  std::snprintf(b, sizeof b, "%s%s ... %s%s", lo_text, unit, hi_text, unit);
  return b;
}

void print_regimes(const std::vector<Run>& runs) {
  std::printf(
      "\n| regime | scenes | SBL-LCT above LCT | SSIM margin over LCT | margin at least the paper's (scenes leaving that room) | "
      "over gated-LCT | RL-LCT or TK-LCT above SBL-LCT | SBL closest | SBL narrowest | share of the room |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t k = 0; k < kRegimes.size(); ++k) {
    RegimeRows all;
    for (const Run& run : runs) {
      const RegimeRows& r = run.regimes[k];
      all.tally.add(r.tally);
      all.margin_over_lct.insert(all.margin_over_lct.end(), r.margin_over_lct.begin(), r.margin_over_lct.end());
      all.margin_over_gated.insert(all.margin_over_gated.end(), r.margin_over_gated.begin(), r.margin_over_gated.end());
      all.share_of_room.insert(all.share_of_room.end(), r.share_of_room.begin(), r.share_of_room.end());
    }
    if (all.tally.scenes == 0) continue;
    const SceneTally& t = all.tally;
    std::printf("| %s | %d | %d | %s | %d (%d) | %s | %d | %d | %d | %s |\n", kRegimes[k], t.scenes, t.image_wins,
                range_text(all.margin_over_lct, 1, "%+.3f", "").c_str(), t.margin_wins_there, t.ideal_margin_room,
                range_text(all.margin_over_gated, 1, "%+.3f", "").c_str(), t.baseline_picture_higher, t.closest_wins,
                t.narrowest_wins, range_text(all.share_of_room, 100, "%.0f", "%").c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto parsed = cli::Arguments::for_program(
        "Usage: nlos_summarise_scenes RUN [RUN ...]\n\nSums up runs of nlos_evaluate_scenes: RUN is a folder holding its "
        "scenes.json, or the file.",
        {{"by-regime", "", "also print every run's scenes together by regime (the README's regime table)"}}, argc, argv, 10000);
    if (!parsed) return 0;
    const std::vector<std::string>& args = parsed->positional();
    if (args.empty()) throw InputError("give at least one run: a folder nlos_evaluate_scenes wrote, or its scenes.json");
    std::vector<Run> runs;
    const bool by_regime = parsed->flag("by-regime");
    for (const std::string& a : args) runs.push_back(read_run(a, by_regime));  // every run read before anything prints
    // Verdicts at two Wiener policies do not add up to one count.
    for (const Run& r : runs)
      if (r.lct_wiener != runs[0].lct_wiener)
        throw InputError(r.label + " and " + runs[0].label + " chose LCT's Wiener constant differently (--lct-snr): summarise them apart");
    // Nor do scenes simulated with surfaces sampled at two steps.
    for (const Run& r : runs)
      if (r.surface_step != runs[0].surface_step)
        throw InputError(r.label + " and " + runs[0].label + " sampled the scenes' surfaces differently (--surface-step " +
                         r.surface_step + " and " + runs[0].surface_step + "): summarise them apart");
    std::printf("LCT's Wiener constant: %s.\n", lct_wiener_description(runs[0].lct_wiener));
    std::printf("Surfaces sampled: %s.\n\n", runs[0].surface_step == "auto" ? "at the finer of a quarter of the scan step and c dt / 4 (--surface-step auto)"
                                            : runs[0].surface_step == "scan" ? "at a quarter of the scan step (--surface-step scan, the simulator before the step followed the bins)"
                                                                             : ("every " + runs[0].surface_step + " mm").c_str());
    std::printf(
        "| run | scenes | SBL-LCT above LCT (SSIM and PSNR) | above gated-LCT | by the paper's margin (+%.4f SSIM) | SBL closest | "
        "SBL narrowest | both | SBL's width nearest the truth's | SBL's shape most like the truth's | RL-LCT or TK-LCT above "
        "SBL-LCT | ideal-LCT above LCT | SBL-LCT above LCT of those | ideal-LCT leaves the paper's margin | SBL-LCT reaches it "
        "of those | the truth narrower than RL's and TK's | SBL narrowest of those |\n|---|",
        kPaperSsimMarginOverLct);
    for (int k = 0; k < 16; ++k) std::printf("---|");
    std::printf("\n");
    ByIrf totals;
    for (const Run& r : runs) {
      print_row(r.label, r.scenes.all.tally);
      totals.add(r.scenes);
    }
    if (runs.size() > 1) print_row("all " + std::to_string(runs.size()) + " runs", totals.all.tally);
    print_row("behind the measured IRF", totals.measured.tally);
    print_row("behind other IRFs", totals.other.tally);
    print_margins(runs, totals);
    if (totals.all.tally.swept > 0) print_wiener_sweep(runs, totals);
    if (by_regime) print_regimes(runs);
    std::printf(
        "\nideal-LCT: LCT of the simulation's transients before the IRF and the noise, what a perfect restoration would "
        "score; a perfect restoration is always closest (its shift is 0).\n");
  } catch (const InputError& e) {
    std::fprintf(stderr, "nlos_summarise_scenes: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
