// f-k migration on the device: the GPU twin of engine/recon/fk_migration (algorithms.md §3),
// float32: amplitude+pad -> complex 3-D FFT -> Stolt interpolation (out of place, into a
// second grid) -> inverse FFT -> |.|^2 of the first octant. The Stolt step mixes frequencies
// of a column and breaks Hermitian symmetry, so the transforms are complex-to-complex.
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
  FftShape shape_;
  std::unique_ptr<FftPlan> plan_;
  ComputeKernel pad_, stolt_, unpad_;
  SplitBuffer spectrum_, migrated_;
};

}  // namespace nlos::gpu
