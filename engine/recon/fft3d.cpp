#include "recon/fft3d.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>

#include "core/parallel.hpp"

namespace nlos {
namespace {

// Lines whose first elements are adjacent in memory are processed in tiles, so that the
// strided gathers along y and z read whole cache lines instead of one element each.
constexpr int kTile = 8;

enum class Direction { Forward, Inverse };

struct LineSet {
  int length;               // elements per line
  std::size_t stride;       // distance between consecutive elements of a line
  int n_outer;              // lines are (outer, inner) pairs ...
  std::size_t outer_step;   // ... starting at outer * outer_step + inner * inner_step
  int n_inner;
  std::size_t inner_step;
};

void transform_lines(ComplexGrid& data, const LineSet& s, Direction dir) {
  if (s.n_outer <= 0 || s.n_inner <= 0 || s.length <= 1) return;
  const int tile = s.inner_step == 1 ? kTile : 1;
  const int tiles_per_outer = (s.n_inner + tile - 1) / tile;
  const std::size_t jobs = static_cast<std::size_t>(s.n_outer) * tiles_per_outer;
  const std::size_t n = static_cast<std::size_t>(s.length);
  parallel_for(jobs, [&](std::size_t begin, std::size_t end) {
    Eigen::FFT<double> fft;
    std::vector<Complex> lines(n * tile), out(n);
    for (std::size_t job = begin; job < end; ++job) {
      const std::size_t outer = job / tiles_per_outer;
      const int inner0 = static_cast<int>(job % tiles_per_outer) * tile;
      const int width = std::min(tile, s.n_inner - inner0);
      Complex* base = data.data() + outer * s.outer_step + inner0 * s.inner_step;
      for (std::size_t k = 0; k < n; ++k)
        for (int w = 0; w < width; ++w) lines[w * n + k] = base[k * s.stride + w];
      for (int w = 0; w < width; ++w) {
        Complex* line = lines.data() + w * n;
        if (dir == Direction::Forward) fft.fwd(out.data(), line, static_cast<Eigen::Index>(n));
        else fft.inv(out.data(), line, static_cast<Eigen::Index>(n));  // scaled by 1/n
        std::copy(out.begin(), out.end(), line);
      }
      for (std::size_t k = 0; k < n; ++k)
        for (int w = 0; w < width; ++w) base[k * s.stride + w] = lines[w * n + k];
    }
  });
}

}  // namespace

void Fft3d::forward(ComplexGrid& data, Box3 box) const {
  const std::size_t plane = static_cast<std::size_t>(ny_) * nx_, row = nx_;
  // x: only rows inside the box carry data; y: only planes inside the box; z: everything.
  transform_lines(data, {nx_, 1, box.z, plane, box.y, row}, Direction::Forward);
  transform_lines(data, {ny_, row, box.z, plane, nx_, 1}, Direction::Forward);
  transform_lines(data, {nz_, plane, ny_, row, nx_, 1}, Direction::Forward);
}

void Fft3d::inverse(ComplexGrid& data, Box3 box) const {
  const std::size_t plane = static_cast<std::size_t>(ny_) * nx_, row = nx_;
  // z: everything; y: only planes that are kept; x: only rows that are kept.
  transform_lines(data, {nz_, plane, ny_, row, nx_, 1}, Direction::Inverse);
  transform_lines(data, {ny_, row, box.z, plane, nx_, 1}, Direction::Inverse);
  transform_lines(data, {nx_, 1, box.z, plane, box.y, row}, Direction::Inverse);
}

}  // namespace nlos
