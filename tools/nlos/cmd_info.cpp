// nlos info: what a capture or an instrument-response file holds.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "arguments.hpp"
#include "commands.hpp"
#include "core/constants.hpp"
#include "core/errors.hpp"
#include "deconv/irf_model.hpp"
#include "deconv/sbl.hpp"
#include "io/capture_reader.hpp"
#include "io/file_probe.hpp"
#include "io/irf_reader.hpp"
#include "io/mat_file.hpp"
#include "io/npy.hpp"
#include "pipeline/reconstruction.hpp"
#include "preprocess/echo_window.hpp"

namespace nlos::cli {
namespace {

const std::vector<FlagSpec>& info_flags() {
  static const std::vector<FlagSpec> flags = {
      {"format", "NAME", "auto (default), stanford, fk, zaragoza or npy"},
      {"bin-ps", "PS", "native time-bin width in picoseconds"},
      {"wall-width", "M", "wall half-width in metres"},
      {"tof", "FILE", "f-k layout: tof.mat with `tofgrid`"},
      {"trim-bins", "N", "bins treated as direct return when locating echoes (stanford default 600)"},
  };
  return flags;
}

bool looks_like_irf(const std::string& path) {
  switch (probe_file(path)) {
    case FileKind::Text: return true;
    case FileKind::Npy: {
      const NpyArray a = read_npy(path);
      std::size_t non_singleton = 0;
      for (auto d : a.shape) non_singleton += d != 1;
      return non_singleton <= 1;
    }
    case FileKind::Mat5:
    case FileKind::Mat73: {
      MatFile mat(path);
      return !mat.has("rect_data") && !mat.has("meas") &&
             (mat.has("counts_1") || mat.has("counts") || mat.has("irf"));
    }
    default: return false;
  }
}

std::string si_counts(double c) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(c >= 1e6 ? 2 : 0);
  if (c >= 1e6) s << c / 1e6 << " M";
  else s << c;
  return s.str();
}

// Whether SBL's narrow-peak rule (SblSettings::narrow_peak_rise_ps, at its default) takes an
// IRF of this shape, and what it then restores with, so a user can see it before a run.
void describe_narrow_peak_rule(const IrfShape& shape) {
  const SblSettings defaults;
  const bool applies = irf_has_narrow_peak_and_long_tail(defaults, shape);
  const double fall_to_rise = shape.rise_s > 0 ? shape.fall_s / shape.rise_s : 0;
  // What SBL restores with, from the settings the restoration itself derives (at 16 ps bins,
  // where the coupling range and the beam count the picoseconds they are given in).
  const SblSettings applied = sbl_settings_for_irf(defaults, shape, kSblReferenceBinSeconds);
  const auto ps = [](double bins) { return std::to_string(std::lround(bins * kSblReferenceBinSeconds * 1e12)) + " ps"; };
  const std::string beam = applied.restoring_beam_bins > 0 ? "the " + ps(applied.restoring_beam_bins) + " restoring beam" : "no restoring beam";
  std::cout << std::setw(14) << "sbl" << "narrow-peak rule " << (applies ? "applies" : "does not apply") << std::setprecision(1)
            << " (rises in " << shape.rise_s * 1e12 << " ps, " << (shape.rise_s <= defaults.narrow_peak_rise_ps * 1e-12 ? "within " : "over ")
            << std::setprecision(0) << defaults.narrow_peak_rise_ps << " ps; falls " << std::setprecision(2) << fall_to_rise << " times as slowly, "
            << (fall_to_rise >= kSblLongTailFallToRise ? "at least " : "under ") << kSblLongTailFallToRise << "): "
            << "prior coupled over +-" << ps(applied.coupling_range) << ", " << beam
            << " (nlos deconv --sbl-narrow-peak-rise)\n";
}

// A measured IRF file or a synthetic one (gauss:/emg:, as --irf takes them), with its shape:
// the FWHM and how it splits about the peak (deconv/irf_model.hpp: IrfShape).
void describe_irf(const std::string& spec) {
  const Irf irf = load_irf(spec);
  const std::size_t peak = irf.peak_index();
  std::cout << std::left << std::setw(14) << (is_synthetic_irf_spec(spec) ? "irf" : "file") << spec << "\n"
            << std::setw(14) << "kind" << (is_synthetic_irf_spec(spec) ? "synthetic " : "") << "instrument response (IRF)\n"
            << std::setw(14) << "samples" << irf.counts.size() << "\n";
  if (irf.has_times()) {
    const double step = (irf.time_s.back() - irf.time_s.front()) / (irf.time_s.size() - 1);
    const IrfShape shape = irf_shape(irf, step);
    std::cout << std::fixed << std::setprecision(3) << std::setw(14) << "time step" << step * 1e12 << " ps (mean)\n"
              << std::setw(14) << "span" << irf.time_s.front() * 1e12 << " to " << irf.time_s.back() * 1e12 << " ps\n"
              << std::setw(14) << "peak" << "sample " << peak << " at t = " << irf.time_s[peak] * 1e12 << " ps\n"
              << std::setw(14) << "FWHM" << shape.fwhm_s * 1e12 << " ps (background removed)\n"
              << std::setw(14) << "rise" << shape.rise_s * 1e12 << " ps from half maximum to the peak\n"
              << std::setw(14) << "fall" << shape.fall_s * 1e12 << " ps from the peak to half maximum\n";
    describe_narrow_peak_rule(shape);
  } else {
    const IrfShape shape = irf_shape(irf, 1.0);  // in samples
    std::cout << std::fixed << std::setprecision(2) << std::setw(14) << "time step" << "the capture's bin width\n"
              << std::setw(14) << "peak" << "sample " << peak << "\n"
              << std::setw(14) << "FWHM" << shape.fwhm_s << " samples (background removed)\n"
              << std::setw(14) << "rise" << shape.rise_s << " samples from half maximum to the peak\n"
              << std::setw(14) << "fall" << shape.fall_s << " samples from the peak to half maximum\n";
  }
}

void describe_capture(const std::string& path, const Arguments& a) {
  CaptureReadOptions opt;
  if (auto f = a.text("format")) opt.format = parse_capture_format(*f);
  if (auto b = a.number("bin-ps")) opt.bin_width_ps = *b;
  if (auto w = a.number("wall-width")) opt.wall_half_width_m = *w;
  opt.tof_path = a.text("tof").value_or("");
  const Capture cap = read_capture(path, opt);
  const TransientCube& c = cap.cube;
  const double bin_ps = c.bin_width_s * 1e12;
  const double depth_per_bin = kSpeedOfLight * c.bin_width_s / 2;
  std::size_t empty = 0;
  for (std::size_t p = 0; p < c.pixel_count(); ++p) {
    const float* tr = c.counts.data() + p * c.nt;
    empty += std::all_of(tr, tr + c.nt, [](float v) { return v == 0.0f; });
  }
  std::cout << std::left << std::fixed << std::setprecision(3);
  std::cout << std::setw(14) << "file" << path << "\n"
            << std::setw(14) << "format" << capture_format_name(cap.format) << " (" << file_kind_name(probe_file(path)) << ")\n"
            << std::setw(14) << "shape" << c.nx << " x " << c.ny << " x " << c.nt << " (x, y, time)\n"
            << std::setw(14) << "bin width" << bin_ps << " ps (" << depth_per_bin * 1000 << " mm of depth a bin; histogram spans "
            << c.nt * depth_per_bin << " m of depth)\n"
            << std::setw(14) << "wall" << "half-width " << c.wall_half_width_m << " m (" << 2 * c.wall_half_width_m << " m x "
            << 2 * c.wall_half_width_m << " m scan)\n"
            << std::setw(14) << "total counts" << si_counts(c.total_counts()) << "\n"
            << std::setw(14) << "empty pixels" << empty << " of " << c.pixel_count() << "\n";
  if (!cap.tof_grid_ps.empty()) {
    const auto [lo, hi] = std::minmax_element(cap.tof_grid_ps.begin(), cap.tof_grid_ps.end());
    std::cout << std::setw(14) << "tofgrid" << *lo << " to " << *hi << " ps\n";
  }
  for (const auto& n : cap.notes) std::cout << std::setw(14) << "note" << n << "\n";

  const std::vector<double> profile = c.temporal_profile();
  const std::size_t direct = std::max_element(profile.begin(), profile.end()) - profile.begin();
  std::cout << std::setw(14) << "brightest bin" << direct << " (all pixels summed; " << direct * depth_per_bin << " m)\n";
  ReconstructionJob defaults;
  if (auto t = a.integer("trim-bins")) defaults.trim_native_bins = *t;
  const int trim = std::clamp(resolve_preprocess(defaults, cap).trim_native_bins, 0, c.nt - 1);
  double echo_total = 0;
  for (int t = trim; t < c.nt; ++t) echo_total += profile[t];
  const EchoWindow w = find_echo_window(profile, trim);
  if (!(echo_total > 0) || !w.found) {
    std::cout << std::setw(14) << "echoes" << "none above background after bin " << trim << "\n";
    return;
  }
  std::cout << std::setw(14) << "echoes" << si_counts(echo_total) << " counts after bin " << trim << "; strongest bin "
            << w.strongest << " (" << w.strongest * depth_per_bin << " m); above background in bins " << w.begin << "-"
            << w.end - 1 << " (" << w.begin * depth_per_bin << "-" << (w.end - 1) * depth_per_bin << " m)\n"
            << std::setw(14) << "background" << std::setprecision(1) << w.background / c.pixel_count()
            << " counts a bin a pixel (median after bin " << trim << ")\n";
}

}  // namespace

const char* const kInfoUsage =
    "Usage: nlos info FILE|gauss:FWHM_PS|emg:FWHM_PS,TAIL_PS [flags]\n"
    "\n"
    "Describes a capture (format, shape, bin width, wall, counts, empty pixels and where the\n"
    "echoes are) or an instrument response: a file (.mat t_1/counts_1, two-column CSV, 1-D\n"
    ".npy) or a synthetic one as --irf takes it, with its FWHM and how that splits about the\n"
    "peak (the rise from half maximum to the peak, the fall after it) and whether SBL's\n"
    "narrow-peak rule takes it.\n"
    "\n"
    "Flags:\n";

int run_info(const std::vector<std::string>& args) {
  Arguments a(info_flags(), args);
  if (a.help_requested()) {
    std::cout << kInfoUsage << Arguments::describe(info_flags());
    return 0;
  }
  if (a.positional().size() != 1) throw InputError("info takes exactly one FILE (see nlos info --help)");
  const std::string& path = a.positional()[0];
  if (is_synthetic_irf_spec(path) || (!a.text("format") && looks_like_irf(path))) describe_irf(path);
  else describe_capture(path, a);
  return 0;
}

}  // namespace nlos::cli
