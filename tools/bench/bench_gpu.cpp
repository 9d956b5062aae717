// Benchmark of the Vulkan engine against the CPU reference in the same process: LCT and f-k
// on a measured capture (prepare, end-to-end run, device time per stage, the ratio of each
// reconstruction's device time to its own two FFTs, relative L2 against the CPU volume), and
// SBL restoration of a simulated letter behind the measured IRF (device vs CPU time, pixels
// with the same state).
//
//   nlos_bench_gpu [CAPTURE.mat] [--repeats N] [--device INDEX|NAME] [--sbl-grid N]
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "io/capture_reader.hpp"
#include "metrics/metrics.hpp"
#include "pipeline/reconstruction.hpp"
#include "pipeline/restoration_stage.hpp"
#include "sim/capture_simulator.hpp"
#include "stages/gpu_backend.hpp"
#include "vk_error.hpp"
#include "bench_timing.hpp"

namespace {
using nlos::bench::median_time;

void print_device_stages(const nlos::gpu::GpuBackend& gpu, const char* prefix) {
  double total = 0, ffts = 0;
  for (const auto& [name, s] : gpu.device_stage_seconds()) {
    std::printf("    %-28s %9.4f s\n", name.c_str(), s);
    if (name.rfind(prefix, 0) == 0) {
      total += s;
      if (name.find("fft") != std::string::npos) ffts += s;
    }
  }
  if (ffts > 0) std::printf("    %-28s %9.2f\n", "stage / its own two FFTs", total / ffts);
}

}  // namespace

