#include "core/volume.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"

namespace nlos {

Volume::Volume(int nz_, int ny_, int nx_)
    : nz(nz_), ny(ny_), nx(nx_), data(static_cast<std::size_t>(nz_) * ny_ * nx_, 0.0f) {}

VolumeStats compute_stats(const Volume& v) {
  VolumeStats s;
  if (v.data.empty()) return s;
  s.min = s.max = v.data[0];
  std::size_t arg = 0, nonzero = 0;
  double sum = 0;
  for (std::size_t i = 0; i < v.data.size(); ++i) {
    const double x = v.data[i];
    sum += x;
    if (x != 0.0) ++nonzero;
    if (x < s.min) s.min = x;
    if (x > s.max) { s.max = x; arg = i; }
  }
  s.mean = sum / v.data.size();
  s.nonzero_fraction = static_cast<double>(nonzero) / v.data.size();
  s.argmax_x = static_cast<int>(arg % v.nx);
  s.argmax_y = static_cast<int>((arg / v.nx) % v.ny);
  s.argmax_z = static_cast<int>(arg / (static_cast<std::size_t>(v.nx) * v.ny));
  return s;
}

SliceRange slices_in_depth_range(const Volume& v, double zmin_m, double zmax_m) {
  if (zmin_m > zmax_m) {
    std::ostringstream msg;
    msg << "depth crop: --zmin " << zmin_m << " is beyond --zmax " << zmax_m;
    throw InputError(msg.str());
  }
  // A slice is kept when its depth lies inside the closed interval (half a voxel of slack
  // keeps a bound that falls exactly on a slice from being lost to rounding).
  const double eps = 1e-9 * v.voxel_z_m;
  SliceRange r;
  r.first = std::max(0, static_cast<int>(std::ceil((zmin_m - v.z0_m) / v.voxel_z_m - eps)));
  r.last = std::min(v.nz - 1, static_cast<int>(std::floor((zmax_m - v.z0_m) / v.voxel_z_m + eps)));
  if (r.first > r.last) {
    std::ostringstream msg;
    msg << "depth crop [" << zmin_m << ", " << zmax_m << "] m holds no slice of the volume (it spans "
        << v.z0_m << " to " << v.depth_of_slice(v.nz - 1) << " m)";
    throw InputError(msg.str());
  }
  return r;
}

Volume crop_depth(const Volume& v, double zmin_m, double zmax_m) {
  return crop_slices(v, slices_in_depth_range(v, zmin_m, zmax_m));
}

Volume crop_slices(const Volume& v, SliceRange r) {
  Volume out;
  out.nz = r.count();
  out.ny = v.ny;
  out.nx = v.nx;
  out.voxel_z_m = v.voxel_z_m;
  out.voxel_y_m = v.voxel_y_m;
  out.voxel_x_m = v.voxel_x_m;
  out.z0_m = v.depth_of_slice(r.first);
  if (v.data.empty()) return out;
  const std::size_t slice = static_cast<std::size_t>(v.ny) * v.nx;
  out.data.assign(v.data.begin() + r.first * slice, v.data.begin() + (r.last + 1) * slice);
  return out;
}

}  // namespace nlos
