// Benchmark of the per-pixel deconvolutions (CPU reference path): wall time, CPU seconds per
// deconvolved pixel, and the ratio to the paper's figure for SBL (0.016231 s per pixel on a
// 256-bin window with 4 CPU workers), on a simulated letter behind a broad IRF and on the
// measured data_s_u capture with the measured IRF. SBL runs with its defaults,
// with every pixel alone, with the earlier prune threshold 1e-6 (its time and how far its
// restored cube lies from the default's are the evidence for the default 1e-4), with one
// noise variance per window instead of one per bin (what the per-bin K^T W K costs), with
// 4-bin decay atoms beside the spikes (what --sbl-decay-atoms costs at the length the README
// recommends), with the other two averages of the coupled prior, precisions and certainty
// (what each --sbl-coupling-average costs, and how far its cube lies from the default's),
// with spikes in place of the 32 ps step atoms (--sbl-step-atoms 0: its cost and its cube's
// distance from the default's), and with the photon-starved rule off (--sbl-starved-photons 0:
// what the wider profile of the starved windows costs). A third capture, the same E with a
// tenth of the photons, times the default against the rule off and the baselines where nearly
// every window is photon-starved. A fourth, the E behind a narrow-peak EMG (emg:90,350), times
// the default (the narrow-peak rule: the prior coupled over +-16 ps, no restoring beam)
// against the rule off (+-32 ps, the 16 ps beam) and the baselines, each with its transients'
// mean peak shift and FWHM over the 64 brightest pixels against the truth's: what the rule's
// narrower returns cost.
//
//   nlos_bench_deconvolution [--threads N]
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "bench_timing.hpp"
#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "deconv/restoration.hpp"
#include "metrics/metrics.hpp"
#include "metrics/transient_summary.hpp"
#include "pipeline/reconstruction.hpp"
#include "sim/capture_simulator.hpp"

