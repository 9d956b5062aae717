// GPU restoration (SBL, Richardson-Lucy, Tikhonov) against the CPU path, and restoration +
// LCT through both backends. Tolerances (float32 on the device, double on the host;
// algorithms.md §5):
//   SBL per pixel: the same state (empty / converged / at the cap / fallback; a pixel that
//   converges in the last 3 iterations before the cap on one backend may reach it on the
//   other, at most 1 in 50), the same peak bin (or, on a flat top, two bins within 1e-3 of
//   each other on both backends), the peak amplitude within 1e-2 relative (or
//   both under 1e-3 counts: nothing restored);
//   RL and Tikhonov: restored cubes within relative L2 1e-4, the same state and background;
//   restored-LCT front views of the two backends: SSIM >= 0.999.
//   SBL with its residual added back (the default) and without it: the whole restored cube
//   within relative L2 1e-4 as well.
// SBL is compared with its shared sparsity profile at radius 0 (the paper's lone pixels), 1
// (the default) and 2, its prior coupled over 1, 2 (the default) and 3 bins, and with a noise
// variance per bin (the default) and one per window, and with step atoms in place of the
// spikes, and with the shared profile aligned in time. With decay atoms, which have no device
// kernel, SBL runs on the CPU: the cube exactly the CPU's, and the report says why.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "deconv/irf_model.hpp"
#include "dynamic_range_case.hpp"
#include "runaway_case.hpp"
#include "gpu_test_support.hpp"
#include "starved_threshold.hpp"
#include "metrics/metrics.hpp"
#include "pipeline/reconstruction.hpp"
#include "pipeline/restoration_stage.hpp"
#include "render/projections.hpp"
#include "sim/capture_simulator.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

struct Compared {
  int pixels = 0, same_state = 0, same_peak = 0, close_amplitude = 0;
  int split_at_cap = 0;  // counted in same_state, see below
};

// Peak amplitudes within 1e-2 relative on every pixel, those at the iteration cap included,
// unless both are below kNothingRestored counts: a window whose posterior mean has all but
// vanished (photon-starved, at the cap), where float32 and double leave different traces of
// a thousandth of a photon.
constexpr double kAmplitudeTolerance = 1e-2;
// The peak bins may differ where the top is flat: both backends' values at the two bins
// within this relative tolerance of each other (float32 rounding picks the other; found
// behind gauss:300, two bins 2e-5 apart, and with the step atoms on the two equal returns of
// 1e9 counts behind gauss:500 below, 6e-4 apart on the CPU and 1.3e-3 on the device, each
// within 1.3e-3 of the other backend's).
constexpr double kFlatTopTolerance = 2e-3;
constexpr double kNothingRestored = 1e-3;
// The whole restored cube, relative L2, where SBL renders its windows (measured on the starved
// M: 3e-6 - 6e-6).
constexpr double kRenderedCubeTolerance = 1e-4;
// The same behind a broad IRF, where B's conditioning leaves float32 further from double:
// 3.3e-4 and 3.7e-4 with spikes behind gauss:300 (the default rendering and the posterior
// mean alone), 1.6e-4 and 1.7e-4 with step atoms.
constexpr double kBroadIrfRenderedCubeTolerance = 1e-3;

// Per-pixel comparison of two restorations of one cube, over their windows.
// States must agree, with one exception: a pixel that converges within the last
// kLateIterations before the iteration cap on one backend and reaches the cap on the other
// (or reaches it on both, the last convergence test falling on opposite sides of the
// tolerance): a float32-versus-double difference in the last digits of the relative change
// that test compares, on a pixel converging slowly. Such pixels are counted in split_at_cap
// and may be at most 1 in 50.
constexpr int kLateIterations = 3;
bool split_at_cap(const PixelRestoration& a, const PixelRestoration& b, int cap) {
  const auto ends = [](PixelState s) { return s == PixelState::Converged || s == PixelState::NotConverged; };
  const auto late = [&](const PixelRestoration& p) { return p.iterations >= cap - kLateIterations; };
  return late(a) && late(b) && (a.iterations == cap || b.iterations == cap) && ends(a.state) && ends(b.state);
}

Compared compare_restorations(const RestorationResult& cpu, const RestorationResult& gpu, int cap) {
  Compared c;
  const TransientCube& a = cpu.cube;
  const TransientCube& b = gpu.cube;
  for (std::size_t p = 0; p < cpu.pixels.size(); ++p) {
    ++c.pixels;
    const PixelRestoration &pc = cpu.pixels[p], &pg = gpu.pixels[p];
    const bool split = pc.state != pg.state && split_at_cap(pc, pg, cap);
    c.same_state += pc.state == pg.state || split;
    c.split_at_cap += split;
    if (pc.state != pg.state && !split)
      ADD_FAILURE() << "pixel " << p << ": cpu state " << static_cast<int>(pc.state) << " after " << pc.iterations
                    << " iterations, gpu state " << static_cast<int>(pg.state) << " after " << pg.iterations;
    for (const TemporalWindow& w : cpu.windows) {
      const float* ta = a.counts.data() + p * a.nt + w.start;
      const float* tb = b.counts.data() + p * b.nt + w.start;
      const int pa = static_cast<int>(std::max_element(ta, ta + w.length) - ta);
      const int pb = static_cast<int>(std::max_element(tb, tb + w.length) - tb);
      const bool flat_top = std::abs(ta[pa] - ta[pb]) <= kFlatTopTolerance * ta[pa] &&
                            std::abs(tb[pa] - tb[pb]) <= kFlatTopTolerance * tb[pb];
      c.same_peak += pa == pb || flat_top;
      if (pa != pb && !flat_top)
        ADD_FAILURE() << "pixel " << p << ": cpu peak " << ta[pa] << " at " << pa << " (gpu there " << tb[pa] << "), gpu peak "
                      << tb[pb] << " at " << pb << " (cpu there " << ta[pb] << ")";
      const double amp = std::max<double>(ta[pa], 1e-12);
      c.close_amplitude += std::abs(tb[pb] - ta[pa]) <= kAmplitudeTolerance * amp ||
                           (ta[pa] < kNothingRestored && tb[pb] < kNothingRestored);
    }
  }
  return c;
}

SimulatedCapture letter_capture(const std::string& irf, int grid, std::uint64_t seed) {
  SimulationSettings s = paper_letter_settings();
  s.irf = irf;
  s.seed = seed;
  s.scan.n = grid;
  return simulate_capture(parse_scene("letter:K,depth=0.65,size=0.5"), s);
}

