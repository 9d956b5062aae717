#include "deconv/triangular_inverse.hpp"

namespace nlos {

void invert_lower_triangular(Eigen::Ref<Eigen::MatrixXd> x) {
  const Eigen::Index m = x.rows();
  // Below this size the substitution is as fast as the recursion's products.
  constexpr Eigen::Index kDirect = 32;
  if (m <= kDirect) {
    Eigen::MatrixXd inverse = Eigen::MatrixXd::Identity(m, m);
    x.triangularView<Eigen::Lower>().solveInPlace(inverse);
    x = inverse;
    return;
  }
  // [A 0; C D]^-1 = [A^-1 0; -D^-1 C A^-1  D^-1]
  const Eigen::Index h = m / 2;
  auto a = x.topLeftCorner(h, h);
  auto c = x.bottomLeftCorner(m - h, h);
  auto d = x.bottomRightCorner(m - h, m - h);
  invert_lower_triangular(a);
  invert_lower_triangular(d);
  const Eigen::MatrixXd c_a = c * a.triangularView<Eigen::Lower>();
  c.noalias() = -(d.triangularView<Eigen::Lower>() * c_a);
}

}  // namespace nlos
