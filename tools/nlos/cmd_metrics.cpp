// nlos metrics: image quality of reconstructions and transient quality of restored cubes
// against ground truth (algorithms.md §7), as a table and optionally JSON.
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "arguments.hpp"
#include "commands.hpp"
#include "core/errors.hpp"
#include "deconv/temporal_gating.hpp"
#include "io/atomic_output.hpp"
#include "io/capture_reader.hpp"
#include "io/file_probe.hpp"
#include "io/json_writer.hpp"
#include "io/npy.hpp"
#include "metrics/metrics.hpp"
#include "metrics/transient_summary.hpp"

namespace nlos::cli {
namespace {

const std::vector<FlagSpec>& metrics_flags() {
  static const std::vector<FlagSpec> flags = {
      {"truth", "ALBEDO.npy", "ground-truth albedo image (Ny, Nx), e.g. NAME_albedo.npy from nlos simulate"},
      {"volume", "NAME=VOLUME.npy", "a reconstruction (Nz, Ny, Nx); its front view is scored (repeatable)", true},
      {"truth-cube", "CUBE.npy", "ground-truth transients (Nx, Ny, T), e.g. NAME_impulse.npy"},
      {"cube", "NAME=CUBE", "transients to score: .npy (Nx, Ny, T) or a capture file (repeatable)", true},
      {"pixel", "X,Y", "pixel whose transient is scored (repeatable; default: the truth's brightest)", true},
      {"window", "START:LEN", "bins of the transients to score (default: all)"},
      {"brightest", "K", "also the mean |shift|, FWHM and SSIM over the K pixels whose truth holds the most counts (needs --truth-cube)"},
      {"json", "FILE", "also write the results as JSON"},
  };
  return flags;
}

std::pair<std::string, std::string> named(const std::string& flag, const std::string& v) {
  const auto eq = v.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
    throw InputError("--" + flag + " expects NAME=PATH, got '" + v + "'");
  return {v.substr(0, eq), v.substr(eq + 1)};
}

// A score of an array holding NaN or Inf would be a number that means nothing (a NaN outside
// the scored pixels would not even show), so such arrays are refused whole.
NpyArray require_finite(NpyArray a, const std::string& path) {
  for (std::size_t i = 0; i < a.values.size(); ++i)
    if (!std::isfinite(a.values[i]))
      throw InputError(path + ": non-finite value (" + (std::isnan(a.values[i]) ? "NaN" : "Inf") + ") at element " +
                       std::to_string(i));
  return a;
}

NpyArray read_finite_npy(const std::string& path) { return require_finite(read_npy(path), path); }

// (Nx, Ny, T) counts, from .npy or any capture file (whose reader checks its counts itself).
NpyArray load_cube(const std::string& path) {
  if (probe_file(path) == FileKind::Npy) {
    NpyArray a = read_finite_npy(path);
    if (a.shape.size() != 3) throw InputError(path + ": expected a cube of shape (Nx, Ny, T)");
    return a;
  }
  CaptureReadOptions opt;
  const Capture c = read_capture(path, opt);
  NpyArray a;
  a.shape = {static_cast<std::size_t>(c.cube.nx), static_cast<std::size_t>(c.cube.ny), static_cast<std::size_t>(c.cube.nt)};
  a.values.assign(c.cube.counts.begin(), c.cube.counts.end());
  return a;
}

std::vector<double> front_view(const NpyArray& v, const std::string& path) {
  if (v.shape.size() != 3) throw InputError(path + ": expected a volume of shape (Nz, Ny, Nx)");
  const std::size_t nz = v.shape[0], plane = v.shape[1] * v.shape[2];
  std::vector<double> f(plane, -INFINITY);
  for (std::size_t z = 0; z < nz; ++z)
    for (std::size_t i = 0; i < plane; ++i) f[i] = std::max(f[i], v.values[z * plane + i]);
  return f;
}

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(); }

}  // namespace

