#include "stages/gpu_fk.hpp"

#include "commands.hpp"
#include "context.hpp"
#include "push_constants.hpp"
#include "stages/kernels.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {
namespace {

using shaders::Shader;

FftShape fk_fft_shape(const ConfocalGeometry& g) { return FftShape{2 * g.n, 2 * g.n, 2 * g.nt, false}; }

}  // namespace

GpuFkMigration::GpuFkMigration(VulkanContext& ctx)
    : ctx_(ctx),
      pad_(make_kernel(ctx, Shader::FkPad, 2, sizeof(shaders::FkGridPush))),
      stolt_(make_kernel(ctx, Shader::FkStolt, 2, sizeof(shaders::StoltPush))),
      unpad_(make_kernel(ctx, Shader::FkUnpad, 2, sizeof(shaders::FkGridPush))) {}

std::size_t GpuFkMigration::device_bytes(const ConfocalGeometry& g) { return 2 * fk_fft_shape(g).buffer_bytes(); }
std::size_t GpuFkMigration::largest_binding(const ConfocalGeometry& g) { return fk_fft_shape(g).buffer_bytes(); }

void GpuFkMigration::prepare(const ConfocalGeometry& g) {
  geometry_ = g;
  shape_ = fk_fft_shape(g);
  check_bindable(ctx_, shape_.buffer_bytes(), "the f-k work grid");
  spectrum_ = DeviceBuffer(ctx_, shape_.buffer_bytes(), "the f-k spectrum");
  migrated_ = DeviceBuffer(ctx_, shape_.buffer_bytes(), "the f-k migrated spectrum");
  if (!plan_ || !(plan_->shape() == shape_)) plan_ = std::make_unique<FftPlan>(ctx_, shape_);
}

void GpuFkMigration::record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& volume) {
  const ConfocalGeometry& g = geometry_;
  if (!plan_) throw DeviceError("GPU f-k recorded before prepare()");
  const std::size_t voxels = static_cast<std::size_t>(g.n) * g.n * g.nt;
  if (cube.bytes() < voxels * 4 || volume.bytes() < voxels * 4)
    throw DeviceError("GPU f-k: cube or volume buffer smaller than the prepared geometry");
  const shaders::FkGridPush grid{static_cast<std::uint32_t>(g.n), static_cast<std::uint32_t>(g.nt), 0, 0};
  const float c = static_cast<float>(g.n * g.range_m() / (g.nt * g.wall_half_width_m * 4));
  const KernelBindings& pad = rec.hold(std::make_unique<KernelBindings>(ctx_, pad_, std::vector<BufferRange>{{&cube}, {&spectrum_}}));
  const KernelBindings& stolt =
      rec.hold(std::make_unique<KernelBindings>(ctx_, stolt_, std::vector<BufferRange>{{&spectrum_}, {&migrated_}}));
  const KernelBindings& unpad =
      rec.hold(std::make_unique<KernelBindings>(ctx_, unpad_, std::vector<BufferRange>{{&migrated_}, {&volume}}));

  rec.mark("");
  rec.fill_zero(spectrum_.handle(), spectrum_.bytes());
  rec.barrier();
  rec.dispatch_items(pad_, pad, grid, voxels);
  rec.barrier();
  rec.mark("fk.amplitude_pad");
  plan_->record_forward(rec, spectrum_);
  rec.barrier();
  rec.mark("fk.fft_forward");
  const std::size_t frequencies = shape_.buffer_bytes() / 8;
  rec.dispatch_items(stolt_, stolt, shaders::StoltPush{grid.n, grid.m, c, 0}, frequencies);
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
