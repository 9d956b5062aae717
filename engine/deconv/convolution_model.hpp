// The per-pixel forward model of the deconvolution on a window of T bins:
//   tau[t] = sum_i y[i] h[t - i + origin],   t, i in [0, T),
// so a return at bin i of y lands where the IRF's time zero puts it. K (T x T) is never
// formed: forward() and adjoint() apply it, gram() is K^T K built once per window from the
// IRF (exact at the window's edges, banded with half-bandwidth L - 1 inside), and
// weighted_gram(w) is K^T diag(w) K for data weighed bin by bin (SBL's Poisson noise).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "core/transient_cube.hpp"
#include "deconv/irf_model.hpp"

namespace nlos {

// out[t] = sum_i y[i] h[t - i + origin] for t in [0, n): the forward model on n bins, shared by
// the deconvolution and the simulator. Accumulates in double.
template <typename T>
void convolve_with_kernel(const std::vector<double>& h, int origin, const T* y, int n, T* out) {
  std::vector<double> acc(n, 0.0);
  const int l = static_cast<int>(h.size());
  for (int i = 0; i < n; ++i) {
    if (y[i] == 0) continue;
    const int k_lo = std::max(0, origin - i), k_hi = std::min(l, n - i + origin);
    for (int k = k_lo; k < k_hi; ++k) acc[i + k - origin] += y[i] * h[k];
  }
  for (int t = 0; t < n; ++t) out[t] = static_cast<T>(acc[t]);
}

// Every transient of `cube` convolved with the IRF (convolve_with_kernel at its origin): a
// restoration as the capture would show it, without its noise. LCT's GCV scores a restored
// cube so (LightConeTransform::run's gcv_source): what the restoration put in the frequencies
// the IRF removes came from its prior, not from the photons, and GCV cannot tell it from signal.
TransientCube convolve_cube_with_irf(const TransientCube& cube, const PreparedIrf& irf);

class ConvolutionModel {
 public:
  ConvolutionModel() = default;
  ConvolutionModel(const PreparedIrf& irf, int window_bins);

  int bins() const { return t_; }
  const std::vector<double>& kernel() const { return h_; }
  int origin() const { return origin_; }
  double irf_fwhm_bins() const { return fwhm_bins_; }

  void forward(const double* y, double* tau) const;   // tau = K y
  void adjoint(const double* tau, double* out) const;  // out = K^T tau
  const Eigen::MatrixXd& gram() const { return gram_; }  // K^T K
  Eigen::MatrixXd weighted_gram(const double* w) const;   // K^T diag(w) K (w: T weights), its band
  const Eigen::VectorXd& adjoint_of_ones() const { return kt_ones_; }  // K^T 1 (Richardson-Lucy)

 private:
  std::vector<double> h_;
  int origin_ = 0;
  double fwhm_bins_ = 0;
  int t_ = 0;
  Eigen::MatrixXd gram_;
  Eigen::VectorXd kt_ones_;
};

}  // namespace nlos
