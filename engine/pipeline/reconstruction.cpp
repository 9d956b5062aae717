#include "pipeline/reconstruction.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/npy.hpp"
#include "io/png_writer.hpp"
#include "preprocess/echo_window.hpp"

namespace nlos {
namespace {

constexpr int kStanfordBinningLog2 = 2;  // 4 ps -> 16 ps
constexpr int kStanfordTrimBins = 600;   // direct return, native bins
constexpr int kFkKeepBins = 512;         // the reference's crop after the tof shift

Json cube_facts(const TransientCube& c) {
  Json j = Json::object();
  j["nx"] = c.nx;
  j["ny"] = c.ny;
  j["nt"] = c.nt;
  j["bin_width_ps"] = c.bin_width_s * 1e12;
  j["wall_half_width_m"] = c.wall_half_width_m;
  j["total_counts"] = c.total_counts();
  return j;
}

Json volume_geometry(const Volume& v) {
  Json j = Json::object();
  j["shape_zyx"] = Json(Json::Array{v.nz, v.ny, v.nx});
  j["voxel_m_zyx"] = Json(Json::Array{v.voxel_z_m, v.voxel_y_m, v.voxel_x_m});
  j["z0_m"] = v.z0_m;
  return j;
}

Json volume_facts(const Volume& v) {
  const VolumeStats s = compute_stats(v);
  Json j = volume_geometry(v);
  j["min"] = s.min;
  j["max"] = s.max;
  j["mean"] = s.mean;
  j["nonzero_fraction"] = s.nonzero_fraction;
  Json peak = Json::object();
  peak["index_zyx"] = Json(Json::Array{s.argmax_z, s.argmax_y, s.argmax_x});
  peak["depth_m"] = v.depth_of_slice(s.argmax_z);
  j["peak"] = peak;
  return j;
}

// The volume stayed on the device: what the projections tell of it.
Json projected_volume_facts(const Volume& v, const VolumeProjections& p) {
  Json j = volume_geometry(v);
  j["voxels"] = "not downloaded (pictures only); facts over the picture depth range";
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.front.values.size(); ++i)
    if (p.front.values[i] > p.front.values[best]) best = i;
  const int fx = static_cast<int>(best % v.nx), y = static_cast<int>(best / v.nx);
  j["max"] = p.front.values.empty() ? 0.0 : p.front.values[best];
  Json peak = Json::object();
  peak["index_zyx"] = Json(Json::Array{p.peak_slice[best], y, v.nx - 1 - fx});
  peak["depth_m"] = v.depth_of_slice(p.peak_slice[best]);
  j["peak"] = peak;
  return j;
}

// Renumbers projections from the full volume's slices into those of a crop starting at `first`.
void shift_slices(VolumeProjections& p, int first) {
  p.slices.first -= first;
  p.slices.last -= first;
  for (int& z : p.peak_slice) z -= first;
}

}  // namespace

Json stage_times_report(const StageTimes& t) {
  Json j = Json::object();
  for (const auto& [name, s] : t.entries) j[name] = s;
  j["total"] = t.total();
  return j;
}

Method parse_method(const std::string& name) {
  if (name == "lct") return Method::Lct;
  if (name == "fk") return Method::Fk;
  throw InputError("unknown --method '" + name + "' (expected lct or fk)");
}

const char* method_name(Method m) { return m == Method::Lct ? "lct" : "fk"; }

PreprocessSettings resolve_preprocess(const ReconstructionJob& job, const Capture& capture) {
  PreprocessSettings s;
  const bool reference = capture.stanford_native;
  s.binning_log2 = job.binning_log2.value_or(reference ? kStanfordBinningLog2 : 0);
  s.trim_native_bins = job.trim_native_bins.value_or(reference ? kStanfordTrimBins : 0);
  if (job.keep_bins) s.keep_bins = job.keep_bins;
  else if (capture.format == CaptureFormat::FkDataset) s.keep_bins = kFkKeepBins;
  return s;
}

PreparedCapture read_and_preprocess(const ReconstructionJob& job, const ProgressFn& progress, StageTimes* times) {
  auto say = [&](const std::string& s) { if (progress) progress(s); };
  PreparedCapture p;
  say("reading " + job.input);
  {
    ScopedStage stage(times, "read");
    p.capture = read_capture(job.input, job.read);
  }
  p.settings = resolve_preprocess(job, p.capture);
  say("preprocessing (binning x" + std::to_string(1 << p.settings.binning_log2) + ", zeroing " +
      std::to_string(p.settings.trim_native_bins) + " native bins)");
  {
    ScopedStage stage(times, "preprocess");
    p.cube = preprocess(p.capture.cube, p.capture.tof_grid_ps, p.settings, &p.report);
  }
  return p;
}

