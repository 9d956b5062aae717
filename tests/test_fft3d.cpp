// The 3-D FFT: against a direct DFT on a small grid, and the pruned (octant) transforms against
// the full ones, including sizes with prime factors above 13.
#include <cmath>
#include <random>

#include "recon/fft3d.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

ComplexGrid random_grid(int nz, int ny, int nx, Box3 box, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  ComplexGrid v(static_cast<std::size_t>(nz) * ny * nx, Complex(0, 0));
  for (int z = 0; z < box.z; ++z)
    for (int y = 0; y < box.y; ++y)
      for (int x = 0; x < box.x; ++x) v[(static_cast<std::size_t>(z) * ny + y) * nx + x] = Complex(g(rng), g(rng));
  return v;
}

double rel_l2(const ComplexGrid& a, const ComplexGrid& b) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += std::norm(a[i] - b[i]);
    den += std::norm(b[i]);
  }
  return std::sqrt(num / den);
}

TEST(Fft3d, MatchesDirectDft) {
  const int nz = 6, ny = 5, nx = 4;
  const Fft3d fft(nz, ny, nx);
  ComplexGrid v = random_grid(nz, ny, nx, fft.full(), 1), ref(v.size());
  for (int kz = 0; kz < nz; ++kz)
    for (int ky = 0; ky < ny; ++ky)
      for (int kx = 0; kx < nx; ++kx) {
        Complex acc(0, 0);
        for (int z = 0; z < nz; ++z)
          for (int y = 0; y < ny; ++y)
            for (int x = 0; x < nx; ++x) {
              const double ph = -2 * M_PI * (double(kz) * z / nz + double(ky) * y / ny + double(kx) * x / nx);
              acc += v[(z * ny + y) * nx + x] * Complex(std::cos(ph), std::sin(ph));
            }
        ref[(kz * ny + ky) * nx + kx] = acc;
      }
  ComplexGrid f = v;
  fft.forward(f);
  EXPECT_LT(rel_l2(f, ref), 1e-13);
  fft.inverse(f);
  EXPECT_LT(rel_l2(f, v), 1e-13);
}

class PrunedSizes : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(PrunedSizes, OctantTransformsEqualFullOnes) {
  const auto [m, n] = GetParam();
  const Fft3d fft(2 * m, 2 * n, 2 * n);
  const Box3 octant{m, n, n};
  const ComplexGrid v = random_grid(2 * m, 2 * n, 2 * n, octant, 3);
  ComplexGrid full = v, pruned = v;
  fft.forward(full);
  fft.forward(pruned, octant);
  EXPECT_LT(rel_l2(pruned, full), 1e-14);
  fft.inverse(full);
  fft.inverse(pruned, octant);
  double num = 0, den = 0;
  for (int z = 0; z < m; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t i = (static_cast<std::size_t>(z) * 2 * n + y) * 2 * n + x;
        num += std::norm(pruned[i] - full[i]);
        den += std::norm(full[i]);
      }
  EXPECT_LT(std::sqrt(num / den), 1e-14);
  EXPECT_LT(rel_l2(full, v), 1e-12);
}

// 17 and 19 exercise the generic (non-radix) path of the 1-D transform.
INSTANTIATE_TEST_SUITE_P(Sizes, PrunedSizes,
                         ::testing::Values(std::make_tuple(8, 4), std::make_tuple(17, 3), std::make_tuple(12, 19)));

}  // namespace
}  // namespace nlos
