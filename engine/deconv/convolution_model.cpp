#include "deconv/convolution_model.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "core/parallel.hpp"

namespace nlos {

TransientCube convolve_cube_with_irf(const TransientCube& cube, const PreparedIrf& irf) {
  TransientCube out = cube;
  const int nt = cube.nt;
  parallel_for(cube.pixel_count(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p)
      convolve_with_kernel(irf.h, irf.origin, cube.counts.data() + p * nt, nt, out.counts.data() + p * nt);
  });
  return out;
}

ConvolutionModel::ConvolutionModel(const PreparedIrf& irf, int window_bins)
    : h_(irf.h), origin_(irf.origin), fwhm_bins_(irf.fwhm_bins), t_(window_bins) {
  if (t_ < 1) throw InputError("deconvolution window must hold at least one bin");
  const int l = static_cast<int>(h_.size());
  gram_ = Eigen::MatrixXd::Zero(t_, t_);
  // (K^T K)[i, j] = sum_t h[t - i + o] h[t - j + o] over t in [0, T)
  for (int i = 0; i < t_; ++i)
    for (int j = i; j < std::min(t_, i + l); ++j) {
      double acc = 0;
      const int t_lo = std::max({0, i - origin_, j - origin_});
      const int t_hi = std::min({t_, i - origin_ + l, j - origin_ + l});
      for (int t = t_lo; t < t_hi; ++t) acc += h_[t - i + origin_] * h_[t - j + origin_];
      gram_(i, j) = gram_(j, i) = acc;
    }
  std::vector<double> ones(t_, 1.0);
  kt_ones_.resize(t_);
  adjoint(ones.data(), kt_ones_.data());
}

Eigen::MatrixXd ConvolutionModel::weighted_gram(const double* w) const {
  // (K^T W K)[i, i + d] = sum_t h[t - i + o] h[t - i - d + o] w[t]; with k = t - i + o that is
  // sum_k p_d[k] w[i + k - o], p_d[k] = h[k] h[k - d] (k = d .. L - 1, t in [0, T)): for each
  // d a correlation of w with one product kernel. The sum runs over k outside and i inside, so
  // that each i still adds its terms in ascending k while the inner loop, contiguous in w and in
  // the row sums, vectorises without reassociating any sum: as a scalar loop over k for each i
  // this was 16 % of SBL's time behind a long IRF (a 453-bin window behind an EMG IRF).
  const int l = static_cast<int>(h_.size());
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(t_, t_);
  std::vector<double> row_sums(t_);
  for (int d = 0; d < std::min(l, t_); ++d) {
    const int rows = t_ - d;  // i in [0, T - d)
    std::fill(row_sums.begin(), row_sums.begin() + rows, 0.0);
    for (int k = d; k < l; ++k) {
      const double product = h_[k] * h_[k - d];
      // t = i + k - o must lie in [0, T).
      const int i_lo = std::max(0, origin_ - k), i_hi = std::min(rows, t_ - k + origin_);
      for (int i = i_lo; i < i_hi; ++i) row_sums[i] += product * w[i + k - origin_];
    }
    for (int i = 0; i < rows; ++i) g(i, i + d) = g(i + d, i) = row_sums[i];
  }
  return g;
}

void ConvolutionModel::forward(const double* y, double* tau) const { convolve_with_kernel(h_, origin_, y, t_, tau); }

void ConvolutionModel::adjoint(const double* tau, double* out) const {
  const int l = static_cast<int>(h_.size());
  for (int i = 0; i < t_; ++i) {
    double acc = 0;
    const int k_lo = std::max(0, origin_ - i), k_hi = std::min(l, t_ - i + origin_);
    for (int k = k_lo; k < k_hi; ++k) acc += h_[k] * tau[i + k - origin_];
    out[i] = acc;
  }
}

}  // namespace nlos