Json input_report(const PreparedCapture& p) {
  Json input = Json::object();
  input["path"] = p.capture.path;
  input["format"] = capture_format_name(p.capture.format);
  input["cube"] = cube_facts(p.capture.cube);
  input["tof_grid"] = !p.capture.tof_grid_ps.empty();
  Json notes = Json::array();
  for (const auto& n : p.capture.notes) notes.push_back(n);
  input["notes"] = notes;
  return input;
}

const char* wiener_gcv_scored_on(bool restored) {
  return restored ? "the restored cube convolved with the IRF" : "the cube reconstructed";
}

std::string wiener_choice_summary(const WienerGcv& gcv, bool restored) {
  std::ostringstream s;
  s << "LCT Wiener constant chosen by GCV";
  if (restored) s << " on " << wiener_gcv_scored_on(true);
  s << ": snr " << gcv.chosen_snr() << " (candidates " << gcv.snr.front() << " .. " << gcv.snr.back() << ")";
  if (gcv.raised_to_floor())
    s << "; GCV's best, " << gcv.snr[gcv.best] << ", raised to the reference's constant (give --snr auto for GCV's own)";
  else if (gcv.floor_snr > 0)
    s << ", at least the reference's " << gcv.floor_snr;
  if (gcv.at_edge()) s << "; at the candidates' edge, the best constant may lie beyond: give --snr";
  return s.str();
}

Json wiener_gcv_report(const WienerGcv& gcv, bool restored) {
  Json j = Json::object();
  j["chosen"] = gcv.chosen_snr();
  j["scored_on"] = wiener_gcv_scored_on(restored);
  j["at_edge"] = gcv.at_edge();
  j["best_candidate"] = gcv.snr[gcv.best];
  j["floor"] = gcv.floor_snr > 0 ? Json(gcv.floor_snr) : Json();
  j["raised_to_floor"] = gcv.raised_to_floor();
  Json candidates = Json::array(), scores = Json::array();
  for (double c : gcv.snr) candidates.push_back(c);
  for (double v : gcv.score) scores.push_back(v / gcv.score[gcv.best]);
  j["candidates"] = candidates;
  j["score_over_best"] = scores;
  return j;
}

bool snr_by_gcv_at_least_reference(const ReconstructionJob& job) {
  return job.deconv.settings.method != DeconvMethod::None && !job.snr && !job.snr_reference && !job.snr_by_gcv &&
         job.method == Method::Lct && !job.backprojection;
}

LctSettings resolve_lct(const ReconstructionJob& job) {
  if (job.snr_reference && (job.snr || job.snr_by_gcv)) throw InputError("--snr takes one of a constant, auto and reference");
  LctSettings s;
  s.falloff = job.falloff.value_or(job.diffuse ? Falloff::Diffuse : Falloff::Retroreflective);
  s.snr = job.snr.value_or(job.diffuse ? 0.08 : 0.8);
  s.backprojection = job.backprojection;
  s.snr_by_gcv = job.snr_by_gcv;
  if (snr_by_gcv_at_least_reference(job)) {
    s.snr_by_gcv = true;
    s.snr_floor = s.snr;
  }
  if (job.snr_by_gcv && job.snr) throw InputError("--snr takes a constant or auto, not both");
  if (job.snr_by_gcv && job.method != Method::Lct) throw InputError("--snr auto chooses LCT's Wiener constant: not with --method fk");
  if (job.snr_by_gcv && job.backprojection) throw InputError("--snr auto chooses a Wiener constant: not with --backprojection");
  return s;
}

// The slices volume.npy keeps: all, or those inside --zmin/--zmax.
SliceRange kept_slices(const ReconstructionJob& job, const Volume& full) {
  if (!job.zmin_m && !job.zmax_m) return {0, full.nz - 1};
  return slices_in_depth_range(full, job.zmin_m.value_or(0.0), job.zmax_m.value_or(full.depth_of_slice(full.nz - 1)));
}

// The depths the pictures show (see ReconstructionJob::display_echo_window) and why.
DepthRange picture_depth_range(const ReconstructionJob& job, const PreparedCapture& prepared, const Volume& full,
                               SliceRange kept, std::string* why) {
  DepthRange shown{full.depth_of_slice(kept.first), full.depth_of_slice(kept.last)};
  *why = job.zmin_m || job.zmax_m ? "zmin/zmax" : "full volume";
  if (!job.display_echo_window || job.zmin_m || job.zmax_m) return shown;
  const EchoWindow w = find_echo_window(prepared.cube.temporal_profile(), prepared.report.trimmed_bins);
  if (!w.found) return shown;
  constexpr double kMarginM = 0.05;
  shown.zmin_m = std::max(shown.zmin_m, w.begin * full.voxel_z_m - kMarginM);
  shown.zmax_m = std::min(shown.zmax_m, (w.end - 1) * full.voxel_z_m + kMarginM);
  *why = "echo window";
  return shown;
}

