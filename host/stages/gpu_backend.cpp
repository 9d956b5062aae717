#include "stages/gpu_backend.hpp"

#include <sstream>

#include "buffer.hpp"
#include "split_buffer.hpp"
#include "commands.hpp"
#include "core/errors.hpp"
#include "recon/padded_volume.hpp"
#include "stages/gpu_fk.hpp"
#include "stages/gpu_lct.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {
namespace {

constexpr int kMaxMarks = 32;

bool same_settings(const LctSettings& a, const LctSettings& b) {
  return a.snr == b.snr && a.falloff == b.falloff && a.backprojection == b.backprojection;
}

std::string mib(std::size_t bytes) {
  std::ostringstream s;
  s.precision(4);
  s << bytes / (1024.0 * 1024.0) << " MiB";
  return s.str();
}

// Uploads the cube, records `stage` between upload and download, submits once, downloads.
template <typename RecordStage>
Volume run_on_device(VulkanContext& ctx, const TransientCube& cube, const ConfocalGeometry& g, StageTimes* times,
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
    rec.submit_and_wait();
    device_times = rec.stage_times();
  }
  Volume vol = make_volume(g);
  {
    ScopedStage s(times, "gpu.download");
    volume_buffer.download(vol.data.data(), voxels * sizeof(float));
  }
  return vol;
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
                           std::to_string(g.nt) + " needs " + mib(need + io) + " of device memory; " + d.name +
                           " has " + mib(d.device_local_bytes) + " (bin in time or use --backend cpu)");
  const std::size_t grid = lct ? GpuLightConeTransform::largest_array(*ctx_, g) : GpuFkMigration::largest_array(g);
  if (SplitBuffer::chunks_needed(*ctx_, grid) > SplitBuffer::kMaxChunks)
    throw DeviceLimitError(std::string(lct ? "the LCT" : "the f-k") + " work grid needs " + mib(grid) + ", more than " +
                           std::to_string(SplitBuffer::kMaxChunks) + " storage bindings of " + mib(ctx_->binding_limit()) +
                           " on " + d.name + " (bin the time axis or crop the scan)");
  check_bindable(*ctx_, io / 2, "the capture cube");
}

Volume GpuBackend::lct(const TransientCube& cube, const LctSettings& settings, StageTimes* times) {
  const ConfocalGeometry g = ConfocalGeometry::of(cube, "LCT");
  if (!lct_) lct_ = std::make_unique<GpuLightConeTransform>(*ctx_);
  if (!lct_prepared_for_ || !(lct_prepared_for_->first == g) || !same_settings(lct_prepared_for_->second, settings)) {
    ScopedStage s(times, "lct.prepare");
    lct_->prepare(g, settings);
    lct_prepared_for_ = std::make_pair(g, settings);
  }
  last_method_ = "lct";
  return run_on_device(*ctx_, cube, g, times, device_times_,
                       [&](CommandRecorder& rec, const DeviceBuffer& in, const DeviceBuffer& out) { lct_->record(rec, in, out); });
}

Volume GpuBackend::fk(const TransientCube& cube, StageTimes* times) {
  const ConfocalGeometry g = ConfocalGeometry::of(cube, "f-k");
  if (!fk_) fk_ = std::make_unique<GpuFkMigration>(*ctx_);
  if (!(fk_->geometry() == g)) {
    ScopedStage s(times, "fk.prepare");
    fk_->prepare(g);
  }
  last_method_ = "fk";
  return run_on_device(*ctx_, cube, g, times, device_times_,
                       [&](CommandRecorder& rec, const DeviceBuffer& in, const DeviceBuffer& out) { fk_->record(rec, in, out); });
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
  double total = 0, ffts = 0;
  for (const auto& [name, seconds] : device_times_) {
    stages[name] = seconds;
    total += seconds;
    if (name.find("fft") != std::string::npos) ffts += seconds;
  }
  j["device_stage_seconds"] = stages;
  j["device_seconds_total"] = total;
  if (!device_times_.empty() && ffts > 0) {
    j["stage_to_own_ffts_ratio"] = total / ffts;
    j["ratio_of"] = last_method_ + " device time / its forward + inverse FFT device time";
  }
  if (!d.timestamps) j["note"] = "the device has no timestamp queries: no device stage times";
  return j;
}

}  // namespace nlos::gpu
