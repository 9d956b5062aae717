// The 2M x 2N x 2N complex work grid shared by LCT and f-k: data go into the first octant,
// results come out of it.
#pragma once

#include <vector>

#include "core/volume.hpp"
#include "recon/fft3d.hpp"
#include "recon/geometry.hpp"

namespace nlos {

struct PaddedGrid {
  int m = 0, n = 0;  // unpadded time bins and scan points per side
  Fft3d fft;
  explicit PaddedGrid(const ConfocalGeometry& g = {}) : m(g.nt), n(g.n), fft(2 * g.nt, 2 * g.n, 2 * g.n) {}
  std::size_t index(int z, int y, int x) const {
    return (static_cast<std::size_t>(z) * 2 * n + y) * 2 * n + x;
  }
  Box3 octant() const { return {m, n, n}; }
  ComplexGrid zeros() const { return ComplexGrid(fft.size(), Complex(0, 0)); }
};

// A volume on the unpadded grid with the voxel sizes of `g`.
Volume make_volume(const ConfocalGeometry& g);
// The same geometry without voxels: the volume of a reconstruction that stayed on a device.
Volume volume_layout(const ConfocalGeometry& g);

// Normalised time coordinate of bin t: s(t) = t / (M - 1), the reference's linspace(0, 1, M).
double normalised_time(int t, int m);

}  // namespace nlos