ReconstructionOutputs reconstruct_outputs(const ReconstructionJob& job, const ProgressFn& progress, Json* report,
                                          StageTimes* times, DepthRange* display, PixelStatusGrid* pixel_status) {
  if (!job.write_volume && !job.write_pictures) throw InputError("--outputs: ask for the volume, the pictures or both");
  auto say = [&](const std::string& s) { if (progress) progress(s); };
  PreparedCapture prepared = read_and_preprocess(job, progress, times);
  const PreprocessSettings& pre = prepared.settings;
  const PreprocessReport& pre_report = prepared.report;
  TransientCube& cube = prepared.cube;
  const ConfocalGeometry geometry = ConfocalGeometry::of(cube, job.method == Method::Lct ? "LCT" : "f-k");
  CpuBackend cpu;
  ReconstructionBackend& backend = job.backend ? *job.backend : cpu;
  backend.check_fits(geometry, job.method == Method::Lct);

  // The crop and the picture depth range are known before the reconstruction (from the
  // geometry and the cube), so a device backend can project just those slices.
  const Volume full = volume_layout(geometry);
  const SliceRange kept = kept_slices(job, full);
  std::string shown_why;
  const DepthRange shown = picture_depth_range(job, prepared, full, kept, &shown_why);
  if (display) *display = shown;
  OutputRequest wanted;
  wanted.volume = job.write_volume;
  if (job.write_pictures) wanted.projections = slices_in_depth_range(full, shown.zmin_m, shown.zmax_m);

  const LctSettings lct_settings = resolve_lct(job);
  // Volume EM fits with the light-cone model of the reconstruction that follows it.
  DeconvolutionOptions deconv = job.deconv;
  deconv.settings.volume_em.falloff = lct_settings.falloff;
  std::optional<RestorationOutcome> restoration;
  RestorationRequest request;
  if (deconv.settings.method != DeconvMethod::None) {
    restoration.emplace();
    restoration->irf = prepare_deconvolution_irf(cube, deconv, progress);
    request = make_restoration_request(pre_report.trimmed_bins, restoration->irf, deconv, progress);
  }

  const std::string grid = std::to_string(geometry.n) + "x" + std::to_string(geometry.n) + "x" + std::to_string(geometry.nt);
  const std::string chain = (restoration ? std::string(deconv_method_name(job.deconv.settings.method)) + " + " : "") +
                            (job.method == Method::Lct ? "LCT" : "f-k");
  say(chain + " on " + backend.name() + ": " + grid);
  ReconstructionOutputs out =
      backend.reconstruct(cube, restoration ? &request : nullptr, restoration ? &restoration->result : nullptr,
                          job.method == Method::Lct, lct_settings, wanted, times);
  if (restoration) say(std::string(deconv_method_name(job.deconv.settings.method)) + ": " + restoration_summary(restoration->result));
  if (out.wiener_gcv) say(wiener_choice_summary(*out.wiener_gcv, restoration.has_value()));
  if (restoration && pixel_status) *pixel_status = PixelStatusGrid{cube.nx, cube.ny, restoration->result.pixels};
  if (kept.count() != full.nz) {
    out.volume = crop_slices(out.volume, kept);
    if (out.projections) shift_slices(*out.projections, kept.first);
  }
  const Volume& volume = out.volume;

  if (report) {
    Json& r = *report;
    r = Json::object();
    r["input"] = input_report(prepared);
    Json params = Json::object();
    params["method"] = method_name(job.method);
    params["binning_factor"] = pre_report.binning_factor;
    params["trim_native_bins"] = pre.trim_native_bins;
    params["trimmed_bins_after_binning"] = pre_report.trimmed_bins;
    params["keep_native_bins"] = pre.keep_bins ? Json(*pre.keep_bins) : Json();
    if (pre_report.tof_applied) {
      params["tof_shift_bins_min"] = pre_report.tof_shift_min_bins;
      params["tof_shift_bins_max"] = pre_report.tof_shift_max_bins;
    }
    if (job.method == Method::Lct) {
      params["snr"] = out.wiener_gcv ? out.wiener_gcv->chosen_snr() : lct_settings.snr;
      // "gcv": --snr auto; "gcv_at_least_reference": the default behind a restoration;
      // "flag": a constant given; "reference": --snr reference; "default": the reference's
      // constant, the default for a capture.
      params["snr_chosen_by"] = out.wiener_gcv ? (job.snr_by_gcv ? "gcv" : "gcv_at_least_reference")
                                : job.snr           ? "flag"
                                : job.snr_reference ? "reference"
                                                    : "default";
      if (out.wiener_gcv) params["snr_gcv"] = wiener_gcv_report(*out.wiener_gcv, restoration.has_value());
      params["weighting"] = lct_settings.falloff == Falloff::Diffuse ? "t4" : "t2";
      params["backprojection"] = lct_settings.backprojection;
    } else {
      params["weighting"] = "sqrt(t2)";
    }
    params["zmin_m"] = job.zmin_m ? Json(*job.zmin_m) : Json();
    params["zmax_m"] = job.zmax_m ? Json(*job.zmax_m) : Json();
    params["gamma"] = job.render.gamma;
    params["colormap"] = colormap_name(job.render.colormap);
    params["depth_mask_fraction"] = job.render.depth_mask_fraction;
    Json pictures = Json::object();
    pictures["zmin_m"] = shown.zmin_m;
    pictures["zmax_m"] = shown.zmax_m;
    pictures["chosen_by"] = shown_why;
    params["picture_depth_range"] = pictures;
    Json outputs = Json::array();
    if (job.write_volume) outputs.push_back("volume");
    if (job.write_pictures) outputs.push_back("pictures");
    params["outputs"] = outputs;
    r["parameters"] = params;
    r["deconvolution"] = restoration ? restoration_report(*restoration, deconv) : Json("none");
    if (restoration) r["pixel_status"] = pixel_status_report();
    Json recon = cube_facts(cube);
    recon["range_m"] = geometry.range_m();
    recon["counts_after_preprocessing"] = pre_report.counts_after;
    r["reconstruction_grid"] = recon;
    r["backend"] = backend.report();
    r["volume"] = job.write_volume ? volume_facts(volume) : projected_volume_facts(volume, *out.projections);
  }
  return out;
}

