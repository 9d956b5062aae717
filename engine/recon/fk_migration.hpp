// f-k (Stolt) migration (Lindell et al., SIGGRAPH 2019), exactly as algorithms.md §3:
//   amplitude sqrt(data * s(t)^2), pad to 2M x 2N x 2N, FFT and fftshift, resample each kz
//   column at kz' = sqrt(C^2 (kx^2 + ky^2) + kz^2) with C = N R / (M w 4) (linear along kz,
//   0 outside), keep kz > 0, multiply by |kz| / max(kz', 1e-6), ifftshift, inverse FFT, |.|^2,
//   first octant.
#pragma once

#include "core/stage_timer.hpp"
#include "core/transient_cube.hpp"
#include "core/volume.hpp"
#include "recon/geometry.hpp"
#include "recon/padded_volume.hpp"

namespace nlos {

class FkMigration {
 public:
  void prepare(const ConfocalGeometry& geometry);
  Volume run(const TransientCube& cube, StageTimes* times = nullptr) const;
  const ConfocalGeometry& geometry() const { return geometry_; }

 private:
  // Replaces the (unshifted) spectrum by its Stolt-resampled version.
  void stolt_resample(ComplexGrid& spectrum) const;

  ConfocalGeometry geometry_;
  PaddedGrid grid_;
  // Work grid reused by every run: run() is therefore not safe to call concurrently on one object.
  mutable ComplexGrid work_;
};

}  // namespace nlos
