// nlos deconv: restore the transients of a capture and write the restored cube.
#include <iostream>
#include <sstream>

#include "arguments.hpp"
#include "commands.hpp"
#include "core/errors.hpp"
#include "job_flags.hpp"
#include "pipeline/deconvolution_job.hpp"

namespace nlos::cli {
namespace {

const std::vector<FlagSpec>& deconv_flags() {
  static const std::vector<FlagSpec> flags =
      join(std::vector<FlagSpec>{{"out", "DIR", "output folder (created if missing); required"},
                                 {"pixels", "X,Y;X,Y", "pixels to plot in transients.png (default: four spread over echo strength)"},
                                 {"diffuse", "", "volume EM: fit with the light-cone model of diffuse returns (t^4 weighting), as nlos reconstruct --diffuse (default: retroreflective, t^2)"}},
           capture_flag_specs(), deconv_flag_specs(true), backend_flag_specs(), run_flag_specs());
  return flags;
}

std::vector<std::pair<int, int>> parse_pixels(const std::string& text) {
  std::vector<std::pair<int, int>> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';')) {
    const auto comma = item.find(',');
    try {
      std::size_t a = 0, b = 0;
      if (comma == std::string::npos) throw 0;
      const int x = std::stoi(item.substr(0, comma), &a), y = std::stoi(item.substr(comma + 1), &b);
      if (a != comma || b != item.size() - comma - 1) throw 0;
      out.emplace_back(x, y);
    } catch (...) {
      throw InputError("--pixels expects X,Y;X,Y..., got '" + text + "'");
    }
  }
  return out;
}

}  // namespace

const char* const kDeconvUsage =
    "Usage: nlos deconv INPUT --out DIR [--deconv sbl|rl|tikhonov|volume-em] [--irf SPEC] [flags]\n"
    "\n"
    "Reads and preprocesses a capture like `nlos reconstruct`, gates the time window that holds\n"
    "the echoes, removes each pixel's background and restores every pixel that has an echo.\n"
    "Writes into DIR:\n"
    "  restored.npy     float32 (Nx, Ny, T) at the working (binned) bin width: the restored cube,\n"
    "                   zero outside the window; reconstruct it with\n"
    "                   nlos reconstruct DIR/restored.npy --bin-ps B --wall-width W --out ...\n"
    "  transients.png   raw and restored transients of a few pixels, with the restored one\n"
    "                   convolved back with the IRF over the counts (the fit) and its chi-square\n"
    "  status.npy       float32 (Nx, Ny, 8): every pixel's state (0 empty, 1 converged, 2 at the\n"
    "                   iteration cap, 3 fallback, 4 restored), iterations, active bins, noise\n"
    "                   variance, background per bin, echo from neighbourhood, photon-starved, and\n"
    "                   the fit: reduced chi-square of the restored transient convolved back with\n"
    "                   the IRF against the counts, about 1 where it explains them to the photon\n"
    "                   noise (report.json names the channels)\n"
    "  status.png       those as maps, oriented like front.png\n"
    "  report.json      IRF, window, settings, per-pixel status summary and fit, times\n"
    "\n"
    "Flags:\n";

int run_deconv(const std::vector<std::string>& args) {
  Arguments a(deconv_flags(), args);
  if (a.help_requested()) {
    std::cout << kDeconvUsage << Arguments::describe(deconv_flags());
    return 0;
  }
  if (a.positional().size() != 1) throw InputError("deconv takes exactly one INPUT file (see nlos deconv --help)");
  ReconstructionJob job;
  job.input = a.positional()[0];
  job.out_dir = a.text("out").value_or("");
  if (job.out_dir.empty()) throw InputError("--out DIR is required");
  apply_capture_flags(a, job);
  apply_deconv_flags(a, job.deconv, DeconvMethod::Sbl);
  if (a.flag("diffuse")) job.deconv.settings.volume_em.falloff = Falloff::Diffuse;
  std::vector<std::pair<int, int>> pixels;
  if (auto p = a.text("pixels")) pixels = parse_pixels(*p);
  const ProgressFn progress = apply_run_flags(a);
  const std::unique_ptr<ReconstructionBackend> backend = make_backend(a);
  job.backend = backend.get();
  const DeconvolutionJobResult r = run_deconvolution_job(job, pixels, progress);
  if (progress) {
    std::cout << restoration_summary(r.outcome.result) << "\n";
    for (const auto& f : r.files) std::cout << "wrote " << f << "\n";
  }
  return 0;
}

}  // namespace nlos::cli