int run_metrics(const std::vector<std::string>& args) {
  Arguments a(metrics_flags(), args);
  if (a.help_requested()) {
    std::cout << "Usage: nlos metrics [--truth ALBEDO.npy --volume NAME=VOLUME.npy ...]\n"
                 "                    [--truth-cube CUBE.npy --cube NAME=CUBE ... --pixel X,Y ... --brightest K]\n"
                 "                    [--json FILE]\n\n"
                 "Image metrics of each volume's front view (maximum over depth, normalised to [0, 1]) against\n"
                 "the truth: SSIM, PSNR (dB), STD, entropy (bits). Transient metrics of each cube at each\n"
                 "pixel (traces normalised to their peak) against the truth: peak bin, shift, FWHM (bins),\n"
                 "BG_STD, SNR (dB), 1-D SSIM; with --brightest K also their means over the K brightest truth\n"
                 "pixels (one pixel's peak is at the mercy of its noise).\n\nFlags:\n"
              << Arguments::describe(metrics_flags());
    return 0;
  }
  if (!a.positional().empty()) throw InputError("metrics takes no positional arguments (see nlos metrics --help)");
  const auto volumes = a.all("volume");
  const auto cubes = a.all("cube");
  if (volumes.empty() && cubes.empty()) throw InputError("nothing to score: give --volume NAME=FILE and/or --cube NAME=FILE");
  Json report = Json::object();

  if (!volumes.empty()) {
    const auto truth_path = a.text("truth");
    std::optional<NpyArray> truth;
    if (truth_path) {
      truth = read_finite_npy(*truth_path);
      if (truth->shape.size() != 2) throw InputError(*truth_path + ": expected an image of shape (Ny, Nx)");
    }
    std::printf("%-16s %8s %9s %8s %9s\n", "volume", "SSIM", "PSNR dB", "STD", "entropy");
    Json images = Json::object();
    for (const auto& v : volumes) {
      const auto [name, path] = named("volume", v);
      const NpyArray vol = read_finite_npy(path);
      const std::vector<double> front = front_view(vol, path);
      const int ny = static_cast<int>(vol.shape[1]), nx = static_cast<int>(vol.shape[2]);
      if (truth && (truth->shape[0] != vol.shape[1] || truth->shape[1] != vol.shape[2]))
        throw InputError(path + ": front view is " + std::to_string(ny) + " x " + std::to_string(nx) +
                         ", the truth image differs in size");
      const ImageMetrics m = image_metrics(front, truth ? &truth->values : nullptr, nx, ny);
      std::printf("%-16s %8s %9s %8.4f %9.3f\n", name.c_str(), m.ssim ? std::to_string(*m.ssim).substr(0, 6).c_str() : "-",
                  m.psnr_db ? std::to_string(*m.psnr_db).substr(0, 6).c_str() : "-", m.std, m.entropy_bits);
      Json j = Json::object();
      j["path"] = path;
      j["ssim"] = optional_number(m.ssim);
      j["psnr_db"] = optional_number(m.psnr_db);
      j["std"] = m.std;
      j["entropy_bits"] = m.entropy_bits;
      images[name] = j;
    }
    report["images"] = images;
  }

  if (!cubes.empty()) {
    std::optional<NpyArray> truth;
    if (auto t = a.text("truth-cube")) truth = load_cube(*t);
    std::optional<TemporalWindow> window;
    if (auto w = a.text("window")) window = parse_window(*w);
    std::vector<std::pair<int, int>> pixels;
    for (const auto& p : a.all("pixel")) {
      const auto comma = p.find(',');
      try {
        pixels.emplace_back(std::stoi(p.substr(0, comma)), std::stoi(p.substr(comma + 1)));
      } catch (...) {
        throw InputError("--pixel expects X,Y, got '" + p + "'");
      }
    }
    const std::optional<int> brightest = a.integer("brightest");
    if (brightest && (*brightest < 1 || !truth)) throw InputError("--brightest needs K >= 1 and a --truth-cube");
    // Every cube has the truth's shape, so the brightest pixels are the same for all.
    const std::vector<std::size_t> brightest_truth_pixels =
        brightest ? brightest_pixels(truth->values, truth->shape[2], static_cast<std::size_t>(*brightest))
                  : std::vector<std::size_t>{};
    std::printf("\n%-16s %7s %6s %6s %8s %10s %8s %7s\n", "cube", "pixel", "peak", "shift", "FWHM", "BG_STD", "SNR dB", "SSIM");
    Json transients = Json::object(), means = Json::object();
    std::vector<std::string> mean_lines;
    for (const auto& c : cubes) {
      const auto [name, path] = named("cube", c);
      const NpyArray cube = load_cube(path);
      const std::size_t nx = cube.shape[0], ny = cube.shape[1], nt = cube.shape[2];
      if (truth && truth->shape != cube.shape) throw InputError(path + ": shape differs from the --truth-cube");
      std::vector<std::pair<int, int>> use = pixels;
      if (use.empty()) {  // the truth's (or the cube's) brightest pixel
        const NpyArray& ref = truth ? *truth : cube;
        std::size_t best = 0;
        double best_sum = -1;
        for (std::size_t p = 0; p < nx * ny; ++p) {
          double s = 0;
          for (std::size_t t = 0; t < nt; ++t) s += ref.values[p * nt + t];
          if (s > best_sum) { best_sum = s; best = p; }
        }
        use.emplace_back(static_cast<int>(best / ny), static_cast<int>(best % ny));
      }
      if (window && window->start + window->length > static_cast<int>(nt))
        throw InputError("--window " + *a.text("window") + " ends past the " + std::to_string(nt) + " time bins of " + path);
      const int t0 = window ? window->start : 0;
      const int len = window ? window->length : static_cast<int>(nt);
      Json list = Json::array();
      for (const auto& [x, y] : use) {
        if (x < 0 || y < 0 || x >= static_cast<int>(nx) || y >= static_cast<int>(ny))
          throw InputError("--pixel " + std::to_string(x) + "," + std::to_string(y) + " lies outside the cube");
        const std::size_t p = static_cast<std::size_t>(x) * ny + y;
        std::vector<double> trace(cube.values.begin() + p * nt + t0, cube.values.begin() + p * nt + t0 + len);
        std::vector<double> truth_trace;
        if (truth) truth_trace.assign(truth->values.begin() + p * nt + t0, truth->values.begin() + p * nt + t0 + len);
        const TransientMetrics m = transient_metrics(trace, truth ? &truth_trace : nullptr);
        char px[32];
        std::snprintf(px, sizeof px, "%d,%d", x, y);
        std::printf("%-16s %7s %6d %6s %8.2f %10.6f %8.2f %7s\n", name.c_str(), px, m.peak + t0,
                    m.shift ? std::to_string(*m.shift).c_str() : "-", m.fwhm, m.bg_std, m.snr_db,
                    m.ssim ? std::to_string(*m.ssim).substr(0, 6).c_str() : "-");
        Json j = Json::object();
        j["pixel"] = Json(Json::Array{x, y});
        j["peak_bin"] = m.peak + t0;
        j["shift_bins"] = m.shift ? Json(*m.shift) : Json();
        j["fwhm_bins"] = m.fwhm;
        j["bg_std"] = m.bg_std;
        j["snr_db"] = m.snr_db;
        j["ssim"] = optional_number(m.ssim);
        list.push_back(j);
      }
      transients[name] = list;
      if (brightest) {
        const TransientSummary m = summarise_transients(cube.values, truth->values, nt, brightest_truth_pixels, t0, len);
        char line[160];
        std::snprintf(line, sizeof line, "%-16s %7zu %10.2f %8.2f %11.2f %7.4f", name.c_str(), m.pixels, m.mean_abs_shift, m.mean_fwhm,
                      m.mean_abs_fwhm_error, m.mean_ssim);
        mean_lines.push_back(line);
        Json j = Json::object();
        j["pixels"] = static_cast<long>(m.pixels);
        j["mean_abs_shift_bins"] = m.mean_abs_shift;
        j["mean_fwhm_bins"] = m.mean_fwhm;
        j["mean_abs_fwhm_error_bins"] = m.mean_abs_fwhm_error;
        j["mean_ssim"] = m.mean_ssim;
        means[name] = j;
      }
    }
    report["transients"] = transients;
    if (brightest) {
      std::printf("\nmean over the %d brightest truth pixels:\n%-16s %7s %10s %8s %11s %7s\n", *brightest, "cube", "pixels", "|shift|", "FWHM",
                  "|FWHM err|", "SSIM");
      for (const std::string& l : mean_lines) std::printf("%s\n", l.c_str());
      report["brightest_mean"] = means;
    }
  }

  if (auto json_path = a.text("json")) {
    const std::filesystem::path p(*json_path);
    OutputFolder out(p.parent_path().empty() ? "." : p.parent_path().string());
    write_json_file(out.stage(p.filename().string()), report);
    out.commit();
  }
  return 0;
}

}  // namespace nlos::cli
