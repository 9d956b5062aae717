// The confocal forward model (algorithms.md §1), noise-free: each hidden point p with albedo
// rho adds rho / r^4 (diffuse) or rho / r^2 (retroreflective) to bin floor(2r / (c dt)) of the
// transient at every wall point q, r = |p - q|. The wall grid is x_i = -w + 2w i / (N - 1) on
// both axes, the same grid the reconstructions assume. Occlusion and multi-bounce are ignored.
#pragma once

#include <vector>

#include "core/radiometry.hpp"
#include "core/transient_cube.hpp"

namespace nlos {

struct ScenePoint {
  double x = 0, y = 0, z = 0;  // metres; z > 0 is the distance from the wall
  double albedo = 1;
};

struct ScanSettings {
  int n = 32;
  int nt = 512;
  double bin_width_s = 16e-12;
  double wall_half_width_m = 0.5;
  Falloff falloff = Falloff::Diffuse;
};

double wall_coordinate(int index, int n, double half_width);
TransientCube simulate_confocal(const std::vector<ScenePoint>& points, const ScanSettings& scan);

}  // namespace nlos