class GpuRestore : public test::GpuTest {
 protected:
  RestorationResult on_gpu(const TransientCube& cube, const PreparedIrf& irf, const RestorationSettings& s) {
    RestorationRequest r;
    r.irf = &irf;
    r.settings = &s;
    return gpu().restore(cube, r, nullptr);
  }
  // SBL on both backends: it ran on the device, and every pixel matches (see
  // compare_restorations). Returns the CPU result.
  RestorationResult expect_sbl_matches_cpu(const SimulatedCapture& sim, const RestorationSettings& s,
                                           const std::string& label) {
    RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
    const Compared c = compare_restorations(cpu, on_gpu(sim.noisy, sim.irf, s), s.sbl.max_iterations);
    EXPECT_EQ(gpu().report().dump().find("deconvolution_on_cpu"), std::string::npos) << "SBL ran on the device";
    EXPECT_LE(c.split_at_cap * 50, c.pixels) << label;
    EXPECT_EQ(c.same_state, c.pixels) << label;
    EXPECT_EQ(c.same_peak, c.pixels) << label;
    EXPECT_EQ(c.close_amplitude, c.pixels) << label;
    return cpu;
  }

  // Where SBL's window is rendered (residual, restoring beam, empty windows: deconv/
  // residual_smoothing.hpp): the same state and peak amplitude on every pixel and the whole
  // cube within `tolerance`. Returns both restorations.
  std::pair<RestorationResult, RestorationResult> expect_rendered_cube_matches_cpu(
      const SimulatedCapture& sim, const RestorationSettings& s, const std::string& label,
      double tolerance = kRenderedCubeTolerance) {
    RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
    RestorationResult g = on_gpu(sim.noisy, sim.irf, s);
    const Compared c = compare_restorations(cpu, g, s.sbl.max_iterations);
    EXPECT_LE(c.split_at_cap * 50, c.pixels) << label;
    EXPECT_EQ(c.same_state, c.pixels) << label;
    EXPECT_EQ(c.close_amplitude, c.pixels) << label;
    const std::vector<double> ref(cpu.cube.counts.begin(), cpu.cube.counts.end());
    EXPECT_LE(relative_l2(g.cube.counts, ref), tolerance) << label;
    return {std::move(cpu), std::move(g)};
  }
};

// Both noise models: a variance per bin (the default, with K^T W K built per pixel on the
// device) and one per window.
TEST_F(GpuRestore, SblMatchesTheCpuPixelByPixelBehindABroadIrf) {  // 300 ps: a 19-bin FWHM
  const SimulatedCapture sim = letter_capture("gauss:300", 10, 3);
  for (NoiseModel noise : {NoiseModel::Poisson, NoiseModel::Fixed}) {
    const std::string label = noise_model_name(noise);
    RestorationSettings s;
    s.method = DeconvMethod::Sbl;
    s.sbl.noise = noise;
    const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
    const RestorationResult gpu_result = on_gpu(sim.noisy, sim.irf, s);
    ASSERT_EQ(gpu_result.windows.size(), cpu.windows.size());
    const Compared c = compare_restorations(cpu, gpu_result, s.sbl.max_iterations);
    EXPECT_LE(c.split_at_cap * 50, c.pixels) << label;
    EXPECT_EQ(c.same_state, c.pixels) << label;
    EXPECT_EQ(c.same_peak, c.pixels) << label;
    EXPECT_EQ(c.close_amplitude, c.pixels) << label;
    EXPECT_EQ(gpu_result.empty, cpu.empty) << label;
    EXPECT_EQ(gpu_result.converged, cpu.converged) << label;
    EXPECT_GT(cpu.converged + cpu.not_converged, c.pixels / 4) << "the scene must give SBL work to do";
    EXPECT_EQ(gpu().report().dump().find("deconvolution_on_cpu"), std::string::npos) << "SBL ran on the device";
  }
}

TEST_F(GpuRestore, SblMatchesTheCpuWithTheMeasuredIrfAndTheOtherUpdates) {
  SimulationSettings sim_settings = paper_letter_settings();
  sim_settings.irf = NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat";
  sim_settings.scan.n = 12;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:E,depth=0.6,size=0.5"), sim_settings);
  // Both places of the small bands: shared memory (GPUs) and the storage-buffer scratch
  // (CPU devices); the band of this IRF fits shared memory once SBL has pruned to ~70 bins.
  for (bool shared : {false, true}) {
    gpu().sbl_shared_band(shared);
    for (SblUpdate update : {SblUpdate::Mm, SblUpdate::MacKay, SblUpdate::Em}) {
      const std::string label = std::string(sbl_update_name(update)) + (shared ? ", shared memory" : ", scratch");
      RestorationSettings s;
      s.method = DeconvMethod::Sbl;
      s.sbl.update = update;
      s.sbl.max_iterations = 40;
      expect_sbl_matches_cpu(sim, s, label);
    }
  }
  gpu().sbl_shared_band(std::nullopt);
}

// The default shares each pixel's sparsity profile with its 4 grid neighbours and couples
// each bin's prior with 2 bins on each side (the tests above); the paper's lone pixels with a
// +-1 coupling, a wider profile (12 neighbours) with a +-3 coupling, the default profile with
// a +-4 coupling (--sbl-coupling-range 4, the option for far filled areas), a prior reaching 3
// bins earlier and 1 later (SblSettings::coupling_range_later), and two reaching 2 earlier
// and 1 later whose coupled bins average their precisions or weigh the two means by each
// bin's certainty (SblSettings::coupling_average) must match as well.
TEST_F(GpuRestore, SblWithoutAndWithAWiderSharedProfileMatchesTheCpu) {
  SimulationSettings sim_settings = paper_letter_settings();
  sim_settings.irf = NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat";
  sim_settings.scan.n = 10;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:T,depth=0.6,size=0.5"), sim_settings);
  struct Case {
    int radius, earlier, later;
    CouplingAverage average = CouplingAverage::Variances;
  };
  for (const Case c : {Case{0, 1, -1}, Case{2, 3, -1}, Case{1, 4, -1}, Case{1, 3, 1}, Case{1, 2, 1, CouplingAverage::Precisions},
                       Case{1, 2, 1, CouplingAverage::Certainty}}) {
    RestorationSettings s;
    s.method = DeconvMethod::Sbl;
    s.sbl.neighbourhood = c.radius;
    s.sbl.coupling_range = c.earlier;
    s.sbl.coupling_range_later = c.later;
    s.sbl.coupling_average = c.average;
    s.sbl.max_iterations = 40;
    const RestorationResult cpu = expect_sbl_matches_cpu(
        sim, s,
        "radius " + std::to_string(c.radius) + ", coupling " + std::to_string(c.earlier) + " bins earlier, " +
            std::to_string(s.sbl.coupling_later()) + " later, averaging " + coupling_average_name(c.average));
    EXPECT_GT(cpu.converged + cpu.not_converged, static_cast<int>(cpu.pixels.size()) / 4)
        << "the scene must give SBL work to do";
  }
}

