#include "deconv/decay_dictionary.hpp"

#include <algorithm>
#include <cmath>

#include "deconv/step_atoms.hpp"

namespace nlos {

DecayDictionary::DecayDictionary(int window_bins, double decay_bins, int gram_half_bandwidth)
    : t_(window_bins), p_(gram_half_bandwidth), atom_(causal_decay_taps(decay_bins, window_bins)) {}

Eigen::MatrixXd DecayDictionary::gram(const Eigen::MatrixXd& m) const {
  const int t = t_, p = p_, len = static_cast<int>(atom_.size());
  // md(i, j) = (M D)(i, j) = sum_k a[k] M(i, j + k): nonzero for j in [i - p - len + 1, i + p].
  Eigen::MatrixXd md = Eigen::MatrixXd::Zero(t, t);
  for (int i = 0; i < t; ++i)
    for (int j = std::max(0, i - p - len + 1); j <= std::min(t - 1, i + p); ++j) {
      const int k_lo = std::max(0, i - p - j), k_hi = std::min({len - 1, t - 1 - j, i + p - j});
      double acc = 0;
      for (int k = k_lo; k <= k_hi; ++k) acc += atom_[k] * m(i, j + k);
      md(i, j) = acc;
    }
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(2 * t, 2 * t);
  for (int i = 0; i < t; ++i) {
    for (int j = std::max(0, i - p); j <= std::min(t - 1, i + p); ++j) g(2 * i, 2 * j) = m(i, j);
    for (int j = std::max(0, i - p - len + 1); j <= std::min(t - 1, i + p); ++j)
      g(2 * i, 2 * j + 1) = g(2 * j + 1, 2 * i) = md(i, j);
    // (D^T M D)(i, j) = sum_k a[k] md(i + k, j), symmetric: nonzero for |i - j| <= p + len - 1.
    for (int j = i; j <= std::min(t - 1, i + p + len - 1); ++j) {
      double acc = 0;
      for (int k = 0; k < len && i + k < t; ++k) acc += atom_[k] * md(i + k, j);
      g(2 * i + 1, 2 * j + 1) = g(2 * j + 1, 2 * i + 1) = acc;
    }
  }
  return g;
}

void DecayDictionary::adjoint(const double* kt_tau, double* out) const {
  const int len = static_cast<int>(atom_.size());
  for (int i = 0; i < t_; ++i) {
    out[2 * i] = kt_tau[i];
    double acc = 0;
    for (int k = 0; k < len && i + k < t_; ++k) acc += atom_[k] * kt_tau[i + k];
    out[2 * i + 1] = acc;
  }
}

void DecayDictionary::synthesise(const std::vector<int>& columns, const Eigen::VectorXd& coefficients, double scale,
                                 double* y) const {
  const int len = static_cast<int>(atom_.size());
  for (std::size_t a = 0; a < columns.size(); ++a) {
    const int bin = columns[a] / 2;
    const double v = coefficients[static_cast<Eigen::Index>(a)] * scale;
    if (columns[a] % 2 == 0) {
      y[bin] += v;
      continue;
    }
    for (int k = 0; k < len && bin + k < t_; ++k) y[bin + k] += v * atom_[k];
  }
}

}  // namespace nlos
