// The forward model the light-cone transform inverts, and its adjoint, as operators on a
// hidden volume: the transients a volume of albedos would return, by the same weighting,
// resampling and cone blur LCT undoes (algorithms.md §2):
//   A rho = s(t)^-k . mtx^T (H (*) mtx rho),   k = 4 diffuse, 2 retroreflective,
// H the cone PSF on LCT's padded grid (its circular convolution kept to the first octant, so
// it is a linear convolution), mtx the t -> v resampling. LCT is the Wiener inverse of this A;
// an iterative reconstruction can instead fit A rho to the counts with any noise model and
// prior, with the IRF folded in after A (deconv/volume_em.hpp).
// Bin 0 (s = 0, the wall itself) returns nothing: its weight is set to 0, not infinity.
#pragma once

#include <vector>

#include "core/radiometry.hpp"
#include "recon/geometry.hpp"
#include "recon/padded_volume.hpp"
#include "recon/resampling_operator.hpp"

namespace nlos {

class LightConeModel {
 public:
  LightConeModel(const ConfocalGeometry& geometry, Falloff falloff);

  int scan_points() const { return n_; }  // per side
  int bins() const { return m_; }
  std::size_t volume_size() const { return static_cast<std::size_t>(m_) * n_ * n_; }

  // volume: [z][y][x] as Volume stores it (z the depth bin, the same index as the time bin
  // of its first return); transients: the cube's layout, pixel p = x * n + y, bin t at p * m + t.
  void forward(const std::vector<double>& volume, std::vector<double>& transients) const;
  // The exact transpose of forward(): <A v, u> = <v, A^T u>.
  void adjoint(const std::vector<double>& transients, std::vector<double>& volume) const;

 private:
  int n_, m_;
  PaddedGrid grid_;
  ResamplingOperator mtx_;
  ComplexGrid psf_spectrum_;
  std::vector<double> inverse_weight_;  // s(t)^-k, 0 at t = 0
  // Reused by every call: the operators are not safe to call concurrently on one object.
  mutable ComplexGrid work_;
  // A volume holds column (y, x) at (z n + y) n + x, a cube of transients pixel (x, y) at
  // (x n + y) m + t; `weighted` applies s(t)^-k along the column.
  enum class Layout { Volume, Transients };
  std::size_t first_element(Layout layout, int y, int x) const;
  // work_ = 0, then every column of `from` resampled (mtx) into the first octant.
  void load_columns(const std::vector<double>& from, Layout layout, bool weighted) const;
  // work_ (the resampled columns, first octant) convolved with H, or correlated with it
  // (conj(H), the transpose) when `conjugate`.
  void convolve_columns(bool conjugate) const;
  // `to` = mtx^T of every column of work_'s first octant, in `layout`.
  void store_columns(std::vector<double>& to, Layout layout, bool weighted) const;
};

}  // namespace nlos
