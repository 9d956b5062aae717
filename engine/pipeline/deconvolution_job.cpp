#include "pipeline/deconvolution_job.hpp"

#include <algorithm>
#include <cstdio>

#include "core/errors.hpp"
#include "deconv/convolution_model.hpp"
#include "io/atomic_output.hpp"
#include "io/npy.hpp"
#include "pipeline/pixel_status.hpp"
#include "render/plot.hpp"

namespace nlos {
namespace {

std::vector<std::pair<int, int>> default_pixels(const TransientCube& cube, const RestorationResult& r) {
  std::vector<std::pair<double, std::size_t>> strength;
  for (std::size_t p = 0; p < cube.pixel_count(); ++p) {
    if (r.pixels[p].state == PixelState::Empty) continue;
    double c = 0;
    for (const TemporalWindow& w : r.windows)
      for (int t = w.start; t < w.start + w.length; ++t) c += cube.counts[p * cube.nt + t];
    strength.emplace_back(c, p);
  }
  std::sort(strength.rbegin(), strength.rend());
  std::vector<std::pair<int, int>> out;
  for (double q : {0.0, 0.25, 0.5, 0.75}) {
    if (strength.empty()) break;
    const std::size_t p = strength[static_cast<std::size_t>(q * (strength.size() - 1))].second;
    const std::pair<int, int> xy{static_cast<int>(p / cube.ny), static_cast<int>(p % cube.ny)};
    if (std::find(out.begin(), out.end(), xy) == out.end()) out.push_back(xy);
  }
  return out;
}

}  // namespace

DeconvolutionJobResult run_deconvolution_job(const ReconstructionJob& job, std::vector<std::pair<int, int>> pixels,
                                             const ProgressFn& progress) {
  if (job.out_dir.empty()) throw InputError("--out DIR is required");
  if (job.deconv.settings.method == DeconvMethod::None) throw InputError("nlos deconv needs --deconv sbl, rl or tikhonov");
  OutputFolder out(job.out_dir);
  StageTimes times;
  DeconvolutionJobResult result;
  const PreparedCapture prepared = read_and_preprocess(job, progress, &times);
  const TransientCube& cube = prepared.cube;
  for (const auto& [x, y] : pixels)
    if (x < 0 || y < 0 || x >= cube.nx || y >= cube.ny)
      throw InputError("--pixels " + std::to_string(x) + "," + std::to_string(y) + " lies outside the " +
                       std::to_string(cube.nx) + " x " + std::to_string(cube.ny) + " scan grid");
  CpuBackend cpu;
  ReconstructionBackend& backend = job.backend ? *job.backend : cpu;
  result.outcome = run_restoration(cube, prepared.report.trimmed_bins, job.deconv, progress, backend, &times);
  const RestorationResult& r = result.outcome.result;
  if (pixels.empty()) pixels = default_pixels(cube, r);
  result.plotted_pixels = pixels;

  if (progress) progress("writing outputs to " + job.out_dir);
  {
    ScopedStage stage(&times, "write");
    write_npy_f32(out.stage("restored.npy"),
                  {static_cast<std::size_t>(cube.nx), static_cast<std::size_t>(cube.ny), static_cast<std::size_t>(cube.nt)},
                  r.cube.counts.data());
    std::vector<PlotPanel> panels;
    for (const auto& [x, y] : pixels) {
      PlotPanel panel;
      const std::size_t p = static_cast<std::size_t>(x) * cube.ny + y;
      const PixelRestoration& st = r.pixels[p];
      char fit_text[48] = "";
      if (st.fit_bins > 0) std::snprintf(fit_text, sizeof fit_text, " CHI2 %.2f", st.fit_reduced_chi2);
      panel.title = "PIXEL " + std::to_string(x) + "," + std::to_string(y) +
                    (st.state == PixelState::Empty ? " EMPTY" : "") + fit_text;
      const TemporalWindow span = r.span();
      panel.x0 = span.start;
      // The restored transient convolved back with the IRF, plus the background: what the
      // restoration says the detector should have counted, laid over what it counted (the fit
      // the title's reduced chi-square scores, deconv/restoration_fit.hpp), on the counts' scale.
      const bool restored_here = st.state != PixelState::Empty;
      std::vector<float> counted_as(cube.nt);
      if (restored_here)
        convolve_with_kernel(result.outcome.irf.h, result.outcome.irf.origin, r.cube.counts.data() + p * cube.nt,
                             cube.nt, counted_as.data());
      PlotSeries raw{{}, {120, 120, 120}, "RAW"}, restored{{}, {210, 30, 30}, "RESTORED"},
          fit{{}, {40, 110, 220}, "FIT", 0};
      for (int t = span.start; t < span.start + span.length; ++t) {
        raw.values.push_back(cube.counts[p * cube.nt + t]);
        restored.values.push_back(r.cube.counts[p * cube.nt + t]);
        if (restored_here) fit.values.push_back(counted_as[t] + st.background);
      }
      panel.series = {raw, restored};
      if (restored_here) panel.series.push_back(fit);
      panels.push_back(panel);
    }
    write_png(out.stage("transients.png"), plot_panels(panels));
    stage_pixel_status(out, PixelStatusGrid{cube.nx, cube.ny, r.pixels});
  }
  Json& rep = result.report;
  rep = Json::object();
  rep["input"] = input_report(prepared);
  Json params = Json::object();
  params["binning_factor"] = prepared.report.binning_factor;
  params["trim_native_bins"] = prepared.settings.trim_native_bins;
  params["trimmed_bins_after_binning"] = prepared.report.trimmed_bins;
  params["output_bin_width_ps"] = cube.bin_width_s * 1e12;
  rep["parameters"] = params;
  rep["deconvolution"] = restoration_report(result.outcome, job.deconv);
  rep["pixel_status"] = pixel_status_report();
  rep["backend"] = backend.report();
  Json plotted = Json::array();
  for (const auto& [x, y] : pixels) plotted.push_back(Json(Json::Array{x, y}));
  rep["plotted_pixels"] = plotted;
  rep["stage_seconds"] = stage_times_report(times);
  write_json_file(out.stage("report.json"), rep);
  result.files = out.commit();
  return result;
}

}  // namespace nlos
