// The LCT resampling operator against the reference's construction (algorithms.md §2.4).
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "recon/resampling_operator.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

// The reference's construction, written independently of ours: an M^2 x M matrix with
// A[x-1, ceil(sqrt(x))-1] = 1/sqrt(x), halved log2(M) times by averaging adjacent row pairs.
Eigen::MatrixXd reference_by_halving(int m) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m) * m, m);
  for (long x = 1; x <= static_cast<long>(m) * m; ++x) {
    const long col = static_cast<long>(std::ceil(std::sqrt(static_cast<double>(x)) - 1e-12)) - 1;
    a(x - 1, col) = 1.0 / std::sqrt(static_cast<double>(x));
  }
  while (a.rows() > m) {
    Eigen::MatrixXd h(a.rows() / 2, m);
    for (Eigen::Index r = 0; r < h.rows(); ++r) h.row(r) = 0.5 * (a.row(2 * r) + a.row(2 * r + 1));
    a = h;
  }
  return a;
}

class ResamplingSizes : public ::testing::TestWithParam<int> {};

TEST_P(ResamplingSizes, ClosedFormEqualsHalvingConstruction) {
  const int m = GetParam();
  const ResamplingOperator op(m);
  const Eigen::MatrixXd ref = reference_by_halving(m);
  const Eigen::MatrixXd ours = op.dense();
  EXPECT_LT((ours - ref).cwiseAbs().maxCoeff(), 1e-14 * ref.cwiseAbs().maxCoeff());
  EXPECT_LE(op.non_zeros(), static_cast<std::size_t>(2 * m + 1)) << "about 2M non-zeros";
}

TEST_P(ResamplingSizes, InverseResamplingIsTheTranspose) {
  const int m = GetParam();
  const ResamplingOperator op(m);
  const Eigen::MatrixXd d = op.dense();
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::VectorXd v(m);
  for (int i = 0; i < m; ++i) v[i] = g(rng);
  Eigen::VectorXd forward(m), back(m);
  op.apply(v.data(), 1, forward.data(), 1);
  op.apply_transpose(v.data(), 1, back.data(), 1);
  EXPECT_LT((forward - d * v).norm(), 1e-12 * v.norm());
  EXPECT_LT((back - d.transpose() * v).norm(), 1e-12 * v.norm());
}

INSTANTIATE_TEST_SUITE_P(PowersOfTwo, ResamplingSizes, ::testing::Values(2, 8, 16, 64, 256));

TEST(Resampling, StridedApplicationMatches) {
  const ResamplingOperator op(16);
  std::vector<double> in(16 * 3), out(16 * 5, -1), dense_out(16);
  for (int i = 0; i < 16; ++i) in[i * 3] = i * i;
  op.apply(in.data(), 3, out.data(), 5);
  const Eigen::VectorXd v = Eigen::Map<Eigen::VectorXd, 0, Eigen::InnerStride<3>>(in.data(), 16);
  const Eigen::VectorXd expect = op.dense() * v;
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(out[i * 5], expect[i], 1e-12);
}

}  // namespace
}  // namespace nlos
