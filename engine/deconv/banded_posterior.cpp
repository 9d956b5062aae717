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
  const Eigen::VectorXd g = gamma_a.cwiseSqrt();
  // L(r, d) holds row r, column r - d of B, then of its Cholesky factor (d = 0..q).
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(q + 1, m);  // column-major: one column per row r
  auto at = [&](int r, int c) -> double& { return l(r - c, r); };
  for (int r = 0; r < m; ++r)
    for (int c = std::max(0, r - q); c <= r; ++c) {
      const int br = active[r], bc = active[c];
      if (br - bc <= p) at(r, c) = g[r] * g[c] * gram(bc, br) / sigma2;
    }
  for (int r = 0; r < m; ++r) at(r, r) += 1.0;
  // Left-looking banded Cholesky: B = L L^T.
  for (int j = 0; j < m; ++j) {
    const int k0 = std::max(0, j - q);
    double d = at(j, j);
    for (int k = k0; k < j; ++k) d -= at(j, k) * at(j, k);
    if (!(d > 0) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d);
    at(j, j) = ljj;
    for (int i = j + 1; i <= std::min(m - 1, j + q); ++i) {
      double v = at(i, j);
      for (int k = std::max(0, i - q); k < j; ++k) v -= at(i, k) * at(j, k);
      at(i, j) = v / ljj;
    }
  }
  // mu: L w = G kt / sigma^2, L^T x = w, mu = G x; per column.
  mu.resize(m, kt_a.cols());
  for (Eigen::Index c = 0; c < kt_a.cols(); ++c) {
    Eigen::VectorXd x = g.cwiseProduct(kt_a.col(c)) / sigma2;
    for (int i = 0; i < m; ++i) {
      for (int k = std::max(0, i - q); k < i; ++k) x[i] -= at(i, k) * x[k];
      x[i] /= at(i, i);
    }
    for (int i = m - 1; i >= 0; --i) {
      for (int k = i + 1; k <= std::min(m - 1, i + q); ++k) x[i] -= at(k, i) * x[k];
      x[i] /= at(i, i);
    }
    mu.col(c) = g.cwiseProduct(x);
  }
  // Takahashi: the band of Z = B^-1 from the last column back,
  //   Z(i, j) = -(1 / L_jj) sum_{k > j} L(k, j) Z(i, k)   (i > j, within the band)
  //   Z(j, j) = 1 / L_jj^2 - (1 / L_jj) sum_{k > j} L(k, j) Z(k, j).
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(q + 1, m);
  auto zat = [&](int i, int k) -> double& { return i >= k ? z(i - k, i) : z(k - i, k); };
  for (int j = m - 1; j >= 0; --j) {
    const int hi = std::min(m - 1, j + q);
    const double ljj = at(j, j);
    for (int i = hi; i > j; --i) {
      double s = 0;
      for (int k = j + 1; k <= hi; ++k) s += at(k, j) * zat(i, k);
      zat(i, j) = -s / ljj;
    }
    double s = 0;
    for (int k = j + 1; k <= hi; ++k) s += at(k, j) * zat(k, j);
    zat(j, j) = 1.0 / (ljj * ljj) - s / ljj;
  }
  sigma_diag.resize(m);
  for (int a = 0; a < m; ++a) sigma_diag[a] = gamma_a[a] * z(0, a);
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
