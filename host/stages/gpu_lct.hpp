// The light-cone transform on the device: the GPU twin of engine/recon/light_cone_transform,
// same algorithm (algorithms.md §2), float32.
//   prepare(): resampling operator and its transpose as sparse rows, PSF -> FFT -> filter
//              spectrum, all kept on the device for every run of that geometry.
//   record():  weight+resample+pad (one gather) -> R2C FFT -> filter multiply -> C2R FFT ->
//              unpad+inverse resample+clamp, from a device cube into a device volume, with
//              barriers between the steps and timestamp marks named like the CPU stages.
//              With snr_by_gcv, two kernels between the FFT and the filter choose the Wiener
//              constant from the spectrum (lct_gcv_sums, lct_gcv_choose) and the filter is
//              formed from H with it, on the device; wiener_choice() reads the choice back.
//              Given a gcv_source, its spectrum is scored first and the cube's filtered after.
// Real-to-complex transforms are exact here: the input is real and the filter is the
// spectrum of a real kernel, so the product stays Hermitian and the inverse is real. A grid
// split over several bindings is transformed complex-to-complex (see choose_shape).
#pragma once

#include <memory>

#include "buffer.hpp"
#include "fft_plan.hpp"
#include "pipeline.hpp"
#include "push_constants.hpp"
#include "split_buffer.hpp"
#include "recon/geometry.hpp"
#include "recon/light_cone_transform.hpp"

namespace nlos::gpu {

class CommandRecorder;

class GpuLightConeTransform {
 public:
  explicit GpuLightConeTransform(VulkanContext& ctx);

  void prepare(const ConfocalGeometry& geometry, const LctSettings& settings);
  const ConfocalGeometry& geometry() const { return geometry_; }

  // Before a record() with a gcv_source: a second FFT plan for the source's spectrum (VkFFT
  // rewrites a plan's descriptor sets at every append, so one plan cannot transform two
  // spectra forward in one submission).
  void prepare_gcv_source();
  // cube: n*n*m floats, layout of TransientCube::counts; volume: m*n*n floats [z][y][x].
  // With snr_by_gcv and a gcv_source (same layout), the constant is chosen from gcv_source's
  // spectrum and cube is reconstructed with it (LightConeTransform::run's twin).
  void record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& volume,
              const DeviceBuffer* gcv_source = nullptr);
  // After a recorded run has completed, with snr_by_gcv: the candidates' scores and the choice.
  WienerGcv wiener_choice() const;

  // Bytes of device memory a geometry needs (work grid, filter, operators).
  static std::size_t device_bytes(const VulkanContext& ctx, const ConfocalGeometry& g);
  // Bytes of its largest array (the work grid), which may be split over several bindings.
  static std::size_t largest_array(const VulkanContext& ctx, const ConfocalGeometry& g);

 private:
  VulkanContext& ctx_;
  void prepare_gcv();
  void record_gcv(CommandRecorder& rec, std::uint32_t chunk_floats) const;
  // work_ <- the padded spectrum of `cube` (weight, resample, pad, forward FFT); with
  // `marks`, the two steps are timed under the CPU's stage names.
  void record_spectrum(CommandRecorder& rec, const FftPlan& plan, const DeviceBuffer& cube, bool marks);
  shaders::LctGridPush grid_push() const;  // lct_pad's and lct_unpad's push constants for geometry_
  ConfocalGeometry geometry_;
  FftShape shape_;
  std::unique_ptr<FftPlan> plan_, source_plan_;
  ComputeKernel pad_, wiener_, filter_, gcv_sums_, gcv_choose_, unpad_;
  DeviceBuffer row_start_, cols_, values_, t_row_start_, t_cols_, t_values_;
  bool snr_by_gcv_ = false;
  double snr_floor_ = 0;  // LctSettings::snr_floor
  std::uint32_t gcv_groups_ = 0, gcv_items_per_group_ = 0;
  DeviceBuffer gcv_partials_, gcv_choice_;  // the choice is bound (unused) for a fixed constant too
  SplitBuffer work_, filter_spectrum_;
  std::unique_ptr<KernelBindings> filter_bindings_, gcv_sums_bindings_, gcv_choose_bindings_;
};

}  // namespace nlos::gpu