Volume reconstruct_volume(const ReconstructionJob& job, const ProgressFn& progress, Json* report, StageTimes* times,
                          DepthRange* display) {
  ReconstructionJob volume_only = job;
  volume_only.write_volume = true;
  volume_only.write_pictures = false;
  return reconstruct_outputs(volume_only, progress, report, times, display).volume;
}

ReconstructionResult run_reconstruction(const ReconstructionJob& job, const ProgressFn& progress) {
  if (job.out_dir.empty()) throw InputError("--out DIR is required");
  OutputFolder out(job.out_dir);  // fails early, before any work, if the folder is unusable
  ReconstructionResult result;
  StageTimes times;
  DepthRange shown;
  ReconstructionOutputs outputs = reconstruct_outputs(job, progress, &result.report, &times, &shown, &result.pixel_status);
  result.volume = std::move(outputs.volume);
  result.projections = std::move(outputs.projections);
  result.display_zmin_m = shown.zmin_m;
  result.display_zmax_m = shown.zmax_m;
  if (progress) progress("writing outputs to " + job.out_dir);
  {
    ScopedStage stage(&times, "write");
    const Volume& v = result.volume;
    if (job.write_volume)
      write_npy_f32(out.stage("volume.npy"),
                    {static_cast<std::size_t>(v.nz), static_cast<std::size_t>(v.ny), static_cast<std::size_t>(v.nx)},
                    v.data.data());
    if (result.projections) {
      const VolumeProjections& p = *result.projections;
      write_png(out.stage("front.png"), render_intensity(p.front, job.render));
      const Image2d top = to_physical_aspect(p.top, DepthAxis::Rows, v.voxel_z_m, v.voxel_x_m);
      const Image2d side = to_physical_aspect(p.side, DepthAxis::Columns, v.voxel_z_m, v.voxel_y_m);
      write_png(out.stage("top.png"), render_intensity(top, job.render));
      write_png(out.stage("side.png"), render_intensity(side, job.render));
      write_png(out.stage("depth.png"), render_depth(depth_of_maximum(p, v, job.render.depth_mask_fraction), job.render));
    }
    if (!result.pixel_status.pixels.empty()) stage_pixel_status(out, result.pixel_status);
  }
  result.report["stage_seconds"] = stage_times_report(times);
  write_json_file(out.stage("report.json"), result.report);
  result.files = out.commit();
  return result;
}

}  // namespace nlos
