// The pictures' inputs on the device: the twin of project_volume (engine/render/projections)
// recorded right after LCT / f-k in the same submission, so that a job that wants pictures
// but not the volume downloads a few hundred kilobytes instead of the whole volume.
#pragma once

#include "buffer.hpp"
#include "pipeline.hpp"
#include "render/projections.hpp"

namespace nlos::gpu {

class CommandRecorder;

class GpuProjections {
 public:
  explicit GpuProjections(VulkanContext& ctx);
  // volume: nz * ny * nx floats [z][y][x]; the results stay in this stage's buffers until
  // download() after the submission has completed.
  void record(CommandRecorder& rec, const DeviceBuffer& volume, int nz, int ny, int nx, SliceRange slices);
  VolumeProjections download() const;

 private:
  VulkanContext& ctx_;
  ComputeKernel kernel_;
  int nx_ = 0, ny_ = 0;
  SliceRange slices_;
  DeviceBuffer front_, peak_, top_, side_;
};

}  // namespace nlos::gpu
