#include "stages/gpu_projections.hpp"

#include "commands.hpp"
#include "push_constants.hpp"
#include "stages/kernels.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {
namespace {

constexpr int kBindings = 5;  // volume, front, peak slice, top, side
enum Mode : std::uint32_t { kFront = 0, kTop = 1, kSide = 2 };

Image2d downloaded(const DeviceBuffer& b, int width, int height) {
  Image2d img;
  img.width = width;
  img.height = height;
  img.values.resize(static_cast<std::size_t>(width) * height);
  b.download(img.values.data(), img.values.size() * sizeof(float));
  return img;
}

}  // namespace

GpuProjections::GpuProjections(VulkanContext& ctx)
    : ctx_(ctx), kernel_(make_kernel(ctx, shaders::Shader::VolumeProjections, kBindings, sizeof(shaders::ProjectionPush))) {}

void GpuProjections::record(CommandRecorder& rec, const DeviceBuffer& volume, int nz, int ny, int nx, SliceRange slices) {
  if (slices.first < 0 || slices.last >= nz || slices.count() < 1)
    throw DeviceError("GPU projections: slices outside the volume");
  if (volume.bytes() < static_cast<std::size_t>(nz) * ny * nx * sizeof(float))
    throw DeviceError("GPU projections: volume buffer smaller than its geometry");
  nx_ = nx;
  ny_ = ny;
  slices_ = slices;
  const std::size_t plane = static_cast<std::size_t>(nx) * ny;
  front_ = DeviceBuffer(ctx_, plane * sizeof(float), "the front projection");
  peak_ = DeviceBuffer(ctx_, plane * sizeof(int), "the peak slices");
  top_ = DeviceBuffer(ctx_, static_cast<std::size_t>(nx) * slices.count() * sizeof(float), "the top projection");
  side_ = DeviceBuffer(ctx_, static_cast<std::size_t>(slices.count()) * ny * sizeof(float), "the side projection");
  const KernelBindings& bindings =
      rec.hold(std::make_unique<KernelBindings>(ctx_, kernel_, std::vector<BufferRange>{{&volume}, {&front_}, {&peak_},
                                                                                         {&top_}, {&side_}}));
  shaders::ProjectionPush push{static_cast<std::uint32_t>(nx), static_cast<std::uint32_t>(ny),
                               static_cast<std::uint32_t>(slices.first), static_cast<std::uint32_t>(slices.count()),
                               kFront, 0, 0, 0};
  rec.dispatch_items(kernel_, bindings, push, plane);
  push.mode = kTop;
  rec.dispatch_items(kernel_, bindings, push, static_cast<std::size_t>(nx) * slices.count());
  push.mode = kSide;
  rec.dispatch_items(kernel_, bindings, push, static_cast<std::size_t>(slices.count()) * ny);
  rec.barrier();
  rec.mark("projections");
}

VolumeProjections GpuProjections::download() const {
  VolumeProjections p;
  p.slices = slices_;
  p.front = downloaded(front_, nx_, ny_);
  p.top = downloaded(top_, nx_, slices_.count());
  p.side = downloaded(side_, slices_.count(), ny_);
  p.peak_slice.resize(static_cast<std::size_t>(nx_) * ny_);
  peak_.download(p.peak_slice.data(), p.peak_slice.size() * sizeof(int));
  return p;
}

}  // namespace nlos::gpu
