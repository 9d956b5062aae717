// The confocal forward model (algorithms.md §1), noise-free: each hidden point p with albedo
// rho adds rho / r^4 (diffuse) or rho / r^2 (retroreflective) to bin floor(2r / (c dt)) of the
// transient at every wall point q, r = |p - q|. The wall grid is x_i = -w + 2w i / (N - 1) on
// both axes, the same grid the reconstructions assume. Occlusion and multi-bounce are ignored.
// The pixels are computed in parallel, each by one thread over the points in order, so the
// cube does not depend on the thread count.
#pragma once

#include <string>
#include <vector>

#include "core/radiometry.hpp"
#include "core/transient_cube.hpp"

namespace nlos {

struct ScenePoint {
  double x = 0, y = 0, z = 0;  // metres; z > 0 is the distance from the wall
  double albedo = 1;
};

// How finely the simulator samples a surface into points. A point lands in one bin, so on a
// surface seen obliquely samples a few millimetres apart fall bins apart and the transient of a
// continuous surface comes out as a comb: at a quarter of a 3.2 cm scan step, 8 mm, the tilted
// K's transients lie 14 % (relative L2) from the finely sampled ones, and their peaks 1.1 bins.
enum class SurfaceStep {
  FollowBins,   // the finer of a quarter of the scan step and c dt / 4 (the default)
  ScanQuarter,  // a quarter of the scan step, the simulator before the step followed the bins
  Fixed,        // surface_step_m
};

struct ScanSettings {
  int n = 32;
  int nt = 512;
  double bin_width_s = 16e-12;
  double wall_half_width_m = 0.5;
  Falloff falloff = Falloff::Diffuse;
  SurfaceStep surface_step = SurfaceStep::FollowBins;
  double surface_step_m = 0;  // with SurfaceStep::Fixed
};

double scan_spacing(const ScanSettings& scan);  // metres between neighbouring scan points
// The distance between neighbouring surface samples: c dt / 4 keeps two samples a bin where
// the surface runs along the line of sight (one sample moves r by at most its step, the round
// trip by twice that), so each bin's light is an average, not a count of samples.
double surface_sample_step(const ScanSettings& scan);
// Reads "auto" (SurfaceStep::FollowBins), "scan" (ScanQuarter) or a step in millimetres into
// `scan`; `what` names the setting in the error (throws InputError).
void set_surface_step(const std::string& spec, const std::string& what, ScanSettings& scan);
// How a capture's surfaces were sampled, for reports: "auto", "scan" or the millimetres.
std::string surface_step_name(const ScanSettings& scan);

double wall_coordinate(int index, int n, double half_width);
TransientCube simulate_confocal(const std::vector<ScenePoint>& points, const ScanSettings& scan);

}  // namespace nlos
