// Light-cone transform (O'Toole et al., Nature 2018), exactly as algorithms.md §2:
//   weight each bin by s(t)^2 or s(t)^4, resample t -> v with mtx, pad to 2M x 2N x 2N,
//   convolve with the Wiener inverse G = conj(H) / (|H|^2 + 1/snr) of the cone PSF (or with
//   conj(H) for plain back-projection), keep the first octant, resample back with mtx^T and
//   clamp at zero.
// prepare() builds what depends on the geometry only (mtx, the filter spectrum); run() can
// then be called for any number of captures of that geometry.
#pragma once

#include <vector>

#include "core/radiometry.hpp"
#include "core/stage_timer.hpp"
#include "core/transient_cube.hpp"
#include "core/volume.hpp"
#include "recon/geometry.hpp"
#include "recon/padded_volume.hpp"
#include "recon/resampling_operator.hpp"

namespace nlos {

struct LctSettings {
  double snr = 0.8;
  Falloff falloff = Falloff::Retroreflective;
  bool backprojection = false;
};

class LightConeTransform {
 public:
  void prepare(const ConfocalGeometry& geometry, const LctSettings& settings);
  Volume run(const TransientCube& cube, StageTimes* times = nullptr) const;

  const ConfocalGeometry& geometry() const { return geometry_; }
  const ResamplingOperator& resampling() const { return mtx_; }
  const ComplexGrid& filter_spectrum() const { return filter_; }

 private:
  ConfocalGeometry geometry_;
  LctSettings settings_;
  PaddedGrid grid_;
  ResamplingOperator mtx_;
  ComplexGrid filter_;
  // Work grid reused by every run: run() is therefore not safe to call concurrently on one object.
  mutable ComplexGrid work_;
};

}  // namespace nlos