// The coupled bins averaging their precisions, and the two means weighed by each bin's
// certainty (SblSettings::coupling_average, prior_coupling.hpp), behind a broad IRF, where
// the prior keeps long runs: the device's SBL must match the CPU pixel by pixel as the
// default does (with the measured IRF and 2 bins earlier and 1 later: the test above).
TEST_F(GpuRestore, SblCoupledOnPrecisionsOrByCertaintyMatchesTheCpu) {
  const SimulatedCapture capture = letter_capture("gauss:300", 10, 3);
  struct Case {
    CouplingAverage average;
    double certainty_power;  // SblSettings::certainty_power: sbl_update's pc.param
  };
  std::vector<std::vector<float>> cubes;  // the CPU's, case by case
  for (const Case c : {Case{CouplingAverage::Precisions, 1}, Case{CouplingAverage::Certainty, 1},
                       Case{CouplingAverage::Certainty, 4}}) {
    RestorationSettings s;
    s.method = DeconvMethod::Sbl;
    s.sbl.coupling_average = c.average;
    s.sbl.certainty_power = c.certainty_power;
    s.sbl.max_iterations = 40;
    const RestorationResult cpu = expect_sbl_matches_cpu(
        capture, s,
        std::string("gauss:300, +-2, averaging ") + coupling_average_name(c.average) + ", certainty power " +
            std::to_string(c.certainty_power));
    EXPECT_GT(cpu.converged + cpu.not_converged, static_cast<int>(cpu.pixels.size()) / 4)
        << "the scene must give SBL work to do";
    cubes.emplace_back(cpu.cube.counts.begin(), cpu.cube.counts.end());
  }
  // The power must change the restoration by far more than the match's tolerance, or a
  // device that ignored it would pass.
  const double changed = relative_l2(cubes[2], std::vector<double>(cubes[1].begin(), cubes[1].end()));
  std::printf("certainty power 4 against 1: relative L2 %.3g\n", changed);
  EXPECT_GT(changed, 10 * kRenderedCubeTolerance) << "the certainty power must matter here";
}

// The residual SBL adds back (deconv/residual_smoothing.hpp), on a photon-starved letter
// behind the measured IRF where it holds most of the window's light: on and off, both
// backends agree pixel by pixel and over the whole cube (relative L2 within
// kRenderedCubeTolerance), and on the device as on the CPU the residual restores the flux that
// the posterior mean alone leaves out.

TEST_F(GpuRestore, SblAddsBackTheSmoothedResidualLikeTheCpu) {
  SimulationSettings sim_settings = paper_letter_settings();
  sim_settings.irf = NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat";
  sim_settings.scan.n = 10;
  sim_settings.photons = 2e3;  // ~20 photons a pixel, as the starved M of the scene evaluation
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:M,depth=0.6,size=0.5"), sim_settings);
  double flux[2] = {0, 0};
  for (bool keep : {false, true}) {
    const std::string label = keep ? "residual on" : "residual off";
    RestorationSettings s;
    s.method = DeconvMethod::Sbl;
    s.sbl.keep_residual = keep;
    s.sbl.max_iterations = 40;
    const auto [cpu, g] = expect_rendered_cube_matches_cpu(sim, s, label);
    for (float v : g.cube.counts) flux[keep] += v;
  }
  double measured = 0;  // the capture's counts above background
  for (float v : sim.noisy.counts) measured += v;
  measured -= sim_settings.background_per_bin * static_cast<double>(sim.noisy.counts.size());
  EXPECT_LT(flux[0], 0.6 * measured) << "the posterior mean alone must lose light here, or the test shows nothing";
  EXPECT_GT(flux[1], 0.8 * measured);
  EXPECT_LT(flux[1], 1.2 * measured);
}

// The restoring beam and the empty windows, on a letter starved so far (about 10 photons a
// pixel behind the measured IRF) that many windows hold no detectable echo and are rendered
// from mu = 0 as their smoothed counts: with the beam off, at its default and asked wider
// than the IRF (applied at the IRF's standard deviation), both backends agree pixel by pixel
// and over the cube within kRenderedCubeTolerance, and the empty windows are not left as
// their raw counts.
TEST_F(GpuRestore, SblRendersTheBeamAndEmptyWindowsLikeTheCpu) {
  SimulationSettings sim_settings = paper_letter_settings();
  sim_settings.irf = NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat";
  sim_settings.scan.n = 10;
  sim_settings.photons = 3e2;  // a few photons per pixel: windows empty alone, some with their neighbours too
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:E,depth=0.6,size=0.5"), sim_settings);
  for (double beam : {0.0, 1.0, 5.0}) {
    const std::string label = "beam " + std::to_string(beam);
    RestorationSettings s;
    s.method = DeconvMethod::Sbl;
    s.sbl.restoring_beam_bins = beam;
    s.sbl.max_iterations = 40;
    const auto [cpu, g] = expect_rendered_cube_matches_cpu(sim, s, label);
    ASSERT_GT(cpu.empty, static_cast<int>(cpu.pixels.size()) / 10) << "the scene must have empty windows";
    ASSERT_GT(cpu.echo_from_neighbourhood, static_cast<int>(cpu.pixels.size()) / 10)
        << "and windows restored on their neighbourhood's echo";
    EXPECT_EQ(g.echo_from_neighbourhood, cpu.echo_from_neighbourhood) << label;
    for (std::size_t p = 0; p < cpu.pixels.size(); ++p)
      EXPECT_EQ(g.pixels[p].echo_from_neighbourhood, cpu.pixels[p].echo_from_neighbourhood) << label << " pixel " << p;
    int smoothed = 0;  // empty pixels whose restored window differs from their gated counts
    for (std::size_t p = 0; p < cpu.pixels.size(); ++p) {
      if (cpu.pixels[p].state != PixelState::Empty) continue;
      const TemporalWindow& w = cpu.windows[0];
      double gap = 0;
      for (int t = 0; t < w.length; ++t) {
        const std::size_t at = p * sim.noisy.nt + w.start + t;
        gap = std::max<double>(gap, std::abs(g.cube.counts[at] - std::max(0.0f, sim.noisy.counts[at] - g.pixels[p].background)));
      }
      smoothed += gap > 0.1;
    }
    EXPECT_EQ(smoothed, cpu.empty) << label;
  }
}

