// A reconstructed hidden volume: albedo per voxel.
//
// Layout: data[(iz * ny + iy) * nx + ix], the C order of volume.npy with shape (Nz, Ny, Nx).
// z = 0 is the wall unless a depth crop moved the origin to z0_m; x and y follow the cube's
// axes (x = first index of rect_data), before any display flip.
#pragma once

#include <cstddef>
#include <vector>

namespace nlos {

struct Volume {
  int nz = 0;
  int ny = 0;
  int nx = 0;
  double voxel_z_m = 0.0;
  double voxel_y_m = 0.0;
  double voxel_x_m = 0.0;
  double z0_m = 0.0;  // depth of slice 0
  std::vector<float> data;

  Volume() = default;
  Volume(int nz, int ny, int nx);

  std::size_t index(int iz, int iy, int ix) const {
    return (static_cast<std::size_t>(iz) * ny + iy) * nx + ix;
  }
  float& at(int iz, int iy, int ix) { return data[index(iz, iy, ix)]; }
  float at(int iz, int iy, int ix) const { return data[index(iz, iy, ix)]; }
  double depth_of_slice(int iz) const { return z0_m + iz * voxel_z_m; }
};

struct VolumeStats {
  double min = 0, max = 0, mean = 0;
  int argmax_z = 0, argmax_y = 0, argmax_x = 0;
  double nonzero_fraction = 0;
};

VolumeStats compute_stats(const Volume& v);

// A run of depth slices [first, last] of a volume.
struct SliceRange {
  int first = 0, last = -1;
  int count() const { return last - first + 1; }
  bool operator==(const SliceRange&) const = default;
};

// The slices whose depth lies in [zmin_m, zmax_m] (only the geometry of `v` is used, so a
// volume still on a device can be asked); throws InputError if none does.
SliceRange slices_in_depth_range(const Volume& v, double zmin_m, double zmax_m);

// Keeps the slices whose depth lies in [zmin_m, zmax_m]; throws InputError if none does.
Volume crop_depth(const Volume& v, double zmin_m, double zmax_m);
// Keeps slices [r.first, r.last] (within the volume); a volume without voxels (one that stayed
// on a device) gets the cropped geometry only.
Volume crop_slices(const Volume& v, SliceRange r);

}  // namespace nlos
