// The Vulkan backend of the reconstruction pipeline: one context for the process, stages
// prepared once per geometry and reused, every stage of a reconstruction recorded into one
// submission (cube upload -> stages -> projections -> download of what was asked for; no host
// round trip in between).
// With restoration in front, the restored cube never leaves the device: it is the input
// buffer of the reconstruction. Device times come from timestamp queries and go into the report with the device's name and
// the ratio of the LCT stage to its own two FFTs.
#pragma once

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "context.hpp"
#include "pipeline/reconstruction_backend.hpp"

namespace nlos::gpu {

class GpuLightConeTransform;
class GpuFkMigration;
class GpuRestoration;
class GpuProjections;
class GpuIrfConvolution;

class GpuBackend : public ReconstructionBackend {
 public:
  explicit GpuBackend(const ContextOptions& options = {});

  // SBL's device twin synchronises its work group at every step of the banded Cholesky; on a
  // CPU Vulkan device (lavapipe) that makes it several times slower than the CPU path
  // (data_s_u: 248 s against 37.5 s on 2 cores), so there SBL runs on the CPU unless forced.
  void force_device_sbl(bool force) { force_device_sbl_ = force; }
  // SBL's small bands in shared memory: on by default on GPUs, off on CPU devices (slower on
  // lavapipe); the tests set both ways (nullopt: the default).
  void sbl_shared_band(std::optional<bool> on) { shared_band_ = on; }
  ~GpuBackend() override;

  std::string name() const override { return "gpu"; }
  void check_fits(const ConfocalGeometry& g, bool lct) const override;
  Volume lct(const TransientCube& cube, const LctSettings& settings, StageTimes* times) override;
  Volume fk(const TransientCube& cube, StageTimes* times) override;
  RestorationResult restore(const TransientCube& cube, const RestorationRequest& request, StageTimes* times) override;
  ReconstructionOutputs reconstruct(const TransientCube& cube, const RestorationRequest* request,
                                    RestorationResult* restoration, bool lct, const LctSettings& settings,
                                    const OutputRequest& outputs, StageTimes* times) override;
  Json report() const override;

  VulkanContext& context() { return *ctx_; }
  // Device seconds per stage of the last reconstruction.
  const std::vector<std::pair<std::string, double>>& device_stage_seconds() const { return device_times_; }

 private:
  GpuLightConeTransform& prepared_lct(const ConfocalGeometry& g, const LctSettings& settings, StageTimes* times);
  GpuFkMigration& prepared_fk(const ConfocalGeometry& g, StageTimes* times);
  // reconstruct() once the restoration's backend is known: `restore` on the device, or none
  // (the cube given restored on the CPU, or a capture). With --snr auto, `restored_with` is
  // the IRF a restoration in front used: GCV then scores the LCT's input convolved with it.
  ReconstructionOutputs reconstruct_here(const TransientCube& cube, GpuRestoration* restore,
                                         const PreparedIrf* restored_with, RestorationResult* restoration,
                                         bool lct, const LctSettings& settings, const OutputRequest& outputs,
                                         StageTimes* times);
  // Null when the device cannot run this restoration (the reason goes to cpu_restoration_).
  GpuRestoration* prepared_restoration(const TransientCube& cube, const RestorationRequest& request, StageTimes* times);

  std::unique_ptr<VulkanContext> ctx_;
  std::unique_ptr<GpuLightConeTransform> lct_;
  std::optional<std::pair<ConfocalGeometry, LctSettings>> lct_prepared_for_;
  std::unique_ptr<GpuFkMigration> fk_;
  std::unique_ptr<GpuRestoration> restoration_;
  std::unique_ptr<GpuProjections> projections_;
  std::unique_ptr<GpuIrfConvolution> irf_convolution_;
  std::vector<std::pair<std::string, double>> device_times_;
  std::string last_method_;
  bool force_device_sbl_ = false;
  std::optional<bool> shared_band_;
  std::string cpu_restoration_;  // why the last run restored on the CPU, if it did
};

}  // namespace nlos::gpu
