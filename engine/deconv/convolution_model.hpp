// The per-pixel forward model of the deconvolution on a window of T bins:
//   tau[t] = sum_i y[i] h[t - i + origin],   t, i in [0, T),
// so a return at bin i of y lands where the IRF's time zero puts it. K (T x T) is never
// formed: forward() and adjoint() apply it, gram() is K^T K built once per window from the
// IRF (exact at the window's edges, banded with half-bandwidth L - 1 inside).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "deconv/irf_model.hpp"

namespace nlos {

class ConvolutionModel {
 public:
  ConvolutionModel() = default;
  ConvolutionModel(const PreparedIrf& irf, int window_bins);

  int bins() const { return t_; }
  const std::vector<double>& kernel() const { return h_; }
  int origin() const { return origin_; }

  void forward(const double* y, double* tau) const;   // tau = K y
  void adjoint(const double* tau, double* out) const;  // out = K^T tau
  const Eigen::MatrixXd& gram() const { return gram_; }  // K^T K
  const Eigen::VectorXd& adjoint_of_ones() const { return kt_ones_; }  // K^T 1 (Richardson-Lucy)

 private:
  std::vector<double> h_;
  int origin_ = 0;
  int t_ = 0;
  Eigen::MatrixXd gram_;
  Eigen::VectorXd kt_ones_;
};

}  // namespace nlos
