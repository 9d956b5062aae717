#include "recon/lct_psf.hpp"

#include <algorithm>
#include <cmath>

namespace nlos {
namespace {

double linspace(double a, double b, int count, int i) {
  return count == 1 ? b : a + (b - a) * i / (count - 1);
}

// Calls visit(z, y, x) for every cone sample, in unshifted grid coordinates.
template <typename Visit>
void for_each_cone_sample(int n, int m, double slope, Visit&& visit) {
  const int nx = 2 * n, nz = 2 * m;
  const double k = (4 * slope) * (4 * slope);
  std::vector<double> f(nz);
  for (int iy = 0; iy < nx; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double x = linspace(-1, 1, nx, ix), y = linspace(-1, 1, nx, iy);
      const double r2 = k * (x * x + y * y);
      for (int iz = 0; iz < nz; ++iz) f[iz] = std::abs(r2 - linspace(0, 2, nz, iz));
      const double fmin = *std::min_element(f.begin(), f.end());
      for (int iz = 0; iz < nz; ++iz)
        if (f[iz] == fmin) visit(iz, iy, ix);
    }
}

// The value every cone sample takes: ones, divided by the centre column's sum, then by the
// L2 norm of the whole kernel.
double cone_value(int n, int m, double slope) {
  long centre = 0, total = 0;
  for_each_cone_sample(n, m, slope, [&](int, int y, int x) {
    ++total;
    centre += (y == n - 1 && x == n - 1);
  });
  const double after_centre = 1.0 / centre;
  const double norm = std::sqrt(total * after_centre * after_centre);
  return after_centre / norm;
}

}  // namespace

void visit_lct_psf(int n, int m, double slope, const std::function<void(int, int, int, double)>& visit) {
  const int nx = 2 * n;
  const double value = cone_value(n, m, slope);
  for_each_cone_sample(n, m, slope, [&](int z, int y, int x) { visit(z, (y + n) % nx, (x + n) % nx, value); });
}

void write_lct_psf(int n, int m, double slope, std::complex<double>* grid) {
  const int nx = 2 * n;
  visit_lct_psf(n, m, slope, [&](int z, int y, int x, double value) {
    grid[(static_cast<std::size_t>(z) * nx + y) * nx + x] = value;
  });
}

std::vector<double> make_lct_psf(int n, int m, double slope) {
  const int nx = 2 * n;
  std::vector<double> psf(static_cast<std::size_t>(2 * m) * nx * nx, 0.0);
  visit_lct_psf(n, m, slope, [&](int z, int y, int x, double value) {
    psf[(static_cast<std::size_t>(z) * nx + y) * nx + x] = value;
  });
  return psf;
}

}  // namespace nlos
