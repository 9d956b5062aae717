// The LCT cone kernel: normalisation, shape and apex position (algorithms.md §2.6).
#include <cmath>

#include "recon/lct_psf.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

TEST(LctPsf, HasUnitL2NormAndOneSampleShapePerColumn) {
  const int n = 8, m = 32;
  const double slope = 0.35 / 2.4576;
  const std::vector<double> psf = make_lct_psf(n, m, slope);
  ASSERT_EQ(psf.size(), static_cast<std::size_t>(2 * m) * 2 * n * 2 * n);
  double norm2 = 0;
  for (double v : psf) norm2 += v * v;
  EXPECT_NEAR(norm2, 1.0, 1e-12);
  // Each column is non-zero only where |(4 slope)^2 r^2 - z| is smallest, and all of its
  // non-zeros share one value (ones, scaled).
  for (int y = 0; y < 2 * n; ++y)
    for (int x = 0; x < 2 * n; ++x) {
      int nonzeros = 0;
      double value = 0;
      for (int z = 0; z < 2 * m; ++z) {
        const double v = psf[(static_cast<std::size_t>(z) * 2 * n + y) * 2 * n + x];
        if (v != 0) {
          ++nonzeros;
          if (value != 0) {
            EXPECT_DOUBLE_EQ(v, value);
          }
          value = v;
        }
      }
      EXPECT_GE(nonzeros, 1) << "column " << x << "," << y;
    }
}

TEST(LctPsf, ApexSitsAtIndexZeroAndConeOpensWithDistance) {
  const int n = 8, m = 32;
  const double slope = 0.1;
  const std::vector<double> psf = make_lct_psf(n, m, slope);
  auto at = [&](int z, int y, int x) { return psf[(static_cast<std::size_t>(z) * 2 * n + y) * 2 * n + x]; };
  auto first_nonzero_z = [&](int y, int x) {
    for (int z = 0; z < 2 * m; ++z)
      if (at(z, y, x) != 0) return z;
    return -1;
  };
  // The two grid columns nearest the optical axis (linspace values -+1/(2N-1)) land at indices
  // 2N-1 and 0 after the circular shift by N; their cone sample is at z = 0.
  EXPECT_EQ(first_nonzero_z(0, 0), 0);
  EXPECT_EQ(first_nonzero_z(2 * n - 1, 2 * n - 1), 0);
  // Symmetric in x and y about the apex.
  for (int d = 1; d < n; ++d) EXPECT_EQ(first_nonzero_z(0, d), first_nonzero_z(0, 2 * n - 1 - d)) << d;
  // Farther columns have their sample deeper: z ~ (4 slope)^2 r^2.
  EXPECT_GT(first_nonzero_z(n, n), first_nonzero_z(n / 2, n / 2));
  EXPECT_GT(first_nonzero_z(n / 2, n / 2), 0);
  const double x = -1 + 2.0 * (n / 2 + n) / (2 * n - 1);  // unshifted coordinate of index n/2
  const double z_expected = (4 * slope) * (4 * slope) * 2 * x * x;
  EXPECT_NEAR(2.0 * first_nonzero_z(n / 2, n / 2) / (2 * m - 1), z_expected, 1.0 / (2 * m - 1));
}

}  // namespace
}  // namespace nlos
