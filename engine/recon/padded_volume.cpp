#include "recon/padded_volume.hpp"

namespace nlos {

Volume make_volume(const ConfocalGeometry& g) {
  Volume v = volume_layout(g);
  v.data.assign(static_cast<std::size_t>(v.nz) * v.ny * v.nx, 0.0f);
  return v;
}

Volume volume_layout(const ConfocalGeometry& g) {
  Volume v;
  v.nz = g.nt;
  v.ny = v.nx = g.n;
  v.voxel_z_m = g.depth_per_bin_m();
  v.voxel_y_m = v.voxel_x_m = g.scan_spacing_m();
  return v;
}

double normalised_time(int t, int m) { return m > 1 ? static_cast<double>(t) / (m - 1) : 0.0; }

}  // namespace nlos
