#include "recon/light_cone_transform.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "recon/lct_psf.hpp"

namespace nlos {

void LightConeTransform::prepare(const ConfocalGeometry& g, const LctSettings& s) {
  if (!(s.snr > 0) && !s.backprojection && !s.snr_by_gcv) throw InputError("--snr must be > 0");
  if (s.snr_by_gcv && s.backprojection) throw InputError("--snr auto chooses a Wiener constant: not with --backprojection");
  geometry_ = g;
  settings_ = s;
  grid_ = PaddedGrid(g);
  mtx_ = ResamplingOperator(g.nt);

  filter_ = psf_spectrum();
  work_ = grid_.zeros();
  if (s.snr_by_gcv) return;  // filter_ stays H; run() builds the filter from it
  const double inv_snr = s.backprojection ? 0.0 : 1.0 / s.snr;
  for (Complex& h : filter_) {
    const Complex conj_h = std::conj(h);
    h = s.backprojection ? conj_h : conj_h / (std::norm(h) + inv_snr);
  }
}

void LightConeTransform::load_spectrum(const TransientCube& cube, StageTimes* times) const {
  const ConfocalGeometry g = ConfocalGeometry::of(cube, "LCT");
  if (!(g == geometry_)) throw InputError("LCT was prepared for a different geometry");
  const int m = g.nt, n = g.n;
  ComplexGrid& work = work_;
  {
    ScopedStage stage(times, "lct.weight_resample_pad");
    std::fill(work.begin(), work.end(), Complex(0, 0));
    const int power = settings_.falloff == Falloff::Diffuse ? 4 : 2;
    std::vector<double> weight(m);
    for (int t = 0; t < m; ++t) weight[t] = std::pow(normalised_time(t, m), power);
    parallel_for(cube.pixel_count(), [&](std::size_t begin, std::size_t end) {
      std::vector<double> weighted(m);
      for (std::size_t p = begin; p < end; ++p) {
        const int ix = static_cast<int>(p / n), iy = static_cast<int>(p % n);
        const float* tr = cube.transient(ix, iy);
        for (int t = 0; t < m; ++t) weighted[t] = tr[t] * weight[t];
        // padded[z][y][x] with y = second and x = first index of rect_data
        mtx_.apply(weighted.data(), 1, work.data() + grid_.index(0, iy, ix), grid_.index(1, 0, 0));
      }
    });
  }
  {
    ScopedStage stage(times, "lct.fft_forward");
    grid_.fft.forward(work, grid_.octant());
  }
}

WienerGcv LightConeTransform::gcv_of_work(const ComplexGrid& psf_spectrum) const {
  // Fixed blocks merged in order: the same sums, to the last bit, on any number of threads.
  constexpr std::size_t kBlock = 1 << 16;
  const std::vector<double>& candidates = gcv_snr_candidates();
  const std::size_t blocks = (work_.size() + kBlock - 1) / kBlock;
  std::vector<GcvSums> parts(blocks, GcvSums(candidates));
  parallel_for(blocks, [&](std::size_t first, std::size_t last) {
    for (std::size_t b = first; b < last; ++b)
      for (std::size_t i = b * kBlock; i < std::min(work_.size(), (b + 1) * kBlock); ++i)
        parts[b].add(std::norm(psf_spectrum[i]), std::norm(work_[i]));
  });
  GcvSums total(candidates);
  for (const GcvSums& part : parts) total.merge(part);
  return total.finish(static_cast<double>(work_.size()));
}

WienerGcv LightConeTransform::choose_snr(const TransientCube& cube) const {
  load_spectrum(cube, nullptr);
  if (settings_.snr_by_gcv) return gcv_of_work(filter_);
  // filter_ holds G = conj(H) / (|H|^2 + 1/snr): rebuild H for the scores.
  return gcv_of_work(psf_spectrum());
}

ComplexGrid LightConeTransform::psf_spectrum() const {
  ComplexGrid h = grid_.zeros();
  write_lct_psf(geometry_.n, geometry_.nt, geometry_.wall_half_width_m / geometry_.range_m(), h.data());
  grid_.fft.forward(h);
  return h;
}

Volume LightConeTransform::run(const TransientCube& cube, StageTimes* times, WienerGcv* gcv,
                               const TransientCube* gcv_source) const {
  WienerGcv choice;
  if (settings_.snr_by_gcv && gcv_source) {
    ScopedStage stage(times, "lct.choose_snr");
    load_spectrum(*gcv_source, nullptr);
    choice = gcv_of_work(filter_);
    choice.floor_snr = settings_.snr_floor;
  }
  load_spectrum(cube, times);
  const int m = geometry_.nt, n = geometry_.n;
  ComplexGrid& work = work_;
  if (settings_.snr_by_gcv) {
    if (!gcv_source) {
      ScopedStage stage(times, "lct.choose_snr");
      choice = gcv_of_work(filter_);
      choice.floor_snr = settings_.snr_floor;
    }
    ScopedStage stage(times, "lct.filter");
    const double inv_snr = 1.0 / choice.chosen_snr();
    parallel_for(work.size(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) work[i] *= std::conj(filter_[i]) / (std::norm(filter_[i]) + inv_snr);
    });
    if (gcv) *gcv = std::move(choice);
  } else {
    ScopedStage stage(times, "lct.filter");
    parallel_for(work.size(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) work[i] *= filter_[i];
    });
  }
  {
    ScopedStage stage(times, "lct.fft_inverse");
    grid_.fft.inverse(work, grid_.octant());
  }
  Volume vol = make_volume(geometry_);
  {
    ScopedStage stage(times, "lct.unpad_resample_clamp");
    // mtx is real, so Re(mtx^T v) = mtx^T Re(v): resample the real part only.
    parallel_for(static_cast<std::size_t>(n) * n, [&](std::size_t begin, std::size_t end) {
      std::vector<double> column(m), resampled(m);
      for (std::size_t p = begin; p < end; ++p) {
        const int iy = static_cast<int>(p / n), ix = static_cast<int>(p % n);
        for (int z = 0; z < m; ++z) column[z] = work[grid_.index(z, iy, ix)].real();
        mtx_.apply_transpose(column.data(), 1, resampled.data(), 1);
        for (int z = 0; z < m; ++z) vol.at(z, iy, ix) = static_cast<float>(std::max(resampled[z], 0.0));
      }
    });
  }
  return vol;
}

}  // namespace nlos
