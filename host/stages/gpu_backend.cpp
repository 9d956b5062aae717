#include "stages/gpu_backend.hpp"

#include <chrono>

#include "buffer.hpp"
#include "split_buffer.hpp"
#include "commands.hpp"
#include "core/errors.hpp"
#include "deconv/restoration_fit.hpp"
#include "recon/padded_volume.hpp"
#include "stages/gpu_fk.hpp"
#include "stages/gpu_irf_convolution.hpp"
#include "stages/gpu_lct.hpp"
#include "stages/gpu_projections.hpp"
#include "stages/gpu_restoration.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {
namespace {

constexpr int kMaxMarks = 32;

bool same_settings(const LctSettings& a, const LctSettings& b) {
  return a.snr == b.snr && a.falloff == b.falloff && a.backprojection == b.backprojection &&
         a.snr_by_gcv == b.snr_by_gcv && a.snr_floor == b.snr_floor;
}


// Uploads the cube, records `stage` between upload and the projections, submits once,
// downloads what was asked for.
template <typename RecordStage>
ReconstructionOutputs run_on_device(VulkanContext& ctx, const TransientCube& cube, const ConfocalGeometry& g,
                                    const OutputRequest& outputs, GpuProjections& projections, StageTimes* times,
                                    std::vector<std::pair<std::string, double>>& device_times, RecordStage&& stage) {
  const std::size_t voxels = static_cast<std::size_t>(g.n) * g.n * g.nt;
  DeviceBuffer cube_buffer(ctx, cube.counts.size() * sizeof(float), "the capture cube");
  DeviceBuffer volume_buffer(ctx, voxels * sizeof(float), "the volume");
  {
    ScopedStage s(times, "gpu.upload");
    cube_buffer.upload(cube.counts.data(), cube.counts.size() * sizeof(float));
  }
  {
    ScopedStage s(times, "gpu.submit_wait");
    CommandRecorder rec(ctx, kMaxMarks);
    stage(rec, cube_buffer, volume_buffer);
    if (outputs.projections) projections.record(rec, volume_buffer, g.nt, g.n, g.n, *outputs.projections);
    rec.submit_and_wait();
    device_times = rec.stage_times();
  }
  ReconstructionOutputs out;
  ScopedStage s(times, "gpu.download");
  if (outputs.volume) {
    out.volume = make_volume(g);
    volume_buffer.download(out.volume.data.data(), voxels * sizeof(float));
  } else {
    out.volume = volume_layout(g);
  }
  if (outputs.projections) out.projections = projections.download();
  return out;
}

}  // namespace

GpuBackend::GpuBackend(const ContextOptions& options) : ctx_(std::make_unique<VulkanContext>(options)) {}
GpuBackend::~GpuBackend() = default;

void GpuBackend::check_fits(const ConfocalGeometry& g, bool lct) const {
  const DeviceInfo& d = ctx_->info();
  const std::size_t need = lct ? GpuLightConeTransform::device_bytes(*ctx_, g) : GpuFkMigration::device_bytes(g);
  const std::size_t io = 2 * static_cast<std::size_t>(g.n) * g.n * g.nt * sizeof(float);
  if (d.device_local_bytes && need + io > d.device_local_bytes)
    throw DeviceLimitError("reconstruction of " + std::to_string(g.n) + " x " + std::to_string(g.n) + " x " +
                           std::to_string(g.nt) + " needs " + format_mib(need + io) + " of device memory; " + d.name +
                           " has " + format_mib(d.device_local_bytes) + " (bin in time or use --backend cpu)");
  const std::size_t grid = lct ? GpuLightConeTransform::largest_array(*ctx_, g) : GpuFkMigration::largest_array(g);
  if (SplitBuffer::chunks_needed(*ctx_, grid) > SplitBuffer::kMaxChunks)
    throw DeviceLimitError(std::string(lct ? "the LCT" : "the f-k") + " work grid needs " + format_mib(grid) + ", more than " +
                           std::to_string(SplitBuffer::kMaxChunks) + " storage bindings of " + format_mib(ctx_->binding_limit()) +
                           " on " + d.name + " (bin the time axis or crop the scan)");
  check_bindable(*ctx_, io / 2, "the capture cube");
}

GpuLightConeTransform& GpuBackend::prepared_lct(const ConfocalGeometry& g, const LctSettings& settings,
                                                StageTimes* times) {
  if (!lct_) lct_ = std::make_unique<GpuLightConeTransform>(*ctx_);
  if (!lct_prepared_for_ || !(lct_prepared_for_->first == g) || !same_settings(lct_prepared_for_->second, settings)) {
    ScopedStage s(times, "lct.prepare");
    lct_->prepare(g, settings);
    lct_prepared_for_ = std::make_pair(g, settings);
  }
  return *lct_;
}

