// f-k migration on the device: the GPU twin of engine/recon/fk_migration (algorithms.md §3),
// float32: amplitude+pad -> real-to-complex 3-D FFT -> Stolt interpolation (out of place, into
// a complex grid, reading kx < 0 through Hermitian symmetry) -> inverse complex FFT -> |.|^2
// of the first octant. The Stolt step mixes frequencies of a column and breaks Hermitian
// symmetry, so its output and the inverse are complex; a grid whose half spectrum needs
// several bindings is transformed complex-to-complex throughout.
#pragma once

#include <memory>

#include "buffer.hpp"
#include "fft_plan.hpp"
#include "pipeline.hpp"
#include "split_buffer.hpp"
#include "recon/geometry.hpp"

namespace nlos::gpu {

class CommandRecorder;

class GpuFkMigration {
 public:
  explicit GpuFkMigration(VulkanContext& ctx);
  void prepare(const ConfocalGeometry& geometry);
  const ConfocalGeometry& geometry() const { return geometry_; }
  // cube: n*n*m floats (TransientCube::counts layout); volume: m*n*n floats [z][y][x].
  void record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& volume);

  static std::size_t device_bytes(const ConfocalGeometry& g);
  static std::size_t largest_array(const ConfocalGeometry& g);

 private:
  VulkanContext& ctx_;
  ConfocalGeometry geometry_;
  FftShape forward_shape_;  // real-to-complex where it fits one binding
  FftShape shape_;          // the complex grid Stolt writes and the inverse transforms
  std::unique_ptr<FftPlan> plan_, inverse_plan_;  // inverse_plan_: null when plan_ serves both
  ComputeKernel pad_, stolt_, unpad_;
  SplitBuffer spectrum_, migrated_;
};

}  // namespace nlos::gpu
