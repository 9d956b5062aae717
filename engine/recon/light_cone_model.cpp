#include "recon/light_cone_model.hpp"

#include <cmath>

#include "core/parallel.hpp"
#include "recon/lct_psf.hpp"

namespace nlos {

LightConeModel::LightConeModel(const ConfocalGeometry& g, Falloff falloff)
    : n_(g.n), m_(g.nt), grid_(g), mtx_(g.nt), inverse_weight_(g.nt, 0.0) {
  psf_spectrum_ = grid_.zeros();
  write_lct_psf(n_, m_, g.wall_half_width_m / g.range_m(), psf_spectrum_.data());
  grid_.fft.forward(psf_spectrum_);
  work_ = grid_.zeros();
  const int power = falloff == Falloff::Diffuse ? 4 : 2;
  for (int t = 1; t < m_; ++t) inverse_weight_[t] = 1.0 / std::pow(normalised_time(t, m_), power);
}

void LightConeModel::convolve_columns(bool conjugate) const {
  grid_.fft.forward(work_, grid_.octant());
  parallel_for(work_.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      work_[i] *= conjugate ? std::conj(psf_spectrum_[i]) : psf_spectrum_[i];
  });
  grid_.fft.inverse(work_, grid_.octant());
}

std::size_t LightConeModel::first_element(Layout layout, int y, int x) const {
  return layout == Layout::Volume ? static_cast<std::size_t>(y) * n_ + x : (static_cast<std::size_t>(x) * n_ + y) * m_;
}

void LightConeModel::load_columns(const std::vector<double>& from, Layout layout, bool weighted) const {
  const std::size_t stride = layout == Layout::Volume ? static_cast<std::size_t>(n_) * n_ : 1;
  std::fill(work_.begin(), work_.end(), Complex(0, 0));
  parallel_for(static_cast<std::size_t>(n_) * n_, [&](std::size_t begin, std::size_t end) {
    std::vector<double> column(m_);
    for (std::size_t c = begin; c < end; ++c) {
      const int y = static_cast<int>(c / n_), x = static_cast<int>(c % n_);
      const double* in = from.data() + first_element(layout, y, x);
      for (int i = 0; i < m_; ++i) column[i] = in[i * stride] * (weighted ? inverse_weight_[i] : 1.0);
      mtx_.apply(column.data(), 1, work_.data() + grid_.index(0, y, x), grid_.index(1, 0, 0));
    }
  });
}

void LightConeModel::store_columns(std::vector<double>& to, Layout layout, bool weighted) const {
  const std::size_t stride = layout == Layout::Volume ? static_cast<std::size_t>(n_) * n_ : 1;
  to.assign(volume_size(), 0.0);
  parallel_for(static_cast<std::size_t>(n_) * n_, [&](std::size_t begin, std::size_t end) {
    std::vector<double> column(m_), resampled(m_);
    for (std::size_t c = begin; c < end; ++c) {
      const int y = static_cast<int>(c / n_), x = static_cast<int>(c % n_);
      for (int v = 0; v < m_; ++v) column[v] = work_[grid_.index(v, y, x)].real();
      mtx_.apply_transpose(column.data(), 1, resampled.data(), 1);
      double* out = to.data() + first_element(layout, y, x);
      for (int i = 0; i < m_; ++i) out[i * stride] = resampled[i] * (weighted ? inverse_weight_[i] : 1.0);
    }
  });
}

void LightConeModel::forward(const std::vector<double>& volume, std::vector<double>& transients) const {
  load_columns(volume, Layout::Volume, false);
  convolve_columns(false);
  store_columns(transients, Layout::Transients, true);
}

void LightConeModel::adjoint(const std::vector<double>& transients, std::vector<double>& volume) const {
  load_columns(transients, Layout::Transients, true);
  // The transpose of a linear convolution kept to the first octant is the correlation with
  // the same kernel kept there: conj(H) in the Fourier domain on the same padded grid.
  convolve_columns(true);
  store_columns(volume, Layout::Volume, false);
}

}  // namespace nlos