GpuFkMigration& GpuBackend::prepared_fk(const ConfocalGeometry& g, StageTimes* times) {
  if (!fk_) fk_ = std::make_unique<GpuFkMigration>(*ctx_);
  if (!(fk_->geometry() == g)) {
    ScopedStage s(times, "fk.prepare");
    fk_->prepare(g);
  }
  return *fk_;
}

GpuRestoration* GpuBackend::prepared_restoration(const TransientCube& cube, const RestorationRequest& r,
                                                 StageTimes* times) {
  if (r.settings->method == DeconvMethod::Sbl && ctx_->info().type == "cpu" && !force_device_sbl_) {
    cpu_restoration_ = "SBL on a CPU Vulkan device (" + ctx_->info().name +
                       ") is slower than the CPU path (--device-sbl forces it)";
    return nullptr;
  }
  if (!restoration_) restoration_ = std::make_unique<GpuRestoration>(*ctx_);
  restoration_->use_shared_band(shared_band_.value_or(ctx_->info().type != "cpu"));
  ScopedStage s(times, "deconvolution.prepare");
  std::string why;
  if (restoration_->prepare(cube, r.first_valid_bin, *r.irf, *r.settings, &why)) return restoration_.get();
  cpu_restoration_ = why;
  return nullptr;
}

Volume GpuBackend::lct(const TransientCube& cube, const LctSettings& settings, StageTimes* times) {
  return reconstruct(cube, nullptr, nullptr, true, settings, OutputRequest{}, times).volume;
}

Volume GpuBackend::fk(const TransientCube& cube, StageTimes* times) {
  return reconstruct(cube, nullptr, nullptr, false, LctSettings{}, OutputRequest{}, times).volume;
}

ReconstructionOutputs GpuBackend::reconstruct(const TransientCube& cube, const RestorationRequest* request,
                                              RestorationResult* restoration, bool lct_method,
                                              const LctSettings& settings, const OutputRequest& outputs,
                                              StageTimes* times) {
  cpu_restoration_.clear();
  GpuRestoration* restore = request ? prepared_restoration(cube, *request, times) : nullptr;
  const PreparedIrf* restored_with = request ? request->irf : nullptr;
  if (request && !restore) {
    // This device cannot run the method on this problem: restore on the CPU, reconstruct here.
    const std::string why = cpu_restoration_;
    RestorationResult r = CpuBackend().restore(cube, *request, times);
    ReconstructionOutputs out =
        reconstruct_here(r.cube, nullptr, restored_with, nullptr, lct_method, settings, outputs, times);
    cpu_restoration_ = why;
    r.cube = TransientCube();
    if (restoration) *restoration = std::move(r);
    return out;
  }
  return reconstruct_here(cube, restore, restored_with, restoration, lct_method, settings, outputs, times);
}

ReconstructionOutputs GpuBackend::reconstruct_here(const TransientCube& cube, GpuRestoration* restore,
                                                   const PreparedIrf* restored_with, RestorationResult* restoration,
                                                   bool lct_method, const LctSettings& settings,
                                                   const OutputRequest& outputs, StageTimes* times) {
  const ConfocalGeometry g = ConfocalGeometry::of(cube, lct_method ? "LCT" : "f-k");
  GpuLightConeTransform* lct_stage = lct_method ? &prepared_lct(g, settings, times) : nullptr;
  GpuFkMigration* fk_stage = lct_method ? nullptr : &prepared_fk(g, times);
  last_method_ = lct_method ? "lct" : "fk";
  std::optional<DeviceBuffer> restored, as_captured;
  if (restore) restored.emplace(*ctx_, cube.counts.size() * sizeof(float), "the restored cube");
  const bool score_as_captured = lct_stage && settings.snr_by_gcv && restored_with;
  if (score_as_captured) {
    // GCV scores the restoration as the capture would show it (convolve_cube_with_irf).
    if (!irf_convolution_) irf_convolution_ = std::make_unique<GpuIrfConvolution>(*ctx_);
    irf_convolution_->prepare(*restored_with);
    lct_stage->prepare_gcv_source();
    as_captured.emplace(*ctx_, cube.counts.size() * sizeof(float), "the restored cube convolved with the IRF");
  }
  const auto submitted = std::chrono::steady_clock::now();
  if (!projections_) projections_ = std::make_unique<GpuProjections>(*ctx_);
  ReconstructionOutputs out =
      run_on_device(*ctx_, cube, g, outputs, *projections_, times, device_times_,
                    [&](CommandRecorder& rec, const DeviceBuffer& capture, const DeviceBuffer& volume) {
                      const DeviceBuffer* source = &capture;
                      if (restore) {
                        restore->record(rec, capture, *restored);
                        rec.barrier();
                        source = &*restored;
                      }
                      if (score_as_captured) {
                        rec.mark("");
                        irf_convolution_->record(rec, *source, *as_captured, cube.pixel_count(), cube.nt);
                        rec.barrier();
                        rec.mark("lct.reblur_for_gcv");
                      }
                      if (lct_stage) lct_stage->record(rec, *source, volume, score_as_captured ? &*as_captured : nullptr);
                      else fk_stage->record(rec, *source, volume);
                    });
  if (lct_stage && settings.snr_by_gcv) out.wiener_gcv = lct_stage->wiener_choice();
  if (restore && restoration) {
    double seconds = 0;
    for (const auto& [name, t] : device_times_)
      if (name.rfind("deconvolution.", 0) == 0) seconds += t;
    if (seconds == 0) seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - submitted).count();
    *restoration = restore->collect(seconds);
    // The fit to the counts is the host's, as on the CPU: the restored cube comes back once.
    ScopedStage stage(times, "deconvolution.fit");
    restoration->cube = TransientCube(cube.nx, cube.ny, cube.nt, cube.bin_width_s, cube.wall_half_width_m);
    restored->download(restoration->cube.counts.data(), restored->bytes());
    assess_restoration_fit(cube, *restored_with, *restoration);
    restoration->cube = TransientCube();
  }
  return out;
}

