#include "recon/fk_migration.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/parallel.hpp"

namespace nlos {

void FkMigration::prepare(const ConfocalGeometry& g) {
  geometry_ = g;
  grid_ = PaddedGrid(g);
  work_ = grid_.zeros();
}

void FkMigration::stolt_resample(ComplexGrid& spec) const {
  const int m = geometry_.nt, n = geometry_.n, nz = 2 * m, nxy = 2 * n;
  const double c = n * geometry_.range_m() / (m * geometry_.wall_half_width_m * 4);
  // For even sizes fftshift and ifftshift are the same index map: shifted k <-> (k + n/2) % n.
  auto unshift_z = [&](int k) { return (k + m) % nz; };
  auto unshift_xy = [&](int k) { return (k + n) % nxy; };
  parallel_for(static_cast<std::size_t>(nxy) * nxy, [&](std::size_t begin, std::size_t end) {
    std::vector<Complex> column(nz), resampled(nz);
    for (std::size_t p = begin; p < end; ++p) {
      const int sy = static_cast<int>(p / nxy), sx = static_cast<int>(p % nxy);  // shifted indices
      const int uy = unshift_xy(sy), ux = unshift_xy(sx);
      const double ky = static_cast<double>(sy - n) / n, kx = static_cast<double>(sx - n) / n;
      const double lateral = c * c * (kx * kx + ky * ky);
      for (int sz = 0; sz < nz; ++sz) column[sz] = spec[grid_.index(unshift_z(sz), uy, ux)];
      for (int sz = 0; sz < nz; ++sz) {
        const double kz = static_cast<double>(sz - m) / m;
        if (!(kz > 0)) {
          resampled[sz] = 0;
          continue;
        }
        const double kz_new = std::sqrt(lateral + kz * kz);
        // position of kz_new on the shifted grid kz = (k - M) / M
        const double pos = kz_new * m + m;
        Complex value(0, 0);
        if (pos <= nz - 1) {
          const int i0 = static_cast<int>(std::floor(pos));
          const double frac = pos - i0;
          value = column[i0] * (1 - frac);
          if (frac > 0) value += column[i0 + 1] * frac;
        }
        resampled[sz] = value * (std::abs(kz) / std::max(kz_new, 1e-6));
      }
      for (int sz = 0; sz < nz; ++sz) spec[grid_.index(unshift_z(sz), uy, ux)] = resampled[sz];
    }
  });
}

Volume FkMigration::run(const TransientCube& cube, StageTimes* times) const {
  const ConfocalGeometry g = ConfocalGeometry::of(cube, "f-k");
  if (!(g == geometry_)) throw InputError("f-k was prepared for a different geometry");
  const int m = g.nt, n = g.n;
  ComplexGrid& work = work_;
  {
    ScopedStage stage(times, "fk.amplitude_pad");
    std::fill(work.begin(), work.end(), Complex(0, 0));
    std::vector<double> weight(m);
    for (int t = 0; t < m; ++t) weight[t] = normalised_time(t, m) * normalised_time(t, m);
    for (int ix = 0; ix < n; ++ix)
      for (int iy = 0; iy < n; ++iy) {
        const float* tr = cube.transient(ix, iy);
        for (int t = 0; t < m; ++t) work[grid_.index(t, iy, ix)] = std::sqrt(std::max(0.0, tr[t] * weight[t]));
      }
  }
  {
    ScopedStage stage(times, "fk.fft_forward");
    grid_.fft.forward(work, grid_.octant());
  }
  {
    ScopedStage stage(times, "fk.stolt");
    stolt_resample(work);
  }
  {
    ScopedStage stage(times, "fk.fft_inverse");
    grid_.fft.inverse(work, grid_.octant());
  }
  Volume vol = make_volume(g);
  {
    ScopedStage stage(times, "fk.unpad_magnitude");
    for (int z = 0; z < m; ++z)
      for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) vol.at(z, iy, ix) = static_cast<float>(std::norm(work[grid_.index(z, iy, ix)]));
  }
  return vol;
}

}  // namespace nlos
