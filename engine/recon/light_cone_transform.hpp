// Light-cone transform (O'Toole et al., Nature 2018), exactly as algorithms.md §2:
//   weight each bin by s(t)^2 or s(t)^4, resample t -> v with mtx, pad to 2M x 2N x 2N,
//   convolve with the Wiener inverse G = conj(H) / (|H|^2 + 1/snr) of the cone PSF (or with
//   conj(H) for plain back-projection), keep the first octant, resample back with mtx^T and
//   clamp at zero.
// prepare() builds what depends on the geometry only (mtx, the filter spectrum); run() can
// then be called for any number of captures of that geometry.
// With snr_by_gcv, each run chooses its own constant from its cube's spectrum (recon/wiener_gcv),
// or from another cube's (a restoration's as the capture would show it): prepare() then keeps
// H itself, and run() applies conj(H) / (|H|^2 + 1/snr) with the choice.
#pragma once

#include <vector>

#include "core/radiometry.hpp"
#include "core/stage_timer.hpp"
#include "core/transient_cube.hpp"
#include "core/volume.hpp"
#include "recon/geometry.hpp"
#include "recon/padded_volume.hpp"
#include "recon/resampling_operator.hpp"
#include "recon/wiener_gcv.hpp"

namespace nlos {

struct LctSettings {
  double snr = 0.8;
  Falloff falloff = Falloff::Retroreflective;
  bool backprojection = false;
  bool snr_by_gcv = false;  // choose snr per run by GCV (snr is then unused)
  // With snr_by_gcv, the smallest constant the choice may take (0: none). Behind a
  // restoration nlos reconstruct sets the reference's constant for the capture here.
  double snr_floor = 0;
};

class LightConeTransform {
 public:
  void prepare(const ConfocalGeometry& geometry, const LctSettings& settings);
  // With snr_by_gcv, *gcv (if given) receives the choice this run made, from the spectrum of
  // `gcv_source` where one is given (a restored cube convolved back with the IRF: see
  // convolve_cube_with_irf), else from the spectrum of `cube`, which is the one reconstructed.
  Volume run(const TransientCube& cube, StageTimes* times = nullptr, WienerGcv* gcv = nullptr,
             const TransientCube* gcv_source = nullptr) const;
  // GCV of the candidates for one cube (the spectrum run() would filter), whatever the mode.
  WienerGcv choose_snr(const TransientCube& cube) const;

  const ConfocalGeometry& geometry() const { return geometry_; }
  const ResamplingOperator& resampling() const { return mtx_; }
  // The Wiener filter; with snr_by_gcv the PSF spectrum H it is built from at each run.
  const ComplexGrid& filter_spectrum() const { return filter_; }

 private:
  ConfocalGeometry geometry_;
  LctSettings settings_;
  PaddedGrid grid_;
  ResamplingOperator mtx_;
  ComplexGrid filter_;
  ComplexGrid psf_spectrum() const;  // H on the padded grid of geometry_
  void load_spectrum(const TransientCube& cube, StageTimes* times) const;  // into work_
  WienerGcv gcv_of_work(const ComplexGrid& psf_spectrum) const;
  // Work grid reused by every run: run() is therefore not safe to call concurrently on one object.
  mutable ComplexGrid work_;
};

}  // namespace nlos