RestorationResult GpuBackend::restore(const TransientCube& cube, const RestorationRequest& request, StageTimes* times) {
  cpu_restoration_.clear();
  GpuRestoration* prepared = prepared_restoration(cube, request, times);
  if (!prepared) {
    device_times_.clear();
    return CpuBackend().restore(cube, request, times);
  }
  GpuRestoration& stage = *prepared;
  DeviceBuffer in(*ctx_, cube.counts.size() * sizeof(float), "the capture cube");
  DeviceBuffer out(*ctx_, cube.counts.size() * sizeof(float), "the restored cube");
  {
    ScopedStage s(times, "gpu.upload");
    in.upload(cube.counts.data(), cube.counts.size() * sizeof(float));
  }
  const auto submitted = std::chrono::steady_clock::now();
  {
    ScopedStage s(times, "gpu.submit_wait");
    CommandRecorder rec(*ctx_, kMaxMarks);
    stage.record(rec, in, out);
    rec.submit_and_wait();
    device_times_ = rec.stage_times();
  }
  last_method_ = "deconvolution";
  double seconds = 0;
  for (const auto& [name, t] : device_times_) seconds += t;
  if (seconds == 0) seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - submitted).count();
  RestorationResult r = stage.collect(seconds);
  r.cube = TransientCube(cube.nx, cube.ny, cube.nt, cube.bin_width_s, cube.wall_half_width_m);
  r.cube.confocal = cube.confocal;
  {
    ScopedStage s(times, "gpu.download");
    out.download(r.cube.counts.data(), r.cube.counts.size() * sizeof(float));
  }
  ScopedStage fit(times, "deconvolution.fit");
  assess_restoration_fit(cube, *request.irf, r);
  return r;
}

Json GpuBackend::report() const {
  const DeviceInfo& d = ctx_->info();
  Json j = Json::object();
  j["name"] = "gpu";
  j["device"] = d.name;
  j["device_type"] = d.type;
  j["vulkan_api"] = d.api_version;
  j["validation_layers"] = ctx_->validation_enabled();
  Json stages = Json::object();
  double total = 0, recon = 0, ffts = 0;
  const std::string prefix = last_method_ == "lct" ? "lct." : "fk.";
  for (const auto& [name, seconds] : device_times_) {
    stages[name] = seconds;
    total += seconds;
    if (name.rfind(prefix, 0) == 0) recon += seconds;
    if (name.rfind(prefix, 0) == 0 && name.find("fft") != std::string::npos) ffts += seconds;
  }
  j["device_stage_seconds"] = stages;
  j["device_seconds_total"] = total;
  if (ffts > 0) {
    j["stage_to_own_ffts_ratio"] = recon / ffts;
    j["ratio_of"] = (last_method_ == "lct" ? std::string("LCT") : std::string("f-k")) +
                    " stage device time / its own forward + inverse FFT device time";
  }
  if (!d.timestamps) j["note"] = "the device has no timestamp queries: no device stage times";
  if (!cpu_restoration_.empty())
    j["deconvolution_on_cpu"] = cpu_restoration_ + ": it ran on the CPU and its result was uploaded (one host round trip)";
  return j;
}

}  // namespace nlos::gpu
