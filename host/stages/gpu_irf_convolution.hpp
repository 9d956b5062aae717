// Every transient of a device cube convolved with the IRF: the twin of
// convolve_cube_with_irf (engine/deconv/convolution_model), float32. With --snr auto behind a
// restoration, GCV scores the restored cube so (GpuLightConeTransform::record's gcv_source).
#pragma once

#include "buffer.hpp"
#include "pipeline.hpp"
#include "deconv/irf_model.hpp"

namespace nlos::gpu {

class CommandRecorder;

class GpuIrfConvolution {
 public:
  explicit GpuIrfConvolution(VulkanContext& ctx);
  // Uploads the taps; throws DeviceLimitError for an IRF longer than the kernel's loop budget.
  void prepare(const PreparedIrf& irf);
  // in, out: pixels * nt floats, layout of TransientCube::counts.
  void record(CommandRecorder& rec, const DeviceBuffer& in, const DeviceBuffer& out, std::size_t pixels, int nt) const;

 private:
  VulkanContext& ctx_;
  ComputeKernel kernel_;
  DeviceBuffer taps_;
  int tap_count_ = 0, origin_ = 0;
};

}  // namespace nlos::gpu