// On 32 ps and 24 ps captures the device rescales SBL's bin counts chosen at 16 ps (the
// coupling range, the restoring beam and the step atoms' length, sbl_settings_for_bin_width)
// as the CPU does: the two agree, and both differ from the CPU left at 16 ps's counts by far
// more than the tolerance. At 24 ps the steps' 2 bins of 16 ps are 1.33 of the capture's, a
// length that is not a whole number of bins, whose 8 taps the shader counts in float32. (Not
// 8 ps: behind the measured IRF at 8 ps, 4.7 bins wide, with thousands of photons a pixel,
// SBL converges slowly (a third of such a scan at the cap) and on a pixel or two float32 and
// double end on opposite sides of the stopping test, with or without the rescaling; at a few
// hundred photons a pixel the backends agree on every pixel. The README's Vulkan section
// gives the figures.)
TEST_F(GpuRestore, SblRescalesItsBinCountsTo32And24psCapturesLikeTheCpu) {
  for (const auto& [bin_ps, bins] : {std::pair{32, 256}, {24, 342}}) {
    const std::string label = std::to_string(bin_ps) + " ps";
    SimulationSettings sim_settings = paper_letter_settings();
    sim_settings.irf = NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat";
    sim_settings.scan.n = 8;
    sim_settings.scan.nt = bins;
    sim_settings.scan.bin_width_s = bin_ps * 1e-12;
    const SimulatedCapture sim = simulate_capture(parse_scene("letter:E,depth=0.6,size=0.5"), sim_settings);
    RestorationSettings s;
    s.method = DeconvMethod::Sbl;
    s.sbl.max_iterations = 40;
    const auto [cpu, g] = expect_rendered_cube_matches_cpu(sim, s, label);
    RestorationSettings unscaled = s;
    unscaled.sbl.coupling_range_in_16ps_bins = unscaled.sbl.restoring_beam_in_16ps_bins = false;
    unscaled.sbl.step_atom_in_16ps_bins = false;
    const RestorationResult at_16ps_counts = restore_cube(sim.noisy, 0, sim.irf, unscaled);
    const std::vector<double> ref(at_16ps_counts.cube.counts.begin(), at_16ps_counts.cube.counts.end());
    EXPECT_GT(relative_l2(cpu.cube.counts, ref), 100 * kRenderedCubeTolerance) << label << ": the rescaling must matter here";
  }
}

// Behind an IRF with a narrow peak and a long tail the narrow-peak rule (SblSettings::
// narrow_peak_rise_ps) couples the prior over +-1 bin of 16 ps and leaves out the restoring
// beam on the device as on the CPU (both pass their settings through sbl_settings_for_irf).
// Behind such an IRF SBL converges slowly: some pixels reach the iteration cap or meet the
// stopping test at iterations a few apart on the two backends (float32 against double, with
// a relative change per iteration near the 1e-3 tolerance), and without the beam their
// unsettled spikes show as they are. So a pixel that converged at the same iteration on both
// must match to kNarrowPeakSettledTolerance (measured at most 3e-4, on 57 of the 64 pixels),
// any other to kNarrowPeakUnsettledTolerance (measured at most 0.13, on a pixel at the cap
// whose active sets differ by a bin), and the cube to kNarrowPeakCubeTolerance (measured
// 1.7e-2); the rule itself moves the cube by far more (checked below).
constexpr double kNarrowPeakSettledTolerance = 1e-3;
constexpr double kNarrowPeakUnsettledTolerance = 0.25;
constexpr double kNarrowPeakCubeTolerance = 3e-2;
TEST_F(GpuRestore, SblNarrowPeakRuleCouplesOverOneBinWithoutTheBeamOnTheDeviceLikeTheCpu) {
  SimulationSettings sim_settings = paper_letter_settings();
  sim_settings.irf = "emg:50,150";  // rises in 39 ps, falls in 115 (short enough for lavapipe's loop limit)
  sim_settings.scan.n = 8;
  sim_settings.photons = 2e4;  // ~300 photons a pixel (see the 32 and 24 ps test above on thousands)
  // Surfaces sampled at a quarter of the scan step, as when the figures above were measured;
  // sampled as the bins ask, one window of this capture runs away (the next test).
  sim_settings.scan.surface_step = SurfaceStep::ScanQuarter;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:E,depth=0.6,size=0.5"), sim_settings);
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  s.sbl.narrow_peak_rise_ps = 150;
  ASSERT_TRUE(narrow_peak_rule_sets_coupling(s.sbl, sim.irf.shape));
  ASSERT_TRUE(narrow_peak_rule_drops_beam(s.sbl, sim.irf.shape));
  const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
  const RestorationResult g = on_gpu(sim.noisy, sim.irf, s);
  EXPECT_EQ(gpu().report().dump().find("deconvolution_on_cpu"), std::string::npos) << gpu().report().dump();
  EXPECT_GT(cpu.converged, cpu.pixels.size() / 2) << "the scene must give SBL work to do";
  const std::size_t nt = static_cast<std::size_t>(cpu.cube.nt);
  std::size_t settled = 0;
  for (std::size_t p = 0; p < cpu.pixels.size(); ++p) {
    const PixelRestoration &c = cpu.pixels[p], &d = g.pixels[p];
    const bool same = d.state == c.state || split_at_cap(c, d, s.sbl.max_iterations);
    EXPECT_TRUE(same) << "pixel " << p << ": cpu state " << static_cast<int>(c.state) << ", gpu " << static_cast<int>(d.state);
    const bool converged_alike = c.state == PixelState::Converged && d.state == PixelState::Converged && c.iterations == d.iterations;
    settled += converged_alike;
    const std::vector<double> ref(cpu.cube.counts.begin() + p * nt, cpu.cube.counts.begin() + (p + 1) * nt);
    const std::vector<float> got(g.cube.counts.begin() + p * nt, g.cube.counts.begin() + (p + 1) * nt);
    EXPECT_LE(relative_l2(got, ref), converged_alike ? kNarrowPeakSettledTolerance : kNarrowPeakUnsettledTolerance)
        << "pixel " << p << ": cpu " << c.iterations << " iterations, gpu " << d.iterations;
  }
  EXPECT_GT(settled, 3 * cpu.pixels.size() / 4) << "most pixels converge at the same iteration on both";
  const std::vector<double> ref(cpu.cube.counts.begin(), cpu.cube.counts.end());
  EXPECT_LE(relative_l2(g.cube.counts, ref), kNarrowPeakCubeTolerance);
  RestorationSettings off = s;
  off.sbl.narrow_peak_rise_ps = 0;
  const RestorationResult rule_off = restore_cube(sim.noisy, 0, sim.irf, off);
  const std::vector<double> without(rule_off.cube.counts.begin(), rule_off.cube.counts.end());
  EXPECT_GT(relative_l2(cpu.cube.counts, without), 5 * kNarrowPeakCubeTolerance) << "the rule must matter here";
}

