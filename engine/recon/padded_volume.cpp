#include "recon/padded_volume.hpp"

namespace nlos {

Volume make_volume(const ConfocalGeometry& g) {
  Volume v(g.nt, g.n, g.n);
  v.voxel_z_m = g.depth_per_bin_m();
  v.voxel_y_m = v.voxel_x_m = g.scan_spacing_m();
  return v;
}

double normalised_time(int t, int m) { return m > 1 ? static_cast<double>(t) / (m - 1) : 0.0; }

}  // namespace nlos
