#include "stages/gpu_fk.hpp"

#include "commands.hpp"
#include "context.hpp"
#include "push_constants.hpp"
#include "stages/kernels.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {
namespace {

using shaders::Shader;
constexpr int kChunks = SplitBuffer::kMaxChunks;

std::vector<BufferRange> concat(std::vector<BufferRange> a, const std::vector<BufferRange>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

FftShape fk_fft_shape(const ConfocalGeometry& g) { return FftShape{2 * g.n, 2 * g.n, 2 * g.nt, false}; }

}  // namespace

GpuFkMigration::GpuFkMigration(VulkanContext& ctx)
    : ctx_(ctx),
      pad_(make_kernel(ctx, Shader::FkPad, 1 + kChunks, sizeof(shaders::FkGridPush))),
      stolt_(make_kernel(ctx, Shader::FkStolt, 2 * kChunks,
                         sizeof(shaders::StoltPush))),
      unpad_(make_kernel(ctx, Shader::FkUnpad, kChunks + 1, sizeof(shaders::FkGridPush))) {}

std::size_t GpuFkMigration::device_bytes(const ConfocalGeometry& g) { return 2 * fk_fft_shape(g).buffer_bytes(); }
std::size_t GpuFkMigration::largest_array(const ConfocalGeometry& g) { return fk_fft_shape(g).buffer_bytes(); }

void GpuFkMigration::prepare(const ConfocalGeometry& g) {
  geometry_ = g;
  shape_ = fk_fft_shape(g);
  spectrum_ = SplitBuffer(ctx_, shape_.buffer_bytes(), "the f-k spectrum");
  migrated_ = SplitBuffer(ctx_, shape_.buffer_bytes(), "the f-k migrated spectrum");
  if (!plan_ || !plan_->fits(shape_, spectrum_))
    plan_ = std::make_unique<FftPlan>(ctx_, shape_, spectrum_.chunk_count(), spectrum_.chunk_bytes());
}

void GpuFkMigration::record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& volume) {
  const ConfocalGeometry& g = geometry_;
  if (!plan_) throw DeviceError("GPU f-k recorded before prepare()");
  const std::size_t voxels = static_cast<std::size_t>(g.n) * g.n * g.nt;
  if (cube.bytes() < voxels * 4 || volume.bytes() < voxels * 4)
    throw DeviceError("GPU f-k: cube or volume buffer smaller than the prepared geometry");
  const auto chunk_floats = static_cast<std::uint32_t>(spectrum_.chunk_bytes() / 4);
  const shaders::FkGridPush grid{static_cast<std::uint32_t>(g.n), static_cast<std::uint32_t>(g.nt), chunk_floats, 0};
  const float c = static_cast<float>(g.n * g.range_m() / (g.nt * g.wall_half_width_m * 4));
  const KernelBindings& pad =
      rec.hold(std::make_unique<KernelBindings>(ctx_, pad_, concat({{&cube}}, spectrum_.bindings())));
  const KernelBindings& stolt =
      rec.hold(std::make_unique<KernelBindings>(ctx_, stolt_, concat(spectrum_.bindings(), migrated_.bindings())));
  const KernelBindings& unpad =
      rec.hold(std::make_unique<KernelBindings>(ctx_, unpad_, concat(migrated_.bindings(), {{&volume}})));

  rec.mark("");
  spectrum_.fill_zero(rec);
  rec.barrier();
  rec.dispatch_items(pad_, pad, grid, voxels);
  rec.barrier();
  rec.mark("fk.amplitude_pad");
  plan_->record_forward(rec, spectrum_);
  rec.barrier();
  rec.mark("fk.fft_forward");
  const std::size_t frequencies = shape_.buffer_bytes() / 8;
  rec.dispatch_items(stolt_, stolt, shaders::StoltPush{grid.n, grid.m, c, chunk_floats}, frequencies);
  rec.barrier();
  rec.mark("fk.stolt");
  plan_->record_inverse(rec, migrated_);
  rec.barrier();
  rec.mark("fk.fft_inverse");
  rec.dispatch_items(unpad_, unpad, grid, voxels);
  rec.barrier();
  rec.mark("fk.unpad_magnitude");
}

}  // namespace nlos::gpu
