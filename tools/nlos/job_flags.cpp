#include "job_flags.hpp"

#include <iostream>

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "sbl_flags.hpp"
#include "stages/gpu_backend.hpp"
#include "vk_error.hpp"

namespace nlos::cli {
namespace {

int binning_log2(int factor) {
  if (factor < 1 || (factor & (factor - 1)) != 0)
    throw InputError("--binning must be a power of two (1, 2, 4, ...), got " + std::to_string(factor));
  int k = 0;
  while ((1 << k) < factor) ++k;
  return k;
}

}  // namespace

std::vector<FlagSpec> capture_flag_specs() {
  return {
      {"format", "NAME", "auto (default), stanford, fk, zaragoza or npy"},
      {"bin-ps", "PS", "native time-bin width in picoseconds (stanford 4, fk 32; required for npy)"},
      {"wall-width", "M", "wall HALF-width in metres, as the `width` of Stanford files (required for npy)"},
      {"tof", "FILE", "f-k layout: tof.mat with `tofgrid` (ps per scan point)"},
      {"binning", "F", "sum F neighbouring time bins, F a power of two (stanford default 4, else 1)"},
      {"trim-bins", "N", "zero the first N native bins, the direct return (stanford default 600, else 0)"},
      {"keep-bins", "N", "keep only the first N native bins after the tof shift (fk default 512)"},
  };
}

std::vector<FlagSpec> deconv_flag_specs(bool deconv_required) {
  const std::vector<FlagSpec> restoration = {
      {"deconv", "none|sbl|rl|tikhonov|volume-em",
       deconv_required ? "transient restoration (default sbl)" : "transient restoration before reconstruction (default none)"},
      {"irf", "SPEC", "FILE (.mat t_1/counts_1, CSV, .npy), gauss:FWHM_PS or emg:FWHM_PS,TAIL_PS (default: bundled measured SPAD IRF)"},
      {"window", "START:LEN[,...]", "deconvolve bins START..START+LEN-1 of the binned cube; several windows comma-separated (default: one window of >= 256 bins around the echoes, or one per echo group when they span more and quiet gaps separate them)"},
  };
  const std::vector<FlagSpec> baselines = {
      {"rl-iterations", "N", "Richardson-Lucy iterations (default 50)"},
      {"tikhonov-lambda", "L", "Tikhonov/Wiener regularisation, relative to |H(0)|^2 = 1 (default 0.01)"},
      {"em-iterations", "N", "volume EM: the iteration cap (default 100)"},
      {"em-tolerance", "F", "volume EM: converged when an iteration raises the log-likelihood by less than F times the first iteration's gain (default 1e-5)"},
      {"em-support", "F", "volume EM: voxels seen with less than F of the largest sensitivity at their depth are held at 0 (default 0.1)"},
      {"empty-sigma", "K", "pixels whose window counts exceed background by less than K sigma are left alone (default 3; under SBL unless their neighbourhood's do)"},
      {"allow-negative", "", "keep negative values of SBL and Tikhonov (default: clip at 0)"},
  };
  return join(restoration, sbl_flag_specs(), baselines);
}

std::vector<FlagSpec> run_flag_specs() {
  return {
      {"threads", "N", "worker threads (default: all cores)"},
      {"quiet", "", "no progress lines"},
  };
}

std::vector<FlagSpec> backend_flag_specs() {
  return {
      {"backend", "gpu|cpu", "where restoration and LCT / f-k run: the Vulkan engine or the CPU reference (default gpu if a Vulkan device exists)"},
      {"device", "INDEX|NAME", "Vulkan device: index or part of the name in `nlos devices` (default: $NLOS_DEVICE, else discrete > integrated > virtual > cpu)"},
      {"device-sbl", "", "run SBL on the Vulkan device even when it is a CPU device (lavapipe), where the CPU path is faster"},
  };
}

std::unique_ptr<ReconstructionBackend> make_backend(const Arguments& a) {
  const std::optional<std::string> backend = a.text("backend");
  if (backend && *backend != "gpu" && *backend != "cpu")
    throw InputError("--backend must be gpu or cpu, got '" + *backend + "'");
  if (backend && *backend == "cpu") {
    if (a.text("device")) throw InputError("--device chooses a Vulkan device and needs --backend gpu");
    if (a.flag("device-sbl")) throw InputError("--device-sbl needs --backend gpu");
    return nullptr;
  }
  gpu::ContextOptions options;
  options.device_selector = a.text("device").value_or("");
  try {
    auto gpu = std::make_unique<gpu::GpuBackend>(options);
    gpu->force_device_sbl(a.flag("device-sbl"));
    return gpu;
  } catch (const gpu::DeviceError& e) {
    if (backend) throw InputError(std::string("--backend gpu: ") + e.what());
    std::cerr << "nlos: notice: no usable Vulkan device (" << e.what() << "); using the CPU backend\n";
    return nullptr;
  }
}

void apply_capture_flags(const Arguments& a, ReconstructionJob& job) {
  if (auto f = a.text("format")) job.read.format = parse_capture_format(*f);
  if (auto b = a.number_above("bin-ps", 0)) job.read.bin_width_ps = *b;
  if (auto w = a.number_above("wall-width", 0)) job.read.wall_half_width_m = *w;
  job.read.tof_path = a.text("tof").value_or("");
  if (auto f = a.integer("binning")) job.binning_log2 = binning_log2(*f);
  if (auto t = a.integer_at_least("trim-bins", 0)) job.trim_native_bins = *t;
  if (auto k = a.integer_at_least("keep-bins", 1)) job.keep_bins = *k;
}

void apply_deconv_flags(const Arguments& a, DeconvolutionOptions& o, DeconvMethod default_method) {
  RestorationSettings& s = o.settings;
  s.method = default_method;
  if (auto d = a.text("deconv")) s.method = parse_deconv_method(*d);
  o.irf = a.text("irf").value_or("");
  if (auto w = a.text("window")) s.windows = parse_windows(*w);
  apply_sbl_flags(a, s.sbl);
  if (auto i = a.integer_at_least("rl-iterations", 1)) s.rl.iterations = *i;
  if (auto l = a.number_above("tikhonov-lambda", 0)) s.tikhonov.lambda = *l;
  if (auto i = a.integer_at_least("em-iterations", 1)) s.volume_em.max_iterations = *i;
  if (auto f = a.number_at_least("em-tolerance", 0)) s.volume_em.tolerance = *f;
  if (auto f = a.number_at_least("em-support", 0)) {
    if (*f >= 1) throw InputError("--em-support must be below 1, got " + std::to_string(*f));
    s.volume_em.support_fraction = *f;
  }
  if (auto k = a.number_at_least("empty-sigma", 0)) s.empty_sigma = *k;
  s.nonnegative = !a.flag("allow-negative");
  s.sbl.nonnegative = s.nonnegative;
}

ProgressFn apply_run_flags(const Arguments& a) {
  if (auto t = a.integer_between("threads", 1, kMaxWorkerThreads)) set_worker_threads(*t);
  // Progress goes to stdout: stderr carries nothing but the one line that names a problem.
  if (a.flag("quiet")) return nullptr;
  return [](const std::string& s) { std::cout << "nlos: " << s << std::endl; };
}

}  // namespace nlos::cli
