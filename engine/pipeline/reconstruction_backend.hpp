// Where the geometric reconstruction runs. The engine's CPU reference (Eigen, double) is one
// backend; the Vulkan engine in host/ provides the other. A job holds a pointer to one (none:
// the CPU reference), so the pipeline, the CLI and the tests are the same for both.
#pragma once

#include <optional>
#include <string>

#include "core/stage_timer.hpp"
#include "core/transient_cube.hpp"
#include "core/volume.hpp"
#include "deconv/restoration.hpp"
#include "io/json_writer.hpp"
#include "recon/geometry.hpp"
#include "recon/light_cone_transform.hpp"
#include "render/projections.hpp"

namespace nlos {

// Transient restoration in front of the reconstruction (engine/deconv/restoration.hpp).
struct RestorationRequest {
  int first_valid_bin = 0;
  const PreparedIrf* irf = nullptr;
  const RestorationSettings* settings = nullptr;
  PixelProgressFn progress;  // the CPU path reports pixels done
};

// What a reconstruction sends back to the host; a device backend keeps the rest on the
// device. At least one of the two is asked for.
struct OutputRequest {
  bool volume = true;
  std::optional<SliceRange> projections;  // the slices the pictures show
};

struct ReconstructionOutputs {
  Volume volume;  // the geometry always; the voxels only when OutputRequest::volume
  std::optional<VolumeProjections> projections;
  std::optional<WienerGcv> wiener_gcv;  // LCT with LctSettings::snr_by_gcv: the constant it chose
};

class ReconstructionBackend {
 public:
  virtual ~ReconstructionBackend() = default;
  virtual std::string name() const = 0;  // "cpu" or "gpu"
  // Refuses (InputError) a geometry the backend cannot hold, before any work.
  virtual void check_fits(const ConfocalGeometry& g, bool lct) const = 0;
  virtual Volume lct(const TransientCube& cube, const LctSettings& settings, StageTimes* times) = 0;
  virtual Volume fk(const TransientCube& cube, StageTimes* times) = 0;
  // Restoration alone; the result holds the restored cube and each pixel's fit to the counts
  // (assess_restoration_fit, on the host on both backends).
  virtual RestorationResult restore(const TransientCube& cube, const RestorationRequest& request, StageTimes* times) = 0;
  // Restoration (if requested; its status and fit, as restore() gives them, into *restoration,
  // without the restored cube), then LCT (lct = true) or f-k, then the projections if asked
  // for, as one chain of stages.
  virtual ReconstructionOutputs reconstruct(const TransientCube& cube, const RestorationRequest* request,
                                            RestorationResult* restoration, bool lct, const LctSettings& settings,
                                            const OutputRequest& outputs, StageTimes* times) = 0;
  // What the report says about the backend: device, per-stage device times and the like.
  virtual Json report() const = 0;
};

class CpuBackend : public ReconstructionBackend {
 public:
  std::string name() const override { return "cpu"; }
  void check_fits(const ConfocalGeometry& g, bool lct) const override;
  Volume lct(const TransientCube& cube, const LctSettings& settings, StageTimes* times) override;
  Volume fk(const TransientCube& cube, StageTimes* times) override;
  // lct() with the Wiener constant's choice, when the settings ask for one, made from
  // `gcv_source`'s spectrum where one is given (LightConeTransform::run).
  Volume lct(const TransientCube& cube, const LctSettings& settings, StageTimes* times, std::optional<WienerGcv>* gcv,
             const TransientCube* gcv_source = nullptr);
  RestorationResult restore(const TransientCube& cube, const RestorationRequest& request, StageTimes* times) override;
  ReconstructionOutputs reconstruct(const TransientCube& cube, const RestorationRequest* request,
                                    RestorationResult* restoration, bool lct, const LctSettings& settings,
                                    const OutputRequest& outputs, StageTimes* times) override;
  Json report() const override;
};

}  // namespace nlos
