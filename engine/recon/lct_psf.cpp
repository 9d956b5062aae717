#include "recon/lct_psf.hpp"

#include <algorithm>
#include <cmath>

namespace nlos {
namespace {
double linspace(double a, double b, int count, int i) {
  return count == 1 ? b : a + (b - a) * i / (count - 1);
}
}  // namespace

std::vector<double> make_lct_psf(int n, int m, double slope) {
  const int nx = 2 * n, nz = 2 * m;
  const double k = (4 * slope) * (4 * slope);
  std::vector<double> cone(static_cast<std::size_t>(nz) * nx * nx, 0.0);
  std::vector<double> f(nz);
  for (int iy = 0; iy < nx; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double x = linspace(-1, 1, nx, ix), y = linspace(-1, 1, nx, iy);
      const double r2 = k * (x * x + y * y);
      for (int iz = 0; iz < nz; ++iz) f[iz] = std::abs(r2 - linspace(0, 2, nz, iz));
      const double fmin = *std::min_element(f.begin(), f.end());
      for (int iz = 0; iz < nz; ++iz)
        if (f[iz] == fmin) cone[(static_cast<std::size_t>(iz) * nx + iy) * nx + ix] = 1.0;
    }
  double centre_sum = 0;
  for (int iz = 0; iz < nz; ++iz) centre_sum += cone[(static_cast<std::size_t>(iz) * nx + (n - 1)) * nx + (n - 1)];
  double norm2 = 0;
  for (double& v : cone) {
    v /= centre_sum;
    norm2 += v * v;
  }
  const double norm = std::sqrt(norm2);
  std::vector<double> psf(cone.size());
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < nx; ++iy)
      for (int ix = 0; ix < nx; ++ix)
        psf[(static_cast<std::size_t>(iz) * nx + (iy + n) % nx) * nx + (ix + n) % nx] =
            cone[(static_cast<std::size_t>(iz) * nx + iy) * nx + ix] / norm;
  return psf;
}

}  // namespace nlos
