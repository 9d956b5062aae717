// Transient restoration on the device: the GPU twin of engine/deconv/restoration.cpp.
// Windows, the background range and the per-window tables (the K^T K band for SBL, the
// Wiener filter's impulse response for Tikhonov) are prepared on the host from the IRF and the
// cube's temporal profile; then restore_facts.comp (one invocation per pixel) gates, removes
// the background and tests for an empty window (under SBL's shared profile
// restore_neighbourhood.comp tests a window empty alone again on its neighbours' counts), and
// the method's kernels deconvolve straight
// into a device cube that the reconstruction reads next, in the same submission:
//   SBL: one work group per pixel (sbl_init, then per iteration sbl_posterior, sbl_shared
//        once per neighbour of the shared profile, sbl_update; then sbl_finish), pixels in
//        batches whose scratch fits one binding;
//   Richardson-Lucy, Tikhonov: one invocation per pixel and bin.
// collect() reads back only the small per-pixel status and folds it as the CPU path does.
#pragma once

#include <cstdint>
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

  // Everything that depends on the cube's shape, its echoes and the settings, not its values.
  // False (with the reason) when this device cannot run it: on lavapipe, a window and
  // background range, or SBL's window and IRF band or neighbourhood, that would exceed the
  // 65535 loop iterations an invocation may run there.
  bool prepare(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf, const RestorationSettings& s,
               std::string* why_not = nullptr);
  // cube, restored: n*n*nt floats (TransientCube::counts layout); restored is zeroed first.
  void record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& restored);
  // After the submission: per-pixel status, windows, notes and summary (result.cube empty).
  RestorationResult collect(double seconds) const;
  // SBL keeps small bands in shared memory (the default on GPUs). On lavapipe that measured
  // 3x slower than the storage-buffer scratch (31.0 s against 10.3 s on the 16 x 16 benchmark),
  // so CPU devices use the scratch unless the tests ask for both.
  void use_shared_band(bool on) { shared_band_ = on; }
  bool shared_band() const { return shared_band_; }

 private:
  struct WindowTables;
  VulkanContext& ctx_;
  struct SblKernels;
  // SBL's kernels for a work-group size (the band's rows are spread over the threads).
  SblKernels& sbl_kernels(std::uint32_t workgroup_size);
  ComputeKernel facts_, neighbourhood_, rl_, tikhonov_;
  std::vector<std::unique_ptr<SblKernels>> sbl_;
  RestorationSettings settings_;
  PreparedIrf irf_;
  // What the kernels convolve with (the irf buffer): the instrument's IRF, or under SBL with
  // step atoms the IRF convolved with the atom (engine/deconv/step_atoms.hpp), whose
  // coefficients sbl_finish synthesises (the buffer then holds the IRF itself after it).
  PreparedIrf kernel_irf_;
  std::vector<TemporalWindow> windows_;
  std::string chosen_by_;
  std::vector<std::string> notes_;
  BackgroundBins background_;
  int nt_ = 0;
  int grid_nx_ = 0, grid_ny_ = 0;  // SBL's shared profile needs each pixel's neighbours
  bool shared_band_ = true;
  std::size_t pixels_ = 0;
  DeviceBuffer irf_buffer_, status_;
  std::vector<std::unique_ptr<WindowTables>> tables_;
};

}  // namespace nlos::gpu
