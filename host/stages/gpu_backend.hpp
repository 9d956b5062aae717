// The Vulkan backend of the reconstruction pipeline: one context for the process, stages
// prepared once per geometry and reused, every stage of a reconstruction recorded into one
// submission (cube upload -> stages -> volume download; no host round trip in between).
// Device times come from timestamp queries and go into the report with the device's name and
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

class GpuBackend : public ReconstructionBackend {
 public:
  explicit GpuBackend(const ContextOptions& options = {});
  ~GpuBackend() override;

  std::string name() const override { return "gpu"; }
  void check_fits(const ConfocalGeometry& g, bool lct) const override;
  Volume lct(const TransientCube& cube, const LctSettings& settings, StageTimes* times) override;
  Volume fk(const TransientCube& cube, StageTimes* times) override;
  Json report() const override;

  VulkanContext& context() { return *ctx_; }
  // Device seconds per stage of the last reconstruction.
  const std::vector<std::pair<std::string, double>>& device_stage_seconds() const { return device_times_; }

 private:
  std::unique_ptr<VulkanContext> ctx_;
  std::unique_ptr<GpuLightConeTransform> lct_;
  std::optional<std::pair<ConfocalGeometry, LctSettings>> lct_prepared_for_;
  std::unique_ptr<GpuFkMigration> fk_;
  std::vector<std::pair<std::string, double>> device_times_;
  std::string last_method_;
};

}  // namespace nlos::gpu
