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

FftShape fk_fft_shape(const ConfocalGeometry& g, bool real_to_complex = false) {
  return FftShape{2 * g.n, 2 * g.n, 2 * g.nt, real_to_complex};
}

// The forward transform's input is real: real-to-complex where the half spectrum fits one
// binding (VkFFT's real-to-complex transforms were wrong on split grids, see gpu_lct.cpp).
FftShape forward_shape(const VulkanContext& ctx, const ConfocalGeometry& g) {
  const FftShape half = fk_fft_shape(g, true);
  return SplitBuffer::chunks_needed(ctx, half.buffer_bytes()) == 1 ? half : fk_fft_shape(g, false);
}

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
  forward_shape_ = forward_shape(ctx_, g);
  shape_ = fk_fft_shape(g);
  spectrum_ = SplitBuffer(ctx_, forward_shape_.buffer_bytes(), "the f-k spectrum");
  migrated_ = SplitBuffer(ctx_, shape_.buffer_bytes(), "the f-k migrated spectrum");
  if (!plan_ || !plan_->fits(forward_shape_, spectrum_))
    plan_ = std::make_unique<FftPlan>(ctx_, forward_shape_, spectrum_.chunk_count(), spectrum_.chunk_bytes());
  if (forward_shape_ == shape_) inverse_plan_.reset();
  else if (!inverse_plan_ || !inverse_plan_->fits(shape_, migrated_))
    inverse_plan_ = std::make_unique<FftPlan>(ctx_, shape_, migrated_.chunk_count(), migrated_.chunk_bytes());
}

void GpuFkMigration::record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& volume) {
  const ConfocalGeometry& g = geometry_;
  if (!plan_) throw DeviceError("GPU f-k recorded before prepare()");
  const std::size_t voxels = static_cast<std::size_t>(g.n) * g.n * g.nt;
  if (cube.bytes() < voxels * 4 || volume.bytes() < voxels * 4)
    throw DeviceError("GPU f-k: cube or volume buffer smaller than the prepared geometry");
  const auto chunk_floats = static_cast<std::uint32_t>(spectrum_.chunk_bytes() / 4);
  const auto migrated_chunk_floats = static_cast<std::uint32_t>(migrated_.chunk_bytes() / 4);
  const std::uint32_t half = forward_shape_.real_to_complex ? 1 : 0;
  const shaders::FkGridPush pad_grid{static_cast<std::uint32_t>(g.n), static_cast<std::uint32_t>(g.nt), chunk_floats, half};
  const shaders::FkGridPush unpad_grid{pad_grid.n, pad_grid.m, migrated_chunk_floats, 0};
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
  rec.dispatch_items(pad_, pad, pad_grid, voxels);
  rec.barrier();
  rec.mark("fk.amplitude_pad");
  plan_->record_forward(rec, spectrum_);
  rec.barrier();
  rec.mark("fk.fft_forward");
  const std::size_t frequencies = shape_.buffer_bytes() / 8;
  rec.dispatch_items(stolt_, stolt, shaders::StoltPush{pad_grid.n, pad_grid.m, c, chunk_floats, half, migrated_chunk_floats, 0, 0}, frequencies);
  rec.barrier();
  rec.mark("fk.stolt");
  (inverse_plan_ ? *inverse_plan_ : *plan_).record_inverse(rec, migrated_);
  rec.barrier();
  rec.mark("fk.fft_inverse");
  rec.dispatch_items(unpad_, unpad, unpad_grid, voxels);
  rec.barrier();
  rec.mark("fk.unpad_magnitude");
}

}  // namespace nlos::gpu
