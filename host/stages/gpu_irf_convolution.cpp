#include "stages/gpu_irf_convolution.hpp"

#include <string>
#include <vector>

#include "commands.hpp"
#include "push_constants.hpp"
#include "stages/kernels.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {

namespace {
// irf_convolve.comp loops over the taps once per bin; lavapipe stops a loop at 65535 iterations.
constexpr int kMaxTaps = 60000;
}  // namespace

GpuIrfConvolution::GpuIrfConvolution(VulkanContext& ctx)
    : ctx_(ctx), kernel_(make_kernel(ctx, shaders::Shader::IrfConvolve, 3, sizeof(shaders::IrfConvolvePush))) {}

void GpuIrfConvolution::prepare(const PreparedIrf& irf) {
  if (irf.h.empty()) throw DeviceError("IRF convolution prepared with an empty IRF");
  if (irf.length() > kMaxTaps)
    throw DeviceLimitError("--snr auto: an IRF of " + std::to_string(irf.length()) +
                           " bins is too long for the device's convolution kernel; give --snr");
  const std::vector<float> taps(irf.h.begin(), irf.h.end());
  taps_ = DeviceBuffer(ctx_, taps.size() * sizeof(float), "the IRF taps");
  taps_.upload(taps.data(), taps.size() * sizeof(float));
  tap_count_ = irf.length();
  origin_ = irf.origin;
}

void GpuIrfConvolution::record(CommandRecorder& rec, const DeviceBuffer& in, const DeviceBuffer& out,
                               std::size_t pixels, int nt) const {
  if (tap_count_ == 0) throw DeviceError("IRF convolution recorded before prepare()");
  const std::size_t count = pixels * static_cast<std::size_t>(nt);
  if (in.bytes() < count * sizeof(float) || out.bytes() < count * sizeof(float))
    throw DeviceError("IRF convolution: a cube buffer is smaller than the cube");
  const KernelBindings& bindings =
      rec.hold(std::make_unique<KernelBindings>(ctx_, kernel_, std::vector<BufferRange>{{&in}, {&taps_}, {&out}}));
  rec.dispatch_items(kernel_, bindings,
                     shaders::IrfConvolvePush{static_cast<std::uint32_t>(count), static_cast<std::uint32_t>(nt),
                                              static_cast<std::uint32_t>(tap_count_), origin_},
                     count);
}

}  // namespace nlos::gpu
