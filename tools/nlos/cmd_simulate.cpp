// nlos simulate: a noisy confocal capture of a described scene, with its ground truth.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "arguments.hpp"
#include "commands.hpp"
#include "core/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/json_writer.hpp"
#include "io/mat_file.hpp"
#include "io/npy.hpp"
#include "io/png_writer.hpp"
#include "job_flags.hpp"
#include "pipeline/restoration_stage.hpp"
#include "render/projections.hpp"
#include "sim/capture_simulator.hpp"

namespace nlos::cli {
namespace {
namespace fs = std::filesystem;

const std::vector<FlagSpec>& simulate_flags() {
  static const std::vector<FlagSpec> flags = join(
      std::vector<FlagSpec>{
          {"scene", "SPEC", "objects joined by '+': letter:E|mask:FILE.png|plane|point with ,depth= ,size= ,x= ,y= ,tilt_x= ,tilt_y= ,albedo="},
          {"out", "FILE.mat", "capture to write (Stanford layout with bin_ps); ground truth goes beside it"},
          {"grid", "N", "scan points per side (default 32)"},
          {"bins", "T", "time bins (default 512)"},
          {"bin-ps", "PS", "bin width in picoseconds (default 16)"},
          {"wall-width", "M", "wall HALF-width in metres (default 0.5)"},
          {"irf", "SPEC", "none, FILE, gauss:FWHM_PS or emg:FWHM_PS,TAIL_PS (default: bundled measured SPAD IRF)"},
          {"photons", "N", "expected signal photons in the whole capture (default 1e6)"},
          {"background", "B", "expected background counts per bin and pixel (default 0.01)"},
          {"falloff", "diffuse|retro", "1/r^4 (default) or 1/r^2"},
          {"seed", "S", "random seed of the Poisson draw (default 1)"},
          {"surface-step", "auto|scan|MM",
           "distance between the points a surface is sampled into: auto, the finer of a quarter of the scan step and c dt / 4 "
           "(1.2 mm at 16 ps), so that a surface seen obliquely returns a smooth run, not a comb; scan, a quarter of the scan "
           "step (the simulator before the step followed the bins); or millimetres (default auto)"},
      },
      run_flag_specs());
  return flags;
}

// Ground truth as front.png shows a reconstruction: x flipped, y = -w at the top.
Image2d as_front_view(const std::vector<float>& values, int n) {
  Image2d img;
  img.width = img.height = n;
  img.values.resize(values.size());
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) img.at(n - 1 - x, y) = values[static_cast<std::size_t>(y) * n + x];
  return img;
}

}  // namespace

