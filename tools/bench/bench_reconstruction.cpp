// Benchmark of the CPU reference reconstructions on a measured capture: preparation and
// per-capture run time of LCT and f-k, their error against the reference volumes, and the
// ratio of each run to the time of its own two padded 3-D FFTs measured in the same process,
// and what choosing LCT's Wiener constant by GCV (--snr auto) adds to an LCT run, on the cube
// itself and, as behind a restoration, on it convolved with the IRF.
//
//   nlos_bench_reconstruction [CAPTURE.mat [REFERENCE_DIR]] [--repeats N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "deconv/convolution_model.hpp"
#include "deconv/irf_model.hpp"
#include "io/capture_reader.hpp"
#include "io/npy.hpp"
#include "metrics/metrics.hpp"
#include "pipeline/reconstruction.hpp"
#include "pipeline/restoration_stage.hpp"
#include "recon/fk_migration.hpp"
#include "recon/light_cone_transform.hpp"
#include "bench_timing.hpp"

namespace {
using nlos::bench::median_time;

double error_against(const nlos::Volume& v, const std::string& ref_path) {
  if (!std::filesystem::exists(ref_path)) return NAN;
  const nlos::NpyArray ref = nlos::read_npy(ref_path);
  if (ref.values.size() != v.data.size()) return NAN;
  return nlos::relative_l2(v.data, ref.values);
}

}  // namespace

int main(int argc, char** argv) {
  std::string capture = std::string(NLOS_SOURCE_DIR) + "/../shared/data/data_s_u.mat";
  std::string refs = std::string(NLOS_SOURCE_DIR) + "/../shared/data/reference";
  int repeats = 3;
  try {
    const std::vector<nlos::cli::FlagSpec> specs = {
        {"repeats", "N", "runs per measurement, the median is reported (default 3)"},
    };
    const auto parsed =
        nlos::cli::Arguments::for_program("Usage: nlos_bench_reconstruction [CAPTURE.mat [REFERENCE_DIR]] [flags]", specs, argc, argv, 2);
    if (!parsed) return 0;
    const nlos::cli::Arguments& a = *parsed;
    const std::vector<std::string>& pos = a.positional();
    if (pos.size() > 0) capture = pos[0];
    if (pos.size() > 1) refs = pos[1];
    if (auto n = a.integer_at_least("repeats", 1)) repeats = *n;
    nlos::ReconstructionJob job;
    job.input = capture;
    const nlos::Capture cap = nlos::read_capture(capture, {});
    const nlos::TransientCube cube =
        nlos::preprocess(cap.cube, cap.tof_grid_ps, nlos::resolve_preprocess(job, cap));
    const auto g = nlos::ConfocalGeometry::of(cube, "benchmark");
    const std::string stem = std::filesystem::path(capture).stem().string();
    nlos::bench::print_cpu_build();
    std::printf("capture %s: %d x %d x %d after preprocessing, %d worker threads, median of %d runs\n",
                capture.c_str(), g.n, g.n, g.nt, nlos::worker_threads(), repeats);

    // Baseline: one forward and one inverse FFT of the padded grid, as each reconstruction does.
    const nlos::PaddedGrid grid(g);
    nlos::ComplexGrid work = grid.zeros();
    for (std::size_t i = 0; i < work.size(); ++i) work[i] = nlos::Complex(std::sin(0.1 * i), 0);
    const double fft_pair_full = median_time(repeats, [&] {
      grid.fft.forward(work);
      grid.fft.inverse(work);
    });
    const double fft_pair_pruned = median_time(repeats, [&] {
      grid.fft.forward(work, grid.octant());
      grid.fft.inverse(work, grid.octant());
    });

    nlos::LightConeTransform lct;
    const double lct_prepare = median_time(1, [&] { lct.prepare(g, nlos::resolve_lct(job)); });
    nlos::Volume lct_vol;
    const double lct_run = median_time(repeats, [&] { lct_vol = lct.run(cube); });
    nlos::ReconstructionJob auto_job = job;
    auto_job.snr_by_gcv = true;
    nlos::LightConeTransform lct_auto;
    lct_auto.prepare(g, nlos::resolve_lct(auto_job));
    nlos::Volume auto_vol;
    nlos::WienerGcv choice;
    const double auto_run = median_time(repeats, [&] { auto_vol = lct_auto.run(cube, nullptr, &choice); });
    // Behind a restoration GCV scores the restored cube convolved with the IRF: the capture
    // stands in for the restored cube here (the cost does not depend on what the cube holds).
    const nlos::PreparedIrf irf = nlos::prepare_irf(nlos::load_irf(nlos::default_irf_path()), cube.bin_width_s);
    nlos::WienerGcv restored_choice;
    const double restored_auto_run = median_time(repeats, [&] {
      const nlos::TransientCube as_captured = nlos::convolve_cube_with_irf(cube, irf);
      auto_vol = lct_auto.run(cube, nullptr, &restored_choice, &as_captured);
    });
    nlos::FkMigration fk;
    const double fk_prepare = median_time(1, [&] { fk.prepare(g); });
    nlos::Volume fk_vol;
    const double fk_run = median_time(repeats, [&] { fk_vol = fk.run(cube); });

    std::printf("\n%-28s %10s\n", "padded grid FFT pair", "seconds");
    std::printf("%-28s %10.3f\n", "full (forward + inverse)", fft_pair_full);
    std::printf("%-28s %10.3f  (%.2fx faster)\n", "pruned to the octant", fft_pair_pruned, fft_pair_full / fft_pair_pruned);
    std::printf("\n%-8s %10s %10s %16s %18s\n", "method", "prepare s", "run s", "run / FFT pair", "rel. L2 vs ref");
    std::printf("%-8s %10.3f %10.3f %16.2f %18.3g\n", "LCT", lct_prepare, lct_run, lct_run / fft_pair_pruned,
                error_against(lct_vol, refs + "/" + stem + "_lct.npy"));
    std::printf("%-8s %10.3f %10.3f %16.2f %18.3g\n", "f-k", fk_prepare, fk_run, fk_run / fft_pair_pruned,
                error_against(fk_vol, refs + "/" + stem + "_fk.npy"));
    std::printf("%-8s %10s %10.3f %16.2f %18s  (%.2fx the fixed-constant run; chose snr %g%s)\n", "LCT auto", "-", auto_run,
                auto_run / fft_pair_pruned, "-", auto_run / lct_run, choice.chosen_snr(), choice.at_edge() ? ", at the edge" : "");
    std::printf("%-8s %10s %10.3f %16.2f %18s  (%.2fx the fixed-constant run: GCV on the cube convolved with the %d-bin IRF)\n",
                "LCT auto", "-", restored_auto_run, restored_auto_run / fft_pair_pruned, "-", restored_auto_run / lct_run,
                irf.length());
    std::printf("\nrel. L2 is nan where no reference volume exists for this capture; LCT auto (--snr auto) chooses its own\n"
                "constant, so it has none. The second LCT auto row is --snr auto behind a restoration: the cube convolved\n"
                "with the bundled IRF (as the restored cube is) and scored, then the cube itself filtered.\n");
  } catch (const nlos::InputError& e) {
    std::fprintf(stderr, "nlos_bench_reconstruction: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
