// nlos reconstruct: flags -> ReconstructionJob -> run_reconstruction.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "arguments.hpp"
#include "job_flags.hpp"
#include "commands.hpp"
#include "core/errors.hpp"
#include "pipeline/reconstruction.hpp"

namespace nlos::cli {
namespace {

const std::vector<FlagSpec>& reconstruct_flags() {
  static const std::vector<FlagSpec> flags = join(
      std::vector<FlagSpec>{
          {"out", "DIR", "output folder (created if missing); required"},
          {"method", "lct|fk", "reconstruction: light-cone transform (default) or f-k migration"},
      },
      capture_flag_specs(), deconv_flag_specs(false),
      std::vector<FlagSpec>{
          {"snr", "S|auto|reference", "LCT Wiener constant (default: the reference's, 0.8, 0.08 with --diffuse; behind --deconv, GCV's choice on the restored cube convolved back with the IRF, never below the reference's). auto: chosen from the cube by generalised cross-validation over 2^-10 .. 2^14 (behind --deconv, from the restored cube convolved back with the IRF), with no floor; reference: the reference's, behind --deconv too; the choice is reported in report.json"},
          {"diffuse", "", "diffuse target: t^4 weighting and snr 0.08 (LCT)"},
          {"weighting", "t2|t4", "LCT radiometric weighting, overriding --diffuse"},
          {"backprojection", "", "LCT with plain back-projection (conj(H)) instead of the Wiener inverse"},
          {"zmin", "M", "keep depths >= M metres in the volume and pictures"},
          {"zmax", "M", "keep depths <= M metres in the volume and pictures"},
          {"gamma", "G", "picture gamma, display = (v / max)^G (default 1)"},
          {"colormap", "NAME", "gray (default), hot, viridis or magma; depth.png uses viridis for gray"},
          {"display", "auto|full", "pictures: depths with echoes (auto, default) or the whole volume"},
          {"depth-mask", "F", "depth.png: hide pixels whose maximum is below F x the volume maximum (default 0.2)"},
          {"outputs", "LIST", "volume,pictures (default both); on the GPU backend only what is listed leaves the device"},
      },
      backend_flag_specs(), run_flag_specs());
  return flags;
}

}  // namespace

const char* const kReconstructUsage =
    "Usage: nlos reconstruct INPUT --out DIR [--method lct|fk] [flags]\n"
    "\n"
    "Reads a confocal capture, prepares it as the field's reference code does, reconstructs\n"
    "the hidden volume and writes into DIR:\n"
    "  volume.npy   float32 (Nz, Ny, Nx), z = 0 at the wall, x = first index of rect_data\n"
    "  front.png top.png side.png   maximum-intensity projections\n"
    "  depth.png    depth of each pixel's maximum, masked where weak\n"
    "  report.json  input facts, every parameter, stage times, volume statistics\n"
    "  status.npy status.png   with --deconv: every pixel's restoration status (see nlos deconv --help)\n"
    "--outputs volume or --outputs pictures writes only one of the two (with report.json).\n"
    "Files appear together when the run succeeds and not at all when it fails.\n"
    "\n"
    "Flags:\n";

int run_reconstruct(const std::vector<std::string>& args) {
  Arguments a(reconstruct_flags(), args);
  if (a.help_requested()) {
    std::cout << kReconstructUsage << Arguments::describe(reconstruct_flags());
    return 0;
  }
  if (a.positional().size() != 1)
    throw InputError("reconstruct takes exactly one INPUT file (see nlos reconstruct --help)");

  ReconstructionJob job;
  job.input = a.positional()[0];
  job.out_dir = a.text("out").value_or("");
  if (job.out_dir.empty()) throw InputError("--out DIR is required");
  if (auto m = a.text("method")) job.method = parse_method(*m);
  apply_capture_flags(a, job);
  apply_deconv_flags(a, job.deconv, DeconvMethod::None);
  job.diffuse = a.flag("diffuse");
  if (a.text("snr") == "auto") job.snr_by_gcv = true;
  else if (a.text("snr") == "reference") job.snr_reference = true;
  else if (auto s = a.number_above("snr", 0)) job.snr = *s;
  if (auto w = a.text("weighting")) {
    if (*w == "t2") job.falloff = Falloff::Retroreflective;
    else if (*w == "t4") job.falloff = Falloff::Diffuse;
    else throw InputError("--weighting must be t2 or t4, got '" + *w + "'");
  }
  job.backprojection = a.flag("backprojection");
  // Depths are measured from the wall: a negative one names nothing the volume holds.
  job.zmin_m = a.number_at_least("zmin", 0);
  job.zmax_m = a.number_above("zmax", 0);
  if (auto g = a.number_above("gamma", 0)) job.render.gamma = *g;
  if (auto c = a.text("colormap")) job.render.colormap = parse_colormap(*c);
  if (auto d = a.number("depth-mask")) {
    if (*d < 0 || *d > 1) throw InputError("--depth-mask must be between 0 and 1");
    job.render.depth_mask_fraction = *d;
  }
  if (auto d = a.text("display")) {
    if (*d != "auto" && *d != "full") throw InputError("--display must be auto or full, got '" + *d + "'");
    job.display_echo_window = *d == "auto";
  }
  if (auto o = a.text("outputs")) {
    job.write_volume = job.write_pictures = false;
    std::stringstream items(*o);
    for (std::string item; std::getline(items, item, ',');) {
      if (item.empty()) continue;
      if (item == "volume") job.write_volume = true;
      else if (item == "pictures") job.write_pictures = true;
      else throw InputError("--outputs takes volume and/or pictures (comma-separated), got '" + item + "'");
    }
    if (!job.write_volume && !job.write_pictures) throw InputError("--outputs: ask for the volume, the pictures or both");
  }
  const ProgressFn progress = apply_run_flags(a);
  const std::unique_ptr<ReconstructionBackend> backend = make_backend(a);
  job.backend = backend.get();
  const bool quiet = !progress;
  const ReconstructionResult result = run_reconstruction(job, progress);
  if (!quiet) {
    const Volume& v = result.volume;
    std::cout << std::fixed << std::setprecision(3) << "volume " << v.nz << " x " << v.ny << " x " << v.nx << " (z, y, x)";
    if (!v.data.empty()) std::cout << ", strongest voxel at depth " << v.depth_of_slice(compute_stats(v).argmax_z) << " m";
    if (result.projections)
      std::cout << "; pictures show " << result.display_zmin_m << "-" << result.display_zmax_m << " m";
    std::cout << "\n";
    for (const auto& f : result.files) std::cout << "wrote " << f << "\n";
  }
  return 0;
}

}  // namespace nlos::cli
