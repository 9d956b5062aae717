// SBL's posterior on an active set when that set is sparse next to the IRF's band: the
// scaled matrix B = I + G K^T K G / sigma^2 restricted to the active bins a_0 < a_1 < ... is
// banded, B(r, c) = 0 once a_r - a_c exceeds the IRF's half-bandwidth p, with at most q
// neighbours per row in active-index space. Its Cholesky (m q^2), the two substitutions
// (m q) and the band of B^-1 by Takahashi's recursion (m q^2), which is all Sigma_ii needs,
// replace the dense m^3 work. The same factorisation and recursion as the device's
// sbl_posterior / sbl_update kernels (there right-looking, ordered for a SIMD fibre per
// pixel; here row by row, ordered for contiguous dot products), in double. Exact: it agrees
// with the dense path to rounding.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace nlos {

// The active-index half-bandwidth q of B for sorted active bins and gram half-bandwidth p.
int active_bandwidth(const std::vector<int>& active, int p);

// mu = G B^-1 G kt_a / sigma^2 and sigma_diag = gamma_a * diag(B^-1), B from the full-window
// gram (only its band is read). False when B is not numerically positive definite or a
// result is not finite.
bool banded_posterior(const Eigen::MatrixXd& gram, int p, const std::vector<int>& active, int q,
                      const Eigen::VectorXd& kt_a, const Eigen::VectorXd& gamma_a, double sigma2, Eigen::VectorXd& mu,
                      Eigen::VectorXd& sigma_diag);

// The same for several right-hand sides at once (one factorisation): column j of kt_a is one
// transient's K^T tau on the active set, column j of mu its posterior mean.
bool banded_posterior(const Eigen::MatrixXd& gram, int p, const std::vector<int>& active, int q,
                      const Eigen::MatrixXd& kt_a, const Eigen::VectorXd& gamma_a, double sigma2, Eigen::MatrixXd& mu,
                      Eigen::VectorXd& sigma_diag);

// mu^T K^T K mu on the active set, from the gram's band (learned noise).
double banded_quadratic(const Eigen::MatrixXd& gram, int p, const std::vector<int>& active, const Eigen::VectorXd& mu);

}  // namespace nlos
