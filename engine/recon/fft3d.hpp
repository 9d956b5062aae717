// 3-D discrete Fourier transforms on a [z][y][x] complex grid (x fastest), built from Eigen's
// 1-D FFT (kissfft backend) applied along each axis.
//
// The reconstructions pad the data into the first octant of a grid twice its size and keep
// only the first octant of the result, so both directions take a box: the forward transform
// skips lines that are known to be zero, the inverse skips lines whose results are discarded.
// That cuts the work of a padded LCT by more than half without changing a single value.
#pragma once

#include <complex>
#include <vector>

#include "core/large_buffer.hpp"

namespace nlos {

using Complex = std::complex<double>;
using ComplexGrid = LargeVector<Complex>;

struct Box3 {
  int z, y, x;  // extents from the origin
};

class Fft3d {
 public:
  Fft3d() = default;
  Fft3d(int nz, int ny, int nx) : nz_(nz), ny_(ny), nx_(nx) {}

  int nz() const { return nz_; }
  int ny() const { return ny_; }
  int nx() const { return nx_; }
  std::size_t size() const { return static_cast<std::size_t>(nz_) * ny_ * nx_; }
  Box3 full() const { return {nz_, ny_, nx_}; }

  // In place; every non-zero input value must lie inside `nonzero`.
  void forward(ComplexGrid& data, Box3 nonzero) const;
  void forward(ComplexGrid& data) const { forward(data, full()); }
  // In place, scaled by 1/size(); only the values inside `wanted` are correct afterwards.
  void inverse(ComplexGrid& data, Box3 wanted) const;
  void inverse(ComplexGrid& data) const { inverse(data, full()); }

 private:
  int nz_ = 0, ny_ = 0, nx_ = 0;
};

}  // namespace nlos