// A window whose restoration runs away (engine/deconv/sbl.hpp: restoration_ran_away) is left
// as its gated input and marked a fallback by sbl_finish as by the CPU, on runaway_case.hpp's
// capture (the previous test's with its surfaces sampled as the bins ask). The other pixels are
// held to the previous test's unsettled tolerance.
TEST_F(GpuRestore, SblLeavesARunawayWindowAsItsInputLikeTheCpu) {
  const SimulatedCapture sim = test::runaway_capture();
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
  const RestorationResult g = on_gpu(sim.noisy, sim.irf, s);
  ASSERT_EQ(cpu.windows.size(), 1u);
  const TemporalWindow w = cpu.windows[0];
  const std::size_t nt = static_cast<std::size_t>(cpu.cube.nt);
  int ran_away = 0;
  for (std::size_t p = 0; p < cpu.pixels.size(); ++p) {
    const std::vector<double> ref(cpu.cube.counts.begin() + p * nt, cpu.cube.counts.begin() + (p + 1) * nt);
    const std::vector<float> got(g.cube.counts.begin() + p * nt, g.cube.counts.begin() + (p + 1) * nt);
    if (cpu.pixels[p].state != PixelState::Fallback) {
      EXPECT_NE(g.pixels[p].state, PixelState::Fallback) << "pixel " << p;
      EXPECT_LE(relative_l2(got, ref), kNarrowPeakUnsettledTolerance) << "pixel " << p;
      continue;
    }
    ++ran_away;
    EXPECT_EQ(g.pixels[p].state, PixelState::Fallback) << "pixel " << p;
    // Both the gated input, max(0, counts - background): equal up to float32 and the
    // background's estimate.
    const float bg = cpu.pixels[p].background;
    for (int t = w.start; t < w.start + w.length; ++t) {
      const double input = std::max(0.0, static_cast<double>(sim.noisy.counts[p * nt + t]) - bg);
      EXPECT_NEAR(ref[t], input, 1e-6) << "pixel " << p << ", bin " << t;
      EXPECT_NEAR(got[t], input, 1e-4 * (1 + input)) << "pixel " << p << ", bin " << t;
    }
  }
  EXPECT_GE(ran_away, 1) << "the capture must hold a window that runs away";
  EXPECT_LE(ran_away, 2) << "and few: the test is for the exception";
}

// A window empty alone is tested again on its neighbourhood (restore_neighbourhood.comp) from
// the counts and backgrounds restore_facts measured, so a wide neighbourhood over a long
// background range runs on every device, lavapipe included (whose invocations end silently
// after 65535 loop iterations: 60 neighbours' background ranges and windows read again would
// be 61 x 1200 of them), and matches the CPU.
TEST_F(GpuRestore, AWideNeighbourhoodOverALongBackgroundRangeMatchesTheCpu) {
  SimulationSettings sim_settings = paper_letter_settings();
  sim_settings.irf = NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat";
  sim_settings.scan.n = 6;
  sim_settings.scan.nt = 2048;
  sim_settings.photons = 5e2;  // dim enough that windows are empty alone
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:L,depth=2.5,size=0.5"), sim_settings);
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  s.sbl.neighbourhood = 5;  // 60 neighbours
  s.sbl.max_iterations = 20;
  s.empty_sigma = 10;  // a strict empty test: most windows are empty alone
  const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
  ASSERT_GT(cpu.windows[0].start, 900) << "a long background range before the echo";
  ASSERT_GT(cpu.echo_from_neighbourhood, 0) << "windows empty alone, restored on their neighbourhood's echo";
  const RestorationResult g = on_gpu(sim.noisy, sim.irf, s);
  EXPECT_EQ(gpu().report().dump().find("deconvolution_on_cpu"), std::string::npos) << gpu().report().dump();
  EXPECT_EQ(g.echo_from_neighbourhood, cpu.echo_from_neighbourhood);
  for (std::size_t p = 0; p < cpu.pixels.size(); ++p)
    EXPECT_EQ(g.pixels[p].echo_from_neighbourhood, cpu.pixels[p].echo_from_neighbourhood) << "pixel " << p;
  const Compared c = compare_restorations(cpu, g, s.sbl.max_iterations);
  EXPECT_EQ(c.same_state, c.pixels);
  EXPECT_EQ(c.close_amplitude, c.pixels);
}

// restore_facts reads each pixel's whole background range. Beyond lavapipe's 65535 loop
// iterations per invocation (here an echo after 64 000 empty bins) the restoration is refused
// before anything runs and runs on the CPU, saying why; a device without the limit runs it
// and must match the CPU.
TEST_F(GpuRestore, ABackgroundRangeTooLongForLavapipeRunsOnTheCpuAndSaysWhy) {
  SimulationSettings sim_settings = paper_letter_settings();
  sim_settings.scan.n = 6;
  sim_settings.scan.nt = 2048;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:L,depth=0.6,size=0.5"), sim_settings);
  constexpr int kLead = 64000;
  TransientCube late(sim.noisy.nx, sim.noisy.ny, kLead + sim.noisy.nt, sim.noisy.bin_width_s, sim.noisy.wall_half_width_m);
  late.confocal = sim.noisy.confocal;
  for (std::size_t p = 0; p < sim.noisy.pixel_count(); ++p)
    std::copy_n(sim.noisy.counts.data() + p * sim.noisy.nt, sim.noisy.nt, late.counts.data() + p * late.nt + kLead);
  RestorationSettings s;
  s.method = DeconvMethod::Tikhonov;
  const RestorationResult cpu = restore_cube(late, 0, sim.irf, s);
  ASSERT_GT(cpu.windows[0].start, kLead) << "the echo after the long empty lead";
  const RestorationResult g = on_gpu(late, sim.irf, s);
  const std::string report = gpu().report().dump();
  if (gpu().context().info().name.find("llvmpipe") != std::string::npos) {
    EXPECT_NE(report.find("-bin background range exceeds lavapipe's 65535 loop iterations"), std::string::npos) << report;
    EXPECT_EQ(g.cube.counts, cpu.cube.counts) << "the CPU path ran";
  } else {
    EXPECT_EQ(report.find("deconvolution_on_cpu"), std::string::npos) << report;
    const std::vector<double> ref(cpu.cube.counts.begin(), cpu.cube.counts.end());
    EXPECT_LE(relative_l2(g.cube.counts, ref), 1e-4);
  }
}

