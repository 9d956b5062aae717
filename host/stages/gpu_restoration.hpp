// Transient restoration on the device: the GPU twin of engine/deconv/restoration.cpp for
// Richardson-Lucy and Tikhonov. Windows, the background range and the per-window tables (the
// Wiener filter's impulse response) are prepared on the host from the IRF and the cube's
// temporal profile; then restore_facts.comp (one invocation per pixel) gates, removes the
// background and tests for an empty window, and the method's kernels (one invocation per
// pixel and bin) deconvolve straight into a device cube that the reconstruction reads next,
// in the same submission. collect() reads back only the small per-pixel status and folds it
// exactly as the CPU path does.
#pragma once

#include <memory>
#include <vector>

#include "buffer.hpp"
#include "deconv/restoration.hpp"
#include "pipeline.hpp"

namespace nlos::gpu {

class CommandRecorder;

class GpuRestoration {
 public:
  explicit GpuRestoration(VulkanContext& ctx);
  ~GpuRestoration();

  // The methods with a device implementation.
  static bool supports(DeconvMethod method);

  // Everything that depends on the cube's shape, its echoes and the settings, not its values.
  void prepare(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf, const RestorationSettings& s);
  // cube, restored: n*n*nt floats (TransientCube::counts layout); restored is zeroed first.
  void record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& restored);
  // After the submission: per-pixel status, windows, notes and summary (result.cube empty).
  RestorationResult collect(double seconds) const;

 private:
  struct WindowTables;
  VulkanContext& ctx_;
  ComputeKernel facts_, rl_, tikhonov_;
  RestorationSettings settings_;
  PreparedIrf irf_;
  std::vector<TemporalWindow> windows_;
  std::string chosen_by_;
  std::vector<std::string> notes_;
  BackgroundBins background_;
  int nt_ = 0;
  std::size_t pixels_ = 0;
  DeviceBuffer irf_buffer_, status_;
  std::vector<std::unique_ptr<WindowTables>> tables_;
};

}  // namespace nlos::gpu