int main(int argc, char** argv) {
  std::string capture = std::string(NLOS_SOURCE_DIR) + "/../shared/data/data_s_u.mat";
  int repeats = 3, sbl_grid = 16;
  nlos::gpu::ContextOptions options;
  try {
    const std::vector<nlos::cli::FlagSpec> specs = {
        {"repeats", "N", "runs per measurement, the median is reported (default 3)"},
        {"device", "INDEX|NAME", "Vulkan device (default: as nlos chooses)"},
        {"sbl-grid", "N", "scan points per side of the simulated SBL letter (default 16)"},
    };
    const auto parsed = nlos::cli::Arguments::for_program("Usage: nlos_bench_gpu [CAPTURE.mat] [flags]", specs, argc, argv, 1);
    if (!parsed) return 0;
    const nlos::cli::Arguments& a = *parsed;
    if (!a.positional().empty()) capture = a.positional().front();
    if (auto n = a.integer_at_least("repeats", 1)) repeats = *n;
    if (auto d = a.text("device")) options.device_selector = *d;
    if (auto n = a.integer_at_least("sbl-grid", 2)) sbl_grid = *n;
    nlos::gpu::GpuBackend gpu(options);
    gpu.force_device_sbl(true);
    nlos::CpuBackend cpu;
    const auto& d = gpu.context().info();
    std::printf("device: %s (%s, Vulkan %s); CPU reference on %d worker threads; median of %d runs\n", d.name.c_str(),
                d.type.c_str(), d.api_version.c_str(), nlos::worker_threads(), repeats);

    nlos::ReconstructionJob job;
    job.input = capture;
    const nlos::Capture cap = nlos::read_capture(capture, {});
    const nlos::TransientCube cube = nlos::preprocess(cap.cube, cap.tof_grid_ps, nlos::resolve_preprocess(job, cap));
    const nlos::LctSettings lct = nlos::resolve_lct(job);
    std::printf("capture %s: %d x %d x %d after preprocessing\n\n", capture.c_str(), cube.nx, cube.ny, cube.nt);
    std::printf("%-8s %12s %12s %12s %10s %14s\n", "method", "gpu prep s", "gpu run s", "cpu run s", "cpu/gpu",
                "rel. L2 vs cpu");
    nlos::LctSettings lct_auto = lct;
    lct_auto.snr_by_gcv = true;  // --snr auto: the constant chosen by GCV on each backend
    const struct {
      const char* name;
      const nlos::LctSettings* settings;  // null: f-k
    } methods[] = {{"LCT", &lct}, {"LCT auto", &lct_auto}, {"f-k", nullptr}};
    for (const auto& m : methods) {
      const bool is_lct = m.settings != nullptr;
      nlos::StageTimes prep;
      const double gpu_prepare = median_time(1, [&] {
        is_lct ? gpu.lct(cube, *m.settings, &prep) : gpu.fk(cube, &prep);
      });  // includes the first run
      nlos::Volume g, c;
      const double gpu_run = median_time(repeats, [&] { g = is_lct ? gpu.lct(cube, *m.settings, nullptr) : gpu.fk(cube, nullptr); });
      const double cpu_run = median_time(repeats, [&] { c = is_lct ? cpu.lct(cube, *m.settings, nullptr) : cpu.fk(cube, nullptr); });
      double prepare = 0;
      for (const auto& [stage, s] : prep.entries)
        if (stage.find("prepare") != std::string::npos) prepare += s;
      std::printf("%-8s %12.3f %12.3f %12.3f %10.2f %14.3g\n", m.name, prepare, gpu_run, cpu_run, cpu_run / gpu_run,
                  nlos::relative_l2(g.data, std::vector<double>(c.data.begin(), c.data.end())));
      (void)gpu_prepare;
      print_device_stages(gpu, is_lct ? "lct." : "fk.");
    }

    // --snr auto behind a restoration: Tikhonov with the bundled IRF in front of LCT, the
    // constant fixed and chosen by GCV on the restored cube convolved with the IRF (the
    // device's irf_convolve and a second scored spectrum), on both backends.
    {
      const nlos::PreparedIrf irf = nlos::prepare_irf(nlos::load_irf(nlos::default_irf_path()), cube.bin_width_s);
      nlos::RestorationSettings tk;
      tk.method = nlos::DeconvMethod::Tikhonov;
      nlos::RestorationRequest req;
      req.irf = &irf;
      req.settings = &tk;
      for (const auto& m : {methods[0], methods[1]}) {
        nlos::ReconstructionOutputs g, c;
        auto on = [&](nlos::ReconstructionBackend& b) {
          return b.reconstruct(cube, &req, nullptr, true, *m.settings, nlos::OutputRequest{}, nullptr);
        };
        on(gpu);  // prepares
        const double gpu_run = median_time(repeats, [&] { g = on(gpu); });
        const double cpu_run = median_time(repeats, [&] { c = on(cpu); });
        const std::string name = std::string("TK + ") + m.name;
        std::printf("%-12s %8s %12.3f %12.3f %10.2f %14.3g%s\n", name.c_str(), "-", gpu_run, cpu_run, cpu_run / gpu_run,
                    nlos::relative_l2(g.volume.data, std::vector<double>(c.volume.data.begin(), c.volume.data.end())),
                    g.wiener_gcv ? ("  (chose snr " + std::to_string(g.wiener_gcv->chosen_snr()) + ", the CPU " +
                                    std::to_string(c.wiener_gcv->chosen_snr()) + ")").c_str()
                                 : "");
        print_device_stages(gpu, m.settings->snr_by_gcv ? "lct." : "deconvolution.");
      }
    }

    // SBL restoration of a simulated letter behind the measured IRF.
    nlos::SimulationSettings s = nlos::paper_letter_settings();
    s.irf = std::string(NLOS_SOURCE_DIR) + "/assets/spad_jitter_4ps_system.mat";
    s.scan.n = sbl_grid;
    const nlos::SimulatedCapture sim = nlos::simulate_capture(nlos::parse_scene("letter:E,depth=0.6,size=0.5"), s);
    nlos::RestorationSettings rs;
    rs.method = nlos::DeconvMethod::Sbl;
    nlos::RestorationRequest req;
    req.irf = &sim.irf;
    req.settings = &rs;
    nlos::RestorationResult gr, cr;
    const double gpu_sbl = median_time(1, [&] { gr = gpu.restore(sim.noisy, req, nullptr); });
    const double cpu_sbl = median_time(1, [&] { cr = cpu.restore(sim.noisy, req, nullptr); });
    int same = 0;
    for (std::size_t p = 0; p < cr.pixels.size(); ++p) same += cr.pixels[p].state == gr.pixels[p].state;
    std::printf("\nSBL, simulated E %d x %d x %d, measured IRF (%d bins), %d pixels deconvolved:\n", sbl_grid, sbl_grid,
                s.scan.nt, sim.irf.length(), static_cast<int>(cr.pixels.size()) - cr.empty);
    std::printf("  gpu %.3f s (%.6f device-s/pixel), cpu %.3f s (%.6f CPU-s/pixel, paper 0.016231); cpu/gpu %.2f\n",
                gpu_sbl, gr.seconds_per_pixel, cpu_sbl, cr.seconds_per_pixel, cpu_sbl / gpu_sbl);
    std::printf("  same state on %d of %zu pixels; mean iterations gpu %.1f, cpu %.1f; photon-starved pixels gpu %d, cpu %d\n",
                same, cr.pixels.size(), gr.mean_iterations, cr.mean_iterations, gr.starved, cr.starved);
  } catch (const nlos::InputError& e) {
    std::fprintf(stderr, "nlos_bench_gpu: error: %s\n", e.what());
    return 2;
  } catch (const nlos::gpu::DeviceError& e) {
    std::fprintf(stderr, "nlos_bench_gpu: no usable Vulkan device: %s\n", e.what());
    return 2;
  }
  return 0;
}