// SBL's decay atoms have no device kernel: a device run with them restores on the CPU, gives
// the CPU's cube exactly, and says why in the report.
TEST_F(GpuRestore, SblWithDecayAtomsRunsOnTheCpuAndSaysWhy) {
  const SimulatedCapture sim = letter_capture("gauss:300", 10, 3);
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  s.sbl.decay_atom_bins = 8;
  s.sbl.step_atom_bins = 0;  // the decay atoms sit beside spikes
  const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
  const RestorationResult g = on_gpu(sim.noisy, sim.irf, s);
  const std::string report = gpu().report().dump();
  EXPECT_NE(report.find("SBL's decay atoms (--sbl-decay-atoms) have no device kernel"), std::string::npos) << report;
  EXPECT_EQ(g.cube.counts, cpu.cube.counts) << "the CPU path ran";
  EXPECT_EQ(g.converged, cpu.converged);
}

// Volume EM has no device kernel either: a device run restores on the CPU, gives the CPU's
// cube exactly, and says why in the report.
TEST_F(GpuRestore, VolumeEmRunsOnTheCpuAndSaysWhy) {
  const SimulatedCapture sim = letter_capture("gauss:300", 10, 3);
  RestorationSettings s;
  s.method = DeconvMethod::VolumeEm;
  s.volume_em.max_iterations = 10;
  const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
  const RestorationResult g = on_gpu(sim.noisy, sim.irf, s);
  const std::string report = gpu().report().dump();
  EXPECT_NE(report.find("volume EM (--deconv volume-em) has no device kernel"), std::string::npos) << report;
  EXPECT_EQ(g.cube.counts, cpu.cube.counts) << "the CPU path ran";
  EXPECT_EQ(g.not_converged, cpu.not_converged);
}

// SBL's aligned shared profile (SblSettings::align_neighbours_bins, profile_alignment.hpp) on
// the device: restore_facts finds every window's onset and sbl_init reads each neighbour's
// window shifted onto the pixel's, by at most 8 bins. Behind gauss:300 on a 10 x 10 scan, of
// a K and of two points (whose returns arrive tens of bins apart at neighbouring scan points,
// so most shifts reach the bound), the device matches the CPU pixel by pixel (state, peak bin,
// peak amplitude) and over the whole cube, and SBL ran on the device; the aligned cube differs
// from the pooled one by far more than the backends do, so a device that ignored the shifts
// would fail.
TEST_F(GpuRestore, SblWithTheAlignedProfileMatchesTheCpu) {
  SimulationSettings points = paper_letter_settings();
  points.irf = "gauss:300";
  points.scan.n = 10;
  points.seed = 3;
  for (const auto& [label, sim] :
       {std::pair{std::string("the K"), letter_capture("gauss:300", 10, 3)},
        std::pair{std::string("two points"),
                  simulate_capture(parse_scene("point,depth=0.5,x=-0.15+point,depth=0.7,x=0.15,y=0.1"), points)}}) {
    RestorationSettings s;
    s.method = DeconvMethod::Sbl;
    s.sbl.max_iterations = 40;
    const RestorationResult pooled = restore_cube(sim.noisy, 0, sim.irf, s);
    s.sbl.align_neighbours_bins = 8;
    const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
    const RestorationResult g = on_gpu(sim.noisy, sim.irf, s);
    EXPECT_EQ(gpu().report().dump().find("deconvolution_on_cpu"), std::string::npos) << label << ": SBL ran on the device";
    const Compared c = compare_restorations(cpu, g, s.sbl.max_iterations);
    EXPECT_LE(c.split_at_cap * 50, c.pixels) << label;
    EXPECT_EQ(c.same_state, c.pixels) << label;
    EXPECT_EQ(c.same_peak, c.pixels) << label;
    EXPECT_EQ(c.close_amplitude, c.pixels) << label;
    const std::vector<double> ref(cpu.cube.counts.begin(), cpu.cube.counts.end());
    EXPECT_LE(relative_l2(g.cube.counts, ref), kBroadIrfRenderedCubeTolerance) << label;
    EXPECT_GT(relative_l2(pooled.cube.counts, ref), 10 * kBroadIrfRenderedCubeTolerance)
        << label << ": the alignment must matter here";
    EXPECT_GT(cpu.converged + cpu.not_converged, static_cast<int>(cpu.pixels.size()) / 4)
        << label << ": the scene must give SBL work to do";
  }
}

// SBL's photon-starved windows (SblSettings::starved_photons) on the device: restore_
// neighbourhood marks them, sbl_init gathers the wider profile and sbl_update halves the
// coupling. On a letter of 1.5e4 photons behind gauss:300 (8 x 8 scan points), with the
// threshold at the median of the restored pixels' five-pixel photon counts (so that some
// windows are starved and some not), the device marks the same pixels starved as the CPU and
// matches its SBL pixel by pixel (state, peak bin, peak amplitude), as the default does.
// A device that gathered the narrower profile, or kept the full coupling, fails it.
TEST_F(GpuRestore, SblWithPhotonStarvedWindowsMatchesTheCpu) {
  SimulationSettings sim_settings = paper_letter_settings();
  sim_settings.irf = "gauss:300";
  sim_settings.scan.n = 8;
  sim_settings.photons = 1.5e4;
  sim_settings.seed = 3;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:K,depth=0.65,size=0.5"), sim_settings);
  const TransientCube& c = sim.noisy;
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  s.sbl.max_iterations = 30;
  const RestorationResult defaults = restore_cube(c, 0, sim.irf, s);
  ASSERT_GT(static_cast<int>(c.pixel_count()) - defaults.empty, 20);
  s.sbl.starved_photons = test::median_profile_photons(c, defaults);
  const RestorationResult cpu = restore_cube(c, 0, sim.irf, s);
  ASSERT_GT(cpu.starved, 0);
  ASSERT_LT(cpu.starved, static_cast<int>(c.pixel_count()) - cpu.empty) << "some windows starved, some not";
  const RestorationResult g = on_gpu(c, sim.irf, s);
  EXPECT_EQ(gpu().report().dump().find("deconvolution_on_cpu"), std::string::npos) << "SBL ran on the device";
  const Compared compared = compare_restorations(cpu, g, s.sbl.max_iterations);
  EXPECT_LE(compared.split_at_cap * 50, compared.pixels);
  EXPECT_EQ(compared.same_state, compared.pixels);
  EXPECT_EQ(compared.same_peak, compared.pixels);
  EXPECT_EQ(compared.close_amplitude, compared.pixels);
  EXPECT_EQ(g.starved, cpu.starved);
  for (std::size_t p = 0; p < c.pixel_count(); ++p) EXPECT_EQ(g.pixels[p].starved, cpu.pixels[p].starved) << "pixel " << p;
}