namespace {
using namespace nlos;
constexpr double kPaperSblSecondsPerPixel = 0.016231;

// every_option: all rows; otherwise the default, the rule off and the baselines only.
// model_falloff: the light-cone weighting volume EM fits with (the capture's returns).
void bench_capture(const char* label, const TransientCube& cube, int first_bin, const PreparedIrf& irf,
                   bool every_option, Falloff model_falloff) {
  std::printf("\n%s: %d x %d x %d, IRF %d bins (FWHM %.1f)\n", label, cube.nx, cube.ny, cube.nt, irf.length(), irf.fwhm_bins);
  std::printf("%-14s %8s %8s %10s %10s %14s %12s\n", "method", "pixels", "window", "wall s", "iters", "cpu s/pixel", "vs paper");
  // SBL with its defaults (32 ps step atoms, a shared profile), then each pixel alone (the
  // baseline of the shared profile's cost), the other options, spikes (the paper's atoms) and
  // the classical baselines. A row's step length, where it has one, is in bins of 16 ps,
  // rescaled to the capture; without one it keeps the default's.
  struct Row {
    const char* name;
    DeconvMethod method;
    int neighbourhood;
    double prune_threshold;
    NoiseModel noise;
    double decay_atom_bins = 0;
    CouplingAverage coupling_average = CouplingAverage::Variances;
    std::optional<double> step_atom_bins = std::nullopt;
    std::optional<double> starved_photons = std::nullopt;
    bool timed_on_every_capture = false;  // the default, the rule off and the baselines
  };
  constexpr double kDecayBins = 4;  // the length the README recommends (the seventh hold-out set)
  double alone_seconds = 0, shared_seconds = 0, fine_prune_seconds = 0, fixed_noise_seconds = 0, decay_seconds = 0;
  double spike_seconds = 0, spike_change = 0;  // spikes: wall time, relative L2 from the default's cube
  double volume_em_seconds = 0, volume_em_iterations = 0;  // the whole cube at once
  double unstarved_seconds = 0, unstarved_change = 0;  // the photon-starved rule off, likewise
  int starved_pixels = 0, deconvolved_pixels = 0;       // of the default's run
  std::vector<double> default_cube;
  double fine_prune_change = 0;  // relative L2 of the 1e-6 cube against the default's
  // The other coupling averages' wall time and their cubes' relative L2 from the default's.
  struct AverageFigures {
    CouplingAverage average;
    const char* label;
    double seconds = 0, change = 0;
  };
  AverageFigures averages[] = {{CouplingAverage::Precisions, "coupling on precisions"},
                               {CouplingAverage::Certainty, "coupling by certainty"}};
  const SblSettings defaults;
  const int default_neighbourhood = defaults.neighbourhood;
  const double prune = defaults.prune_threshold;
  const NoiseModel noise = defaults.noise;
  const auto variances = CouplingAverage::Variances;
  for (const Row& row : {Row{"sbl", DeconvMethod::Sbl, default_neighbourhood, prune, noise, 0, variances, std::nullopt, std::nullopt, true},
                         Row{"sbl-unstarved", DeconvMethod::Sbl, default_neighbourhood, prune, noise, 0, variances, std::nullopt, 0.0, true},
                         // Alone means alone: with the rule on, a starved window would still learn over one grid step.
                         Row{"sbl-alone", DeconvMethod::Sbl, 0, prune, noise, 0, variances, std::nullopt, 0.0},
                         Row{"sbl-1e-6", DeconvMethod::Sbl, default_neighbourhood, 1e-6, noise},
                         Row{"sbl-fixed", DeconvMethod::Sbl, default_neighbourhood, prune, NoiseModel::Fixed},
                         Row{"sbl-precisions", DeconvMethod::Sbl, default_neighbourhood, prune, noise, 0,
                             CouplingAverage::Precisions},
                         Row{"sbl-certainty", DeconvMethod::Sbl, default_neighbourhood, prune, noise, 0,
                             CouplingAverage::Certainty},
                         Row{"sbl-spikes", DeconvMethod::Sbl, default_neighbourhood, prune, noise, 0, variances, 0.0},
                         Row{"sbl-decays", DeconvMethod::Sbl, default_neighbourhood, prune, noise, kDecayBins, variances, 0.0},
                         Row{"rl", DeconvMethod::RichardsonLucy, 0, prune, noise, 0, variances, std::nullopt, std::nullopt, true},
                         Row{"tikhonov", DeconvMethod::Tikhonov, 0, prune, noise, 0, variances, std::nullopt, std::nullopt, true},
                         Row{"volume-em", DeconvMethod::VolumeEm, 0, prune, noise}}) {
    if (!every_option && !row.timed_on_every_capture) continue;
    RestorationSettings s;
    s.method = row.method;
    s.sbl.neighbourhood = row.neighbourhood;
    s.sbl.prune_threshold = row.prune_threshold;
    s.sbl.noise = row.noise;
    s.sbl.decay_atom_bins = row.decay_atom_bins;
    s.sbl.coupling_average = row.coupling_average;
    if (row.step_atom_bins) s.sbl.step_atom_bins = *row.step_atom_bins;
    if (row.starved_photons) s.sbl.starved_photons = *row.starved_photons;
    s.volume_em.falloff = model_falloff;
    const RestorationResult r = restore_cube(cube, first_bin, irf, s);
    const int pixels = static_cast<int>(r.pixels.size()) - r.empty;
    int window_bins = 0;
    for (const TemporalWindow& w : r.windows) window_bins += w.length;
    std::printf("%-14s %8d %8d %10.3f %10.1f %14.6f", row.name, pixels, window_bins, r.seconds, r.mean_iterations,
                r.seconds_per_pixel);
    if (row.method == DeconvMethod::Sbl) std::printf(" %11.2fx", kPaperSblSecondsPerPixel / r.seconds_per_pixel);
    std::printf("\n");
    if (row.method == DeconvMethod::VolumeEm) volume_em_seconds = r.seconds, volume_em_iterations = r.mean_iterations;
    if (row.method != DeconvMethod::Sbl) continue;
    if (row.starved_photons && row.neighbourhood == default_neighbourhood) {
      unstarved_seconds = r.seconds;
      unstarved_change = relative_l2(r.cube.counts, default_cube);
    } else if (row.coupling_average != defaults.coupling_average) {
      for (AverageFigures& f : averages)
        if (f.average == row.coupling_average) {
          f.seconds = r.seconds;
          f.change = relative_l2(r.cube.counts, default_cube);
        }
    } else if (row.decay_atom_bins > 0) {
      decay_seconds = r.seconds;
    } else if (row.step_atom_bins == 0.0) {
      spike_seconds = r.seconds;
      spike_change = relative_l2(r.cube.counts, default_cube);
    } else if (row.noise != noise) {
      fixed_noise_seconds = r.seconds;
    } else if (row.prune_threshold != prune) {
      fine_prune_seconds = r.seconds;
      fine_prune_change = relative_l2(r.cube.counts, default_cube);
    } else if (row.neighbourhood) {
      shared_seconds = r.seconds;
      default_cube.assign(r.cube.counts.begin(), r.cube.counts.end());
      starved_pixels = r.starved;
      deconvolved_pixels = pixels;
    } else {
      alone_seconds = r.seconds;
    }
  }
  std::printf("photon-starved windows (under %g signal photons; %d of %d pixels) / rule off: %.2fx the wall time; "
              "restored cubes differ by %.2e (relative L2)\n",
              defaults.starved_photons, starved_pixels, deconvolved_pixels, shared_seconds / unstarved_seconds,
              unstarved_change);
  if (!every_option) return;
  std::printf("shared profile (radius %d) / alone, both with the rule off: %.2fx the wall time\n", default_neighbourhood,
              unstarved_seconds / alone_seconds);
  std::printf("prune threshold %g / 1e-6: %.2fx the wall time; restored cubes differ by %.2e (relative L2)\n", prune,
              shared_seconds / fine_prune_seconds, fine_prune_change);
  std::printf("noise %s / fixed (one variance per window): %.2fx the wall time\n", noise_model_name(noise),
              shared_seconds / fixed_noise_seconds);
  std::printf("step atoms (the default, %g ps) / spikes: %.2fx the wall time; restored cubes differ by %.2e (relative L2)\n",
              defaults.step_atom_bins * kSblReferenceBinSeconds * 1e12, shared_seconds / spike_seconds, spike_change);
  std::printf("decay atoms (%g bins) beside spikes / spikes alone: %.2fx the wall time\n", kDecayBins,
              decay_seconds / spike_seconds);
  for (const AverageFigures& f : averages)
    std::printf("%s / on variances: %.2fx the wall time; restored cubes differ by %.2e (relative L2)\n", f.label,
                f.seconds / shared_seconds, f.change);
  std::printf("volume EM (%.0f iterations over the whole cube) / SBL: %.2fx the wall time\n", volume_em_iterations,
              volume_em_seconds / shared_seconds);
}

// The narrow-peak rule's capture: time against the transients' error, with the rule (the
// default) and without it, and the baselines.
void bench_narrow_peak(const char* label, const SimulatedCapture& sim) {
  const TransientCube& cube = sim.noisy;
  const std::size_t nt = static_cast<std::size_t>(cube.nt);
  const auto pixels = brightest_pixels(sim.impulse.counts, nt, 64);
  std::printf("\n%s: %d x %d x %d, IRF %d bins (FWHM %.1f; rises in %.0f ps, falls in %.0f)\n", label, cube.nx, cube.ny,
              cube.nt, sim.irf.length(), sim.irf.fwhm_bins, sim.irf.shape.rise_s * 1e12, sim.irf.shape.fall_s * 1e12);
  std::printf("%-14s %10s %10s %14s %12s %12s %12s\n", "method", "wall s", "iters", "cpu s/pixel", "vs paper", "|shift| bins",
              "FWHM bins");
  struct Row {
    const char* name;
    DeconvMethod method;
    double narrow_peak_rise_ps;
  };
  const SblSettings defaults;
  double rule_seconds = 0, off_seconds = 0;
  for (const Row& row : {Row{"sbl", DeconvMethod::Sbl, defaults.narrow_peak_rise_ps}, Row{"sbl-32ps", DeconvMethod::Sbl, 0.0},
                         Row{"rl", DeconvMethod::RichardsonLucy, 0.0}, Row{"tikhonov", DeconvMethod::Tikhonov, 0.0}}) {
    RestorationSettings s;
    s.method = row.method;
    s.sbl.narrow_peak_rise_ps = row.narrow_peak_rise_ps;
    const RestorationResult r = restore_cube(cube, 0, sim.irf, s);
    const TransientSummary t = summarise_transients(r.cube.counts, sim.impulse.counts, nt, pixels, 0, cube.nt);
    std::printf("%-14s %10.3f %10.1f %14.6f", row.name, r.seconds, r.mean_iterations, r.seconds_per_pixel);
    if (row.method == DeconvMethod::Sbl) std::printf(" %11.2fx", kPaperSblSecondsPerPixel / r.seconds_per_pixel);
    else std::printf(" %12s", "");
    std::printf(" %12.2f %12.2f\n", t.mean_abs_shift, t.mean_fwhm);
    if (row.method == DeconvMethod::Sbl && row.narrow_peak_rise_ps > 0) rule_seconds = r.seconds;
    if (row.method == DeconvMethod::Sbl && row.narrow_peak_rise_ps == 0) off_seconds = r.seconds;
  }
  const TransientSummary truth = summarise_transients(sim.impulse.counts, sim.impulse.counts, nt, pixels, 0, cube.nt);
  std::printf("%-14s %10s %10s %14s %12s %12.2f %12.2f\n", "truth", "", "", "", "", truth.mean_abs_shift, truth.mean_fwhm);
  std::printf("narrow-peak rule (+-16 ps, no beam: the default) / rule off (+-32 ps, the 16 ps beam): %.2fx the wall time\n",
              rule_seconds / off_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<cli::FlagSpec> specs = {{"threads", "N", "worker threads (default: all cores)"}};
    const auto parsed = cli::Arguments::for_program("Usage: nlos_bench_deconvolution [flags]", specs, argc, argv);
    if (!parsed) return 0;
    const cli::Arguments& a = *parsed;
    if (auto t = a.integer_between("threads", 1, kMaxWorkerThreads)) set_worker_threads(*t);
    nlos::bench::print_cpu_build();
    std::printf("%d worker threads; 'cpu s/pixel' = wall time x workers / deconvolved pixels; 'vs paper' > 1 is faster\n",
                worker_threads());
    SimulationSettings s = paper_letter_settings();
    const SimulatedCapture sim = simulate_capture(parse_scene("letter:E,depth=0.6,size=0.5"), s);
    bench_capture("simulated E, gauss:500", sim.noisy, 0, sim.irf, true, Falloff::Diffuse);
    s.photons /= 10;  // 2e4: the photon-starved letters of the scene sets
    const SimulatedCapture starved = simulate_capture(parse_scene("letter:E,depth=0.6,size=0.5"), s);
    bench_capture("simulated E, gauss:500, photon-starved (2e4 photons)", starved.noisy, 0, starved.irf, false, Falloff::Diffuse);
    s.photons *= 10;
    s.irf = "emg:90,350";  // a narrow peak with a long tail: the nineteenth hold-out set's R
    bench_narrow_peak("simulated E, emg:90,350 (a narrow peak with a long tail)",
                      simulate_capture(parse_scene("letter:E,depth=0.6,size=0.5"), s));

    const std::string su = std::string(NLOS_SOURCE_DIR) + "/assets/data_s_u.mat";
    const std::string irf_path = std::string(NLOS_SOURCE_DIR) + "/assets/spad_jitter_4ps_system.mat";
    if (std::filesystem::exists(su) && std::filesystem::exists(irf_path)) {
      ReconstructionJob job;
      job.input = su;
      const PreparedCapture p = read_and_preprocess(job, nullptr, nullptr);
      bench_capture("data_s_u (measured), measured SPAD IRF", p.cube, p.report.trimmed_bins,
            prepare_irf(load_irf(irf_path), p.cube.bin_width_s), true, Falloff::Retroreflective);
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "nlos_bench_deconvolution: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
