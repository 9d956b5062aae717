// The f-k migration dataset (Lindell et al., SIGGRAPH 2019): `meas` N x N x T, time last,
// 32 ps bins, and a separate tof.mat whose `tofgrid` gives, per scan point, the delay in
// picoseconds between the laser leaving the device and reaching the wall.
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "io/capture_reader.hpp"
#include "io/mat_file.hpp"

namespace nlos {
namespace {

constexpr double kFkNativeBinPs = 32.0;
// The dataset's scenes were scanned over a 2 m x 2 m wall; its scripts pass that size in.
constexpr double kFkDefaultHalfWidthM = 1.0;

std::vector<double> read_tofgrid(const MatFile& mat, int nx, int ny) {
  const NumericArray tof = mat.read("tofgrid");
  const auto dims = tof.squeezed_dims();
  if (tof.numel() != static_cast<std::size_t>(nx) * ny) {
    std::ostringstream msg;
    msg << mat.path() << ": 'tofgrid' has " << tof.numel() << " entries, the capture has "
        << nx << " x " << ny << " scan points";
    throw InputError(msg.str());
  }
  (void)dims;
  std::vector<double> grid(static_cast<std::size_t>(nx) * ny);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const double v = tof.values[ix + static_cast<std::size_t>(nx) * iy];
      if (!std::isfinite(v)) throw InputError(mat.path() + ": 'tofgrid' holds NaN or Inf");
      grid[static_cast<std::size_t>(ix) * ny + iy] = v;
    }
  return grid;
}

}  // namespace

Capture read_fk_capture(const std::string& path, const CaptureReadOptions& options) {
  MatFile mat(path);
  const NumericArray meas = mat.read("meas");
  if (meas.dims.size() != 3) {
    std::ostringstream msg;
    msg << path << ": variable 'meas' has rank " << meas.dims.size() << ", expected N x N x T";
    throw InputError(msg.str());
  }
  Capture capture;
  double half_width = kFkDefaultHalfWidthM;
  if (options.wall_half_width_m) {
    half_width = *options.wall_half_width_m;
  } else if (mat.has("width")) {
    half_width = mat.read_scalar("width");
  } else {
    capture.notes.push_back("wall half-width: f-k dataset default 1.0 m (2 m wall); set --wall-width otherwise");
  }
  const double bin_ps = options.bin_width_ps.value_or(kFkNativeBinPs);
  const int nx = static_cast<int>(meas.dims[0]), ny = static_cast<int>(meas.dims[1]);
  const int nt = static_cast<int>(meas.dims[2]);
  capture.cube = TransientCube(nx, ny, nt, bin_ps * 1e-12, half_width);
  for (int t = 0; t < nt; ++t)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix)
        capture.cube.at(ix, iy, t) = static_cast<float>(
            meas.values[ix + static_cast<std::size_t>(nx) * (iy + static_cast<std::size_t>(ny) * t)]);

  if (!options.tof_path.empty()) {
    MatFile tof(options.tof_path);
    capture.tof_grid_ps = read_tofgrid(tof, nx, ny);
  } else if (mat.has("tofgrid")) {
    capture.tof_grid_ps = read_tofgrid(mat, nx, ny);
  } else {
    capture.notes.push_back("no --tof given: transients are taken as already aligned to the wall");
  }
  return capture;
}

}  // namespace nlos