// Step atoms in place of the spikes (deconv/step_atoms.hpp), which the device runs as the
// CPU does: its kernels fit with the IRF convolved with the atom and sbl_finish synthesises
// the window from the atoms' coefficients. Behind gauss:300 and the measured IRF, with the
// default rendering (residual and beam) and with the synthesis alone (residual off, no beam):
// the two backends agree pixel by pixel and over the whole cube (within
// kBroadIrfRenderedCubeTolerance behind gauss:300, kRenderedCubeTolerance behind the measured
// IRF), the restoration ran on the device, and the cube differs from the spikes' by far more
// than that tolerance (so a device that ignored the atoms would fail).
TEST_F(GpuRestore, SblWithStepAtomsMatchesTheCpu) {
  for (const std::string& irf : {std::string("gauss:300"), std::string(NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat")}) {
    const SimulatedCapture capture = letter_capture(irf, 10, 3);
    const double tolerance = irf == "gauss:300" ? kBroadIrfRenderedCubeTolerance : kRenderedCubeTolerance;
    for (bool rendered : {true, false}) {
      const std::string label = irf + (rendered ? ", residual and beam" : ", synthesis alone");
      RestorationSettings s;
      s.method = DeconvMethod::Sbl;
      s.sbl.max_iterations = 40;
      if (!rendered) {
        s.sbl.keep_residual = false;
        s.sbl.restoring_beam_bins = 0;
      }
      s.sbl.step_atom_bins = 0;
      const RestorationResult spikes = restore_cube(capture.noisy, 0, capture.irf, s);
      s.sbl.step_atom_bins = 4;  // 64 ps, twice the default's: the atom's taps reach further
      const auto [cpu, g] = expect_rendered_cube_matches_cpu(capture, s, label, tolerance);
      EXPECT_EQ(gpu().report().dump().find("deconvolution_on_cpu"), std::string::npos) << label << ": SBL ran on the device";
      const std::vector<double> spike_cube(spikes.cube.counts.begin(), spikes.cube.counts.end());
      EXPECT_GT(relative_l2(g.cube.counts, spike_cube), 10 * tolerance) << label;
      EXPECT_GT(cpu.converged + cpu.not_converged, static_cast<int>(cpu.pixels.size()) / 4)
          << "the scene must give SBL work to do";
    }
  }
  // An atom of one tap (0.1 bins: ceil(0.6) taps) is as long as the IRF it convolves: the
  // buffer must still hold the instrument's IRF after it for sbl_finish's residual.
  const SimulatedCapture capture = letter_capture("gauss:300", 10, 3);
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  s.sbl.max_iterations = 40;
  s.sbl.step_atom_bins = 0.1;
  s.sbl.step_atom_in_16ps_bins = false;
  expect_rendered_cube_matches_cpu(capture, s, "a one-tap atom", kBroadIrfRenderedCubeTolerance);
}

// Numerical stress in float32 (the CPU twin: Sbl.StaysFiniteAndPlacesReturnsAcrossNine-
// DecadesOfCounts in test_deconv.cpp): two returns of 3 to 1e9 counts each, noise-free and
// one Poisson draw at 1e5 and 1e9, behind the measured IRF and a 500 ps one, over a 400-bin
// window, restored on the device with the defaults (and with MacKay's update, one variance
// per window and a learned one at 1e6 and 1e9 counts). Every pixel matches the CPU (see
// compare_restorations) and the restored cube is finite. Without the model-error floor
// (SblSettings::model_error) the device lost the 500 ps case from 3e4 counts a return (a
// peak bin of ~1000 counts) on every pixel: fallbacks and pixels at the iteration cap where
// the CPU converged in 11-16 iterations, float32 not holding B's conditioning.
TEST_F(GpuRestore, SblMatchesTheCpuAcrossNineDecadesOfCounts) {
  struct Run {
    double amplitude;
    unsigned seed;  // 0: noise-free
    SblUpdate update;
    NoiseModel noise;
  };
  std::vector<Run> runs;
  for (auto [amplitude, seed] : {std::pair{3.0, 0u}, {1e3, 0u}, {3e4, 0u}, {1e6, 0u}, {1e9, 0u}, {1e5, 7u}, {1e9, 7u}})
    runs.push_back({amplitude, seed, SblUpdate::Mm, NoiseModel::Poisson});
  // The other updates and noise models at the two hardest amplitudes (all of them at every
  // amplitude take minutes on lavapipe; they passed there). EM is left out: where it converges
  // near the iteration cap on the CPU (86-93 of 100 iterations behind the 500 ps IRF) float32
  // reaches the cap, its peak amplitudes more than 1 % from the CPU's (README, the Vulkan engine's tests).
  for (auto [update, noise] : {std::pair{SblUpdate::MacKay, NoiseModel::Poisson}, {SblUpdate::Mm, NoiseModel::Fixed},
                               {SblUpdate::Mm, NoiseModel::Learned}})
    for (auto [amplitude, seed] : {std::pair{1e6, 0u}, {1e9, 7u}}) runs.push_back({amplitude, seed, update, noise});
  for (const test::DynamicRangeIrf& ic : test::dynamic_range_irfs())
    for (const Run& run : runs) {
      const auto [amplitude, seed, update, noise] = run;
      const std::string label = test::dynamic_range_label(ic, update, noise, amplitude, seed);
      const test::DynamicRangeCase c = test::dynamic_range_case(ic, amplitude, seed);
      const RestorationSettings s = test::dynamic_range_settings(update, noise, {100, 400});
      const RestorationResult cpu = restore_cube(c.cube, 0, ic.irf, s);
      const RestorationResult g = on_gpu(c.cube, ic.irf, s);
      EXPECT_EQ(gpu().report().dump().find("deconvolution_on_cpu"), std::string::npos) << label << ": SBL ran on the device";
      EXPECT_TRUE(std::all_of(g.cube.counts.begin(), g.cube.counts.end(), [](float v) { return std::isfinite(v); })) << label;
      EXPECT_EQ(g.fallback, 0) << label;
      const Compared m = compare_restorations(cpu, g, s.sbl.max_iterations);
      EXPECT_EQ(m.same_state, m.pixels) << label;
      EXPECT_EQ(m.same_peak, m.pixels) << label;
      EXPECT_EQ(m.close_amplitude, m.pixels) << label;
    }
}

TEST_F(GpuRestore, RichardsonLucyAndTikhonovMatchTheCpu) {
  const SimulatedCapture sim = letter_capture("gauss:500", 12, 5);
  for (DeconvMethod m : {DeconvMethod::RichardsonLucy, DeconvMethod::Tikhonov}) {
    RestorationSettings s;
    s.method = m;
    const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
    const RestorationResult g = on_gpu(sim.noisy, sim.irf, s);
    const std::vector<double> ref(cpu.cube.counts.begin(), cpu.cube.counts.end());
    EXPECT_LE(relative_l2(g.cube.counts, ref), 1e-4) << deconv_method_name(m);
    EXPECT_EQ(g.empty, cpu.empty) << deconv_method_name(m);
  }
  // The numerical stress case of SBL's tests above: two returns of 3 to 1e9 counts.
  const test::DynamicRangeIrf broad = test::dynamic_range_irfs()[1];
  for (DeconvMethod m : {DeconvMethod::RichardsonLucy, DeconvMethod::Tikhonov})
    for (double amplitude : {3.0, 1e3, 1e6, 1e9}) {
      const std::string label = std::string(deconv_method_name(m)) + ", " + std::to_string(amplitude) + " counts";
      const test::DynamicRangeCase c = test::dynamic_range_case(broad, amplitude);
      RestorationSettings s;
      s.method = m;
      s.windows = {{100, 400}};
      const RestorationResult cpu = restore_cube(c.cube, 0, broad.irf, s);
      const RestorationResult g = on_gpu(c.cube, broad.irf, s);
      const std::vector<double> ref(cpu.cube.counts.begin(), cpu.cube.counts.end());
      EXPECT_LE(relative_l2(g.cube.counts, ref), 1e-4) << label;
    }
}

TEST_F(GpuRestore, SeveralWindowsAndABackgroundAreHandledLikeTheCpu) {
  SimulationSettings s = paper_letter_settings();
  s.scan.n = 12;
  s.scan.nt = 1024;
  s.irf = "gauss:300";
  s.background_per_bin = 0.05;
  const SimulatedCapture sim =
      simulate_capture(parse_scene("letter:S,depth=0.4,x=0.12+letter:U,depth=1.4,x=-0.12"), s);
  RestorationSettings rs;
  rs.method = DeconvMethod::Tikhonov;
  const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, rs);
  ASSERT_EQ(cpu.windows.size(), 2u) << "the scene has two echo groups";
  const RestorationResult g = on_gpu(sim.noisy, sim.irf, rs);
  ASSERT_EQ(g.windows.size(), 2u);
  const std::vector<double> ref(cpu.cube.counts.begin(), cpu.cube.counts.end());
  EXPECT_LE(relative_l2(g.cube.counts, ref), 1e-4);
  EXPECT_EQ(g.empty, cpu.empty);
  for (std::size_t p = 0; p < cpu.pixels.size(); ++p) {
    EXPECT_NEAR(g.pixels[p].background, cpu.pixels[p].background, 1e-5 + 1e-5 * cpu.pixels[p].background);
    EXPECT_EQ(g.pixels[p].state, cpu.pixels[p].state);
  }
}

// Tikhonov-LCT of the measured data_s_u through both backends.
class GpuRestoredLct : public test::GpuTest {};

TEST_F(GpuRestoredLct, FrontViewsOfBothBackendsAgreeOnMeasuredData) {
  REQUIRE_SHARED_DATA();
  ReconstructionJob job;
  job.input = test::shared_file("data_s_u.mat");
  job.deconv.settings.method = DeconvMethod::Tikhonov;
  Json cpu_report, gpu_report;
  const Volume cpu = reconstruct_volume(job, nullptr, &cpu_report, nullptr);
  job.backend = &gpu();
  const Volume g = reconstruct_volume(job, nullptr, &gpu_report, nullptr);
  const std::vector<double> a = max_over_depth(cpu), b = max_over_depth(g);
  const ImageMetrics m = image_metrics(b, &a, cpu.nx, cpu.ny);
  EXPECT_GE(*m.ssim, 0.999);
  EXPECT_LE(relative_l2(g.data, std::vector<double>(cpu.data.begin(), cpu.data.end())), 1e-4);
  EXPECT_NE(gpu_report.dump().find("deconvolution.tikhonov"), std::string::npos) << "device time of the restoration";

}

// SBL-LCT through both backends on a simulated letter behind the measured IRF: the front
// views agree, and the device ran restoration and LCT in one submission.
TEST_F(GpuRestoredLct, SblLctFrontViewsOfBothBackendsAgree) {
  const std::string dir = test::scratch_dir("gpu_sbl_lct");
  const auto sim = test::run_nlos({"simulate", "--scene", "letter:F,depth=0.6,size=0.5", "--grid", "16", "--photons",
                                   "2e5", "--seed", "4", "--out", dir + "/f.mat"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  ReconstructionJob job;
  job.input = dir + "/f.mat";
  job.diffuse = true;
  job.deconv.settings.method = DeconvMethod::Sbl;
  Json cpu_report, gpu_report;
  const Volume cpu = reconstruct_volume(job, nullptr, &cpu_report, nullptr);
  job.backend = &gpu();
  const Volume g = reconstruct_volume(job, nullptr, &gpu_report, nullptr);
  const std::vector<double> a = max_over_depth(cpu), b = max_over_depth(g);
  const ImageMetrics m = image_metrics(b, &a, cpu.nx, cpu.ny);
  EXPECT_GE(*m.ssim, 0.999);
  const std::string text = gpu_report.dump();
  EXPECT_EQ(text.find("deconvolution_on_cpu"), std::string::npos) << text;
  EXPECT_NE(text.find("deconvolution.sbl"), std::string::npos);
  EXPECT_NE(text.find("lct.fft_forward"), std::string::npos);
}

}  // namespace
}  // namespace nlos
