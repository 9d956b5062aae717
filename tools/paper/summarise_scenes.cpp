// Sums up runs of the scene evaluation: reads each run's scenes.json (what
// nlos_evaluate_scenes --out DIR wrote) and prints one Markdown row per run and the totals,
// split by IRF (the measured one, the others), with the verdicts decided again from the
// figures (scene_score.hpp), so runs written before a count was added are counted alike.
// The README's tables of the hold-out sets are its output.
//
//   nlos_summarise_scenes RUN [RUN ...]     (RUN: a folder holding scenes.json, or the file)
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

struct Run {
  std::string label;
  SceneTally all, measured, other;  // every scene, those behind the measured IRF, the rest
};

Run read_run(const std::string& arg) {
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
    const SceneScore s = scene_score_from_json((*scenes)[i], file.string() + ": scene " + std::to_string(i + 1));
    run.all.add(s);
    (s.measured_irf ? run.measured : run.other).add(s);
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

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto parsed = cli::Arguments::for_program(
        "Usage: nlos_summarise_scenes RUN [RUN ...]\n\nSums up runs of nlos_evaluate_scenes: RUN is a folder holding its "
        "scenes.json, or the file.",
        {}, argc, argv, 10000);
    if (!parsed) return 0;
    const std::vector<std::string>& args = parsed->positional();
    if (args.empty()) throw InputError("give at least one run: a folder nlos_evaluate_scenes wrote, or its scenes.json");
    std::vector<Run> runs;
    for (const std::string& a : args) runs.push_back(read_run(a));  // every run read before anything prints
    std::printf(
        "| run | scenes | SBL-LCT above LCT (SSIM and PSNR) | above gated-LCT | by the paper's margin (+%.4f SSIM) | SBL closest | "
        "SBL narrowest | both | SBL's width nearest the truth's | SBL's shape most like the truth's | RL-LCT or TK-LCT above "
        "SBL-LCT | ideal-LCT above LCT | SBL-LCT above LCT of those | ideal-LCT leaves the paper's margin | SBL-LCT reaches it "
        "of those | the truth narrower than RL's and TK's | SBL narrowest of those |\n|---|",
        kPaperSsimMarginOverLct);
    for (int k = 0; k < 16; ++k) std::printf("---|");
    std::printf("\n");
    SceneTally all, measured, other;
    for (const Run& r : runs) {
      print_row(r.label, r.all);
      all.add(r.all);
      measured.add(r.measured);
      other.add(r.other);
    }
    if (runs.size() > 1) print_row("all " + std::to_string(runs.size()) + " runs", all);
    print_row("behind the measured IRF", measured);
    print_row("behind other IRFs", other);
    std::printf(
        "\nideal-LCT: LCT of the simulation's transients before the IRF and the noise, what a perfect restoration would "
        "score; a perfect restoration is always closest (its shift is 0).\n");
  } catch (const InputError& e) {
    std::fprintf(stderr, "nlos_summarise_scenes: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
