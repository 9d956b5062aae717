#include "deconv/banded_posterior.hpp"

#include <algorithm>
#include <cmath>

namespace nlos {

int active_bandwidth(const std::vector<int>& active, int p) {
  int q = 0;
  std::size_t hi = 0;
  for (std::size_t a = 0; a < active.size(); ++a) {
    hi = std::max(hi, a);
    while (hi + 1 < active.size() && active[hi + 1] - active[a] <= p) ++hi;
    q = std::max(q, static_cast<int>(hi - a));
  }
  return q;
}

bool banded_posterior(const Eigen::MatrixXd& gram, int p, const std::vector<int>& active, int q,
                      const Eigen::VectorXd& kt_a, const Eigen::VectorXd& gamma_a, double sigma2, Eigen::VectorXd& mu,
                      Eigen::VectorXd& sigma_diag) {
  Eigen::MatrixXd mu_columns;
  const bool ok = banded_posterior(gram, p, active, q, Eigen::MatrixXd(kt_a), gamma_a, sigma2, mu_columns, sigma_diag);
  if (ok) mu = mu_columns.col(0);
  return ok;
}

bool banded_posterior(const Eigen::MatrixXd& gram, int p, const std::vector<int>& active, int q,
                      const Eigen::MatrixXd& kt_a, const Eigen::VectorXd& gamma_a, double sigma2, Eigen::MatrixXd& mu,
                      Eigen::VectorXd& sigma_diag) {
  const int m = static_cast<int>(active.size());
  const int w = q + 1;  // stored entries per row
  const Eigen::VectorXd g = gamma_a.cwiseSqrt();
  // Row r of B, then of its Cholesky factor L, holds columns r - q .. r at offsets 0 .. q
  // (the diagonal last), so every inner product below runs over contiguous memory in one
  // direction and vectorises (Eigen's dot; a plain loop would not, a sum being ordered).
  std::vector<double> band(static_cast<std::size_t>(w) * m, 0.0);
  auto row = [&](int r) { return band.data() + static_cast<std::size_t>(r) * w; };
  auto at = [&](int r, int c) -> double& { return row(r)[c - r + q]; };
  auto dot = [](const double* a, const double* b, int n) {
    return n > 0 ? Eigen::Map<const Eigen::VectorXd>(a, n).dot(Eigen::Map<const Eigen::VectorXd>(b, n)) : 0.0;
  };
  for (int r = 0; r < m; ++r) {
    for (int c = std::max(0, r - q); c <= r; ++c) {
      const int br = active[r], bc = active[c];
      if (br - bc <= p) at(r, c) = g[r] * g[c] * gram(bc, br) / sigma2;
    }
    at(r, r) += 1.0;
  }
  // Row-wise (up-looking) banded Cholesky, B = L L^T: L(i, j) for j < i from rows i and j
  // over their common columns k0 .. j - 1. Each L(i, j) waits on the one before it, so the
  // divisions by the diagonal, on that chain, are multiplications by its stored reciprocal.
  std::vector<double> inverse_diagonal(m);
  for (int i = 0; i < m; ++i) {
    const int k0 = std::max(0, i - q);
    for (int j = k0; j < i; ++j) {
      const int kj = std::max(k0, j - q);
      at(i, j) = (at(i, j) - dot(&at(i, kj), &at(j, kj), j - kj)) * inverse_diagonal[j];
    }
    const double d = at(i, i) - dot(&at(i, k0), &at(i, k0), i - k0);
    if (!(d > 0) || !std::isfinite(d)) return false;
    at(i, i) = std::sqrt(d);
    inverse_diagonal[i] = 1.0 / at(i, i);
  }
  // mu: L v = G kt / sigma^2 (row dots), L^T x = v (row updates), mu = G x; per column.
  mu.resize(m, kt_a.cols());
  Eigen::VectorXd x(m);
  for (Eigen::Index col = 0; col < kt_a.cols(); ++col) {
    x = g.cwiseProduct(kt_a.col(col)) / sigma2;
    for (int i = 0; i < m; ++i) {
      const int k0 = std::max(0, i - q);
      x[i] = (x[i] - dot(&at(i, k0), &x[k0], i - k0)) * inverse_diagonal[i];
    }
    for (int i = m - 1; i >= 0; --i) {
      x[i] *= inverse_diagonal[i];
      const int k0 = std::max(0, i - q);
      Eigen::Map<Eigen::VectorXd>(&x[k0], i - k0) -= x[i] * Eigen::Map<const Eigen::VectorXd>(&at(i, k0), i - k0);
    }
    mu.col(col) = g.cwiseProduct(x);
  }
  // Takahashi: the band of Z = B^-1 from the last column back,
  //   Z(i, j) = -(1 / L_jj) sum_{k > j} L(k, j) Z(i, k)   (i > j, within the band)
  //   Z(j, j) = 1 / L_jj^2 - (1 / L_jj) sum_{k > j} L(k, j) Z(k, j).
  // Row i of Z is stored at columns i - q .. i + q (both halves), so each sum is one dot of
  // column j of L (gathered once) with a contiguous stretch of a row of Z.
  const int zw = 2 * q + 1;
  std::vector<double> z(static_cast<std::size_t>(zw) * m, 0.0);
  auto zat = [&](int i, int k) -> double& { return z[static_cast<std::size_t>(i) * zw + (k - i + q)]; };
  std::vector<double> lcol(w);  // L(j + 1 .. hi, j)
  for (int j = m - 1; j >= 0; --j) {
    const int hi = std::min(m - 1, j + q), n = hi - j;
    for (int k = j + 1; k <= hi; ++k) lcol[k - j - 1] = at(k, j);
    const double inv = inverse_diagonal[j];
    for (int i = hi; i > j; --i) zat(i, j) = zat(j, i) = -dot(lcol.data(), &zat(i, j + 1), n) * inv;
    zat(j, j) = inv * inv - dot(lcol.data(), &zat(j, j + 1), n) * inv;
  }
  sigma_diag.resize(m);
  for (int a = 0; a < m; ++a) sigma_diag[a] = gamma_a[a] * zat(a, a);
  return mu.allFinite() && sigma_diag.allFinite();
}

double banded_quadratic(const Eigen::MatrixXd& gram, int p, const std::vector<int>& active, const Eigen::VectorXd& mu) {
  double sum = 0;
  const int m = static_cast<int>(active.size());
  for (int r = 0; r < m; ++r) {
    sum += mu[r] * mu[r] * gram(active[r], active[r]);
    for (int c = r + 1; c < m && active[c] - active[r] <= p; ++c) sum += 2 * mu[r] * mu[c] * gram(active[r], active[c]);
  }
  return sum;
}

}  // namespace nlos