int run_simulate(const std::vector<std::string>& args) {
  Arguments a(simulate_flags(), args);
  if (a.help_requested()) {
    std::cout << "Usage: nlos simulate --scene SPEC --out FILE.mat [flags]\n\n"
                 "Simulates a confocal capture of SPEC (the forward model: 1/r^4 or 1/r^2 returns, IRF,\n"
                 "photon budget, background, Poisson noise) and writes, for FILE.mat = DIR/NAME.mat:\n"
                 "  NAME.mat          the noisy capture (rect_data, width, bin_ps); nlos reconstruct reads it\n"
                 "  NAME_clean.npy    its expected counts (IRF-blurred, with background), (Nx, Ny, T)\n"
                 "  NAME_impulse.npy  the transients before the IRF, same photon scale, (Nx, Ny, T)\n"
                 "  NAME_albedo.npy/.png  albedo seen from each scan point, (Ny, Nx)\n"
                 "  NAME_depth.npy/.png   its depth in metres (NaN where nothing), (Ny, Nx)\n"
                 "  NAME_irf.csv      the IRF used, at the capture's bins (time s, counts)\n"
                 "  NAME_scene.json   every setting\n"
                 "Example: --scene \"letter:S,depth=0.5,x=0.12+letter:U,depth=0.9,x=-0.12\"\n\nFlags:\n"
              << Arguments::describe(simulate_flags());
    return 0;
  }
  if (!a.positional().empty()) throw InputError("simulate takes no positional arguments (see nlos simulate --help)");
  const std::string scene_spec = a.text("scene").value_or("");
  if (scene_spec.empty()) throw InputError("--scene SPEC is required");
  const std::string out_path = a.text("out").value_or("");
  if (out_path.empty()) throw InputError("--out FILE.mat is required");
  // The capture is a MAT file that nlos reconstruct recognises by content; a name that says
  // otherwise would mislead every other tool.
  if (fs::path(out_path).extension() != ".mat" || fs::path(out_path).stem().empty())
    throw InputError("--out " + out_path + ": the capture is written as a .mat file, give DIR/NAME.mat");
  SimulationSettings s;
  s.scan.n = a.integer("grid").value_or(32);
  s.scan.nt = a.integer("bins").value_or(512);
  s.scan.bin_width_s = a.number("bin-ps").value_or(16) * 1e-12;
  s.scan.wall_half_width_m = a.number("wall-width").value_or(0.5);
  const std::string falloff = a.text("falloff").value_or("diffuse");
  if (falloff != "diffuse" && falloff != "retro") throw InputError("--falloff must be diffuse or retro");
  set_surface_step(a.text("surface-step").value_or("auto"), "--surface-step", s.scan);
  s.scan.falloff = falloff == "diffuse" ? Falloff::Diffuse : Falloff::Retroreflective;
  s.irf = a.text("irf").value_or("");
  if (s.irf.empty()) s.irf = default_irf_path();
  s.photons = a.number("photons").value_or(1e6);
  s.background_per_bin = a.number("background").value_or(0.01);
  const double seed = a.number("seed").value_or(1);
  if (seed < 0 || seed != std::floor(seed)) throw InputError("--seed must be a non-negative integer");
  s.seed = static_cast<std::uint64_t>(seed);
  if (s.scan.n < 2 || s.scan.n > 1024) throw InputError("--grid must be between 2 and 1024");
  if (s.scan.nt < 2 || s.scan.nt > 1 << 16) throw InputError("--bins must be between 2 and 65536");
  const ProgressFn progress = apply_run_flags(a);

  const std::vector<SceneObject> scene = parse_scene(scene_spec);
  const fs::path target(out_path);
  const std::string stem = target.stem().string();
  OutputFolder out(target.parent_path().empty() ? "." : target.parent_path().string());
  if (progress) progress("simulating " + scene_spec);
  const SimulatedCapture sim = simulate_capture(scene, s);
  const TransientCube& c = sim.noisy;
  const std::vector<std::size_t> cube_shape = {static_cast<std::size_t>(c.nx), static_cast<std::size_t>(c.ny),
                                               static_cast<std::size_t>(c.nt)};
  {
    NumericArray rect{{cube_shape[0], cube_shape[1], cube_shape[2]}, std::vector<double>(c.counts.size())};
    for (int t = 0; t < c.nt; ++t)
      for (int iy = 0; iy < c.ny; ++iy)
        for (int ix = 0; ix < c.nx; ++ix)
          rect.values[ix + static_cast<std::size_t>(c.nx) * (iy + static_cast<std::size_t>(c.ny) * t)] = c.at(ix, iy, t);
    MatFile::write(out.stage(target.filename().string()),
                   {{"rect_data", rect},
                    {"width", NumericArray{{1, 1}, {s.scan.wall_half_width_m}}},
                    {"bin_ps", NumericArray{{1, 1}, {s.scan.bin_width_s * 1e12}}}},
                   false);
  }
  write_npy_f32(out.stage(stem + "_clean.npy"), cube_shape, sim.expected.counts.data());
  write_npy_f32(out.stage(stem + "_impulse.npy"), cube_shape, sim.impulse.counts.data());
  const std::size_t n = static_cast<std::size_t>(s.scan.n);
  write_npy_f32(out.stage(stem + "_albedo.npy"), {n, n}, sim.truth.albedo.data());
  write_npy_f32(out.stage(stem + "_depth.npy"), {n, n}, sim.truth.depth_m.data());
  write_png(out.stage(stem + "_albedo.png"), render_intensity(as_front_view(sim.truth.albedo, s.scan.n), {}));
  write_png(out.stage(stem + "_depth.png"), render_depth(as_front_view(sim.truth.depth_m, s.scan.n), {}));
  {
    std::ofstream irf(out.stage(stem + "_irf.csv"));
    irf << "time_s,counts\n";
    irf.precision(10);
    for (int k = 0; k < sim.irf.length(); ++k)
      irf << (k - sim.irf.origin) * s.scan.bin_width_s << "," << sim.irf.h[k] << "\n";
    if (sim.irf.length() == 0) irf << "0,1\n";  // "none": an impulse
  }
  {
    Json j = Json::object();
    j["scene"] = scene_spec;
    j["grid"] = s.scan.n;
    j["bins"] = s.scan.nt;
    j["bin_ps"] = s.scan.bin_width_s * 1e12;
    j["wall_half_width_m"] = s.scan.wall_half_width_m;
    j["falloff"] = falloff;
    j["irf"] = s.irf;
    j["irf_fwhm_bins"] = sim.irf.fwhm_bins;
    j["photons"] = s.photons;
    j["background_per_bin"] = s.background_per_bin;
    j["seed"] = static_cast<double>(s.seed);
    j["scene_points"] = static_cast<double>(sim.scene_points);
    j["surface_step"] = surface_step_name(s.scan);
    j["surface_step_mm"] = surface_sample_step(s.scan) * 1e3;
    j["noisy_total_counts"] = c.total_counts();
    write_json_file(out.stage(stem + "_scene.json"), j);
  }
  const auto files = out.commit();
  if (progress) {
    std::cout << "capture " << c.nx << " x " << c.ny << " x " << c.nt << ", " << c.total_counts() << " counts\n";
    for (const auto& f : files) std::cout << "wrote " << f << "\n";
  }
  return 0;
}

}  // namespace nlos::cli
