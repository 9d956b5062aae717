#include "sim/confocal_forward.hpp"

#include <cmath>

#include "core/constants.hpp"

namespace nlos {

double wall_coordinate(int index, int n, double half_width) {
  return n > 1 ? -half_width + 2 * half_width * index / (n - 1) : 0.0;
}

TransientCube simulate_confocal(const std::vector<ScenePoint>& points, const ScanSettings& scan) {
  TransientCube cube(scan.n, scan.n, scan.nt, scan.bin_width_s, scan.wall_half_width_m);
  for (int ix = 0; ix < scan.n; ++ix)
    for (int iy = 0; iy < scan.n; ++iy) {
      const double qx = wall_coordinate(ix, scan.n, scan.wall_half_width_m);
      const double qy = wall_coordinate(iy, scan.n, scan.wall_half_width_m);
      for (const ScenePoint& p : points) {
        const double r = std::sqrt((p.x - qx) * (p.x - qx) + (p.y - qy) * (p.y - qy) + p.z * p.z);
        const long bin = static_cast<long>(std::floor(2 * r / (kSpeedOfLight * scan.bin_width_s)));
        if (bin < 0 || bin >= scan.nt || r <= 0) continue;
        const double falloff = scan.falloff == Falloff::Diffuse ? r * r * r * r : r * r;
        cube.at(ix, iy, static_cast<int>(bin)) += static_cast<float>(p.albedo / falloff);
      }
    }
  return cube;
}

}  // namespace nlos
