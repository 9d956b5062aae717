#include "sim/confocal_forward.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/errors.hpp"
#include "core/number_text.hpp"
#include "core/parallel.hpp"

namespace nlos {

double wall_coordinate(int index, int n, double half_width) {
  return n > 1 ? -half_width + 2 * half_width * index / (n - 1) : 0.0;
}

double scan_spacing(const ScanSettings& scan) {
  return scan.n > 1 ? 2 * scan.wall_half_width_m / (scan.n - 1) : 2 * scan.wall_half_width_m;
}

double surface_sample_step(const ScanSettings& scan) {
  const double quarter_scan = scan_spacing(scan) / 4;
  switch (scan.surface_step) {
    case SurfaceStep::ScanQuarter: return quarter_scan;
    case SurfaceStep::Fixed: return scan.surface_step_m;
    case SurfaceStep::FollowBins: break;
  }
  return std::min(quarter_scan, kSpeedOfLight * scan.bin_width_s / 4);
}

void set_surface_step(const std::string& spec, const std::string& what, ScanSettings& scan) {
  if (spec == "auto") {
    scan.surface_step = SurfaceStep::FollowBins;
    return;
  }
  if (spec == "scan") {
    scan.surface_step = SurfaceStep::ScanQuarter;
    return;
  }
  const std::optional<double> mm = finite_number(spec);
  if (!mm || !(*mm > 0)) throw InputError(what + " " + spec + ": expected auto, scan or a positive step in millimetres");
  scan.surface_step = SurfaceStep::Fixed;
  scan.surface_step_m = *mm * 1e-3;
}

std::string surface_step_name(const ScanSettings& scan) {
  switch (scan.surface_step) {
    case SurfaceStep::FollowBins: return "auto";
    case SurfaceStep::ScanQuarter: return "scan";
    case SurfaceStep::Fixed: break;
  }
  std::string mm = std::to_string(scan.surface_step_m * 1e3);
  while (mm.size() > 1 && mm.back() == '0') mm.pop_back();
  if (!mm.empty() && mm.back() == '.') mm.pop_back();
  return mm;
}

TransientCube simulate_confocal(const std::vector<ScenePoint>& points, const ScanSettings& scan) {
  TransientCube cube(scan.n, scan.n, scan.nt, scan.bin_width_s, scan.wall_half_width_m);
  const std::size_t pixels = static_cast<std::size_t>(scan.n) * scan.n;
  parallel_for(pixels, [&](std::size_t begin, std::size_t end) {
    for (std::size_t pixel = begin; pixel < end; ++pixel) {
      const int ix = static_cast<int>(pixel / scan.n), iy = static_cast<int>(pixel % scan.n);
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
  });
  return cube;
}

}  // namespace nlos
