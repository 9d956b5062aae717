// The only translation unit that includes vkFFT.h (a 30 000-line header that takes ~13 s to
// compile); the build puts a patched copy of it first on this file's include path.
#include "fft_plan.hpp"

#define VKFFT_BACKEND 0
#include <vkFFT.h>

#include <string>
#include <vector>

#include "fft_launch_buffers.hpp"
#include "split_buffer.hpp"
#include "commands.hpp"
#include "context.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {

struct FftPlan::Impl {
  // VkFFT's configuration holds pointers to these: they live as long as the plan.
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  VkCommandPool pool = VK_NULL_HANDLE;
  std::vector<std::uint64_t> buffer_sizes;
  VkFFTApplication app{};
  FftLaunchBuffers launch_buffers;
  bool initialised = false;
};

namespace {
void fft_check(VkFFTResult r, const char* what) {
  if (r != VKFFT_SUCCESS) throw DeviceError(std::string(what) + " failed: VkFFT error " + std::to_string(static_cast<int>(r)));
}
}  // namespace

FftPlan::FftPlan(VulkanContext& ctx, const FftShape& shape, int chunk_count, std::size_t chunk_bytes)
    : shape_(shape), chunk_count_(chunk_count), chunk_bytes_(chunk_bytes), impl_(std::make_unique<Impl>()) {
  if (static_cast<std::size_t>(chunk_count) * chunk_bytes < shape.buffer_bytes())
    throw DeviceError("FFT plan: the buffers are smaller than the transform");
  Impl& m = *impl_;
  m.physical = ctx.physical_device();
  m.device = ctx.device();
  m.queue = ctx.queue();
  m.pool = ctx.command_pool();
  m.buffer_sizes.assign(chunk_count, chunk_bytes);
  VkFFTConfiguration c{};
  c.FFTdim = 3;
  c.size[0] = static_cast<std::uint64_t>(shape.nx);
  c.size[1] = static_cast<std::uint64_t>(shape.ny);
  c.size[2] = static_cast<std::uint64_t>(shape.nz);
  c.performR2C = shape.real_to_complex ? 1 : 0;
  c.normalize = 1;
  c.physicalDevice = &m.physical;
  c.device = &m.device;
  c.queue = &m.queue;
  c.commandPool = &m.pool;
  c.fence = ctx.fence();
  c.bufferNum = static_cast<std::uint64_t>(chunk_count);
  c.bufferSize = m.buffer_sizes.data();
  fft_check(initializeVkFFT(&m.app, c), "initializeVkFFT");
  m.initialised = true;
}

FftPlan::~FftPlan() {
  if (impl_ && impl_->initialised) deleteVkFFT(&impl_->app);
}

bool FftPlan::fits(const FftShape& shape, const SplitBuffer& buffer) const {
  return shape_ == shape && chunk_count_ == buffer.chunk_count() && chunk_bytes_ == buffer.chunk_bytes();
}

void FftPlan::record(CommandRecorder& rec, const SplitBuffer& buffer, int direction) const {
  if (!fits(shape_, buffer)) throw DeviceError("FFT plan recorded on buffers of another layout");
  VkCommandBuffer cmd = rec.handle();
  VkFFTLaunchParams launch{};
  launch.commandBuffer = &cmd;
  launch.buffer = impl_->launch_buffers.for_launch(buffer.handles());
  fft_check(VkFFTAppend(&impl_->app, direction, &launch), direction < 0 ? "VkFFTAppend (forward)" : "VkFFTAppend (inverse)");
}

void FftPlan::record_forward(CommandRecorder& rec, const SplitBuffer& buffer) const { record(rec, buffer, -1); }
void FftPlan::record_inverse(CommandRecorder& rec, const SplitBuffer& buffer) const { record(rec, buffer, 1); }

}  // namespace nlos::gpu
