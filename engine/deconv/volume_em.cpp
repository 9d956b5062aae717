#include "deconv/volume_em.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "deconv/convolution_model.hpp"
#include "recon/geometry.hpp"
#include "recon/light_cone_model.hpp"

namespace nlos {
namespace {

// F = IRF (*)_t A and its transpose, both restricted to the span's bins.
class BlurredLightConeModel {
 public:
  // EM needs F >= 0: an IRF's taps below zero (noise left after its background was removed)
  // are clipped, and the rest renormalised to unit sum.
  BlurredLightConeModel(const LightConeModel& cone, const PreparedIrf& irf, TemporalWindow span)
      : cone_(cone), h_(irf.h), origin_(irf.origin), first_(span.start), end_(span.start + span.length) {
    double sum = 0;
    for (double& x : h_) sum += (x = std::max(x, 0.0));
    if (sum > 0) for (double& x : h_) x /= sum;
  }

  void forward(const std::vector<double>& volume, std::vector<double>& out) const {
    cone_.forward(volume, out);
    for_each_transient(out, [&](double* tr, std::vector<double>& scratch) {
      convolve_with_kernel(h_, origin_, tr, cone_.bins(), scratch.data());
      std::copy(scratch.begin(), scratch.end(), tr);
      keep_span(tr);
    });
  }
  // `residual` is consumed (blurred in place).
  void adjoint(std::vector<double>& residual, std::vector<double>& volume) const {
    const int m = cone_.bins(), taps = static_cast<int>(h_.size());
    for_each_transient(residual, [&](double* tr, std::vector<double>& scratch) {
      keep_span(tr);
      // The transpose of out[i + k - origin] += y[i] h[k]: y'[i] = sum_k h[k] r[i + k - origin].
      for (int i = 0; i < m; ++i) {
        double acc = 0;
        const int k_lo = std::max(0, origin_ - i), k_hi = std::min(taps, m - i + origin_);
        for (int k = k_lo; k < k_hi; ++k) acc += h_[k] * tr[i + k - origin_];
        scratch[i] = acc;
      }
      std::copy(scratch.begin(), scratch.end(), tr);
    });
    cone_.adjoint(residual, volume);
  }

 private:
  const LightConeModel& cone_;
  std::vector<double> h_;
  int origin_;
  int first_, end_;

  void keep_span(double* tr) const {
    std::fill(tr, tr + first_, 0.0);
    std::fill(tr + end_, tr + cone_.bins(), 0.0);
  }
  template <class Visit>
  void for_each_transient(std::vector<double>& cube, Visit&& visit) const {
    const std::size_t pixels = static_cast<std::size_t>(cone_.scan_points()) * cone_.scan_points();
    parallel_for(pixels, [&](std::size_t begin, std::size_t end) {
      std::vector<double> scratch(cone_.bins());
      for (std::size_t p = begin; p < end; ++p) visit(cube.data() + p * cone_.bins(), scratch);
    });
  }
};

}  // namespace

VolumeEmResult volume_em(const TransientCube& counts, const std::vector<double>& background, TemporalWindow span,
                         const PreparedIrf& irf, const VolumeEmSettings& s, const IterationProgressFn& progress) {
  if (s.max_iterations < 1) throw InputError("volume EM: --em-iterations must be at least 1");
  if (!(s.tolerance >= 0)) throw InputError("volume EM: the tolerance must be >= 0");
  if (!(s.support_fraction >= 0 && s.support_fraction < 1)) throw InputError("volume EM: --em-support must lie in [0, 1)");
  const ConfocalGeometry geometry = ConfocalGeometry::of(counts, "volume EM");
  if (background.size() != counts.pixel_count())
    throw InputError("volume EM: " + std::to_string(background.size()) + " backgrounds for " +
                     std::to_string(counts.pixel_count()) + " pixels");
  if (span.start < 0 || span.length < 1 || span.start + span.length > counts.nt)
    throw InputError("volume EM: the span lies outside the capture's " + std::to_string(counts.nt) + " bins");
  if (irf.h.empty()) throw InputError("volume EM needs an IRF");

  const int m = counts.nt, end = span.start + span.length;
  const LightConeModel cone(geometry, s.falloff);
  const BlurredLightConeModel model(cone, irf, span);
  const std::size_t voxels = cone.volume_size(), cells = counts.pixel_count() * static_cast<std::size_t>(m);
  const std::size_t slice = static_cast<std::size_t>(geometry.n) * geometry.n;

  // Sensitivity F^T 1 and the support it allows.
  std::vector<double> work(cells, 1.0), sensitivity;
  model.adjoint(work, sensitivity);
  std::vector<double> depth_max(m, 0.0);
  for (std::size_t v = 0; v < voxels; ++v) depth_max[v / slice] = std::max(depth_max[v / slice], sensitivity[v]);
  std::vector<std::uint8_t> support(voxels, 0);
  for (std::size_t v = 0; v < voxels; ++v) {
    const int z = static_cast<int>(v / slice);
    support[v] = z >= span.start && z < end && depth_max[z] > 0 && sensitivity[v] > s.support_fraction * depth_max[z];
  }

  // Start flat over the support, scaled so that the model holds the span's signal photons.
  double signal = 0;
  for (std::size_t p = 0; p < counts.pixel_count(); ++p)
    for (int t = span.start; t < end; ++t) signal += counts.counts[p * m + t] - background[p];
  VolumeEmResult r;
  r.volume.assign(voxels, 0.0);
  for (std::size_t v = 0; v < voxels; ++v) r.volume[v] = support[v] ? 1.0 : 0.0;
  std::vector<double> predicted;
  model.forward(r.volume, predicted);
  double modelled = 0;
  for (double x : predicted) modelled += x;
  if (!(modelled > 0)) throw InputError("volume EM: no voxel of the span is seen by the scan");
  const double start = std::max(signal, 1.0) / modelled;
  for (double& x : r.volume) x *= start;

  // mu = F rho + b over the span; returns the log-likelihood and leaves y / mu in `ratio`.
  auto likelihood_and_ratio = [&](std::vector<double>& ratio) {
    model.forward(r.volume, predicted);
    ratio.assign(cells, 0.0);
    std::vector<double> parts(counts.pixel_count(), 0.0);
    parallel_for(counts.pixel_count(), [&](std::size_t begin, std::size_t stop) {
      for (std::size_t p = begin; p < stop; ++p) {
        const double b = std::max(background[p], 1e-6);  // a zero background would let mu reach 0
        double ll = 0;
        for (int t = span.start; t < end; ++t) {
          const std::size_t i = p * m + t;
          const double mu = predicted[i] + b, y = counts.counts[i];
          ratio[i] = y / mu;
          ll += y * std::log(mu) - mu;
        }
        parts[p] = ll;
      }
    });
    double total = 0;
    for (double x : parts) total += x;  // in pixel order: the same sum on any number of threads
    return total;
  };

  std::vector<double> back;
  double first_gain = 0;
  r.log_likelihood.push_back(likelihood_and_ratio(work));
  for (r.iterations = 1; r.iterations <= s.max_iterations; ++r.iterations) {
    model.adjoint(work, back);
    parallel_for(voxels, [&](std::size_t begin, std::size_t stop) {
      for (std::size_t v = begin; v < stop; ++v) r.volume[v] = support[v] ? r.volume[v] * back[v] / sensitivity[v] : 0.0;
    });
    r.log_likelihood.push_back(likelihood_and_ratio(work));
    if (progress) progress(r.iterations, s.max_iterations);
    const double gain = r.log_likelihood.back() - r.log_likelihood[r.log_likelihood.size() - 2];
    if (r.iterations == 1) first_gain = gain;
    if (r.iterations > 1 && first_gain > 0 && gain < s.tolerance * first_gain) {
      r.converged = true;
      break;
    }
  }
  r.iterations = std::min(r.iterations, s.max_iterations);
  cone.forward(r.volume, r.transients);
  for (std::size_t p = 0; p < counts.pixel_count(); ++p) {
    double* tr = r.transients.data() + p * m;
    for (int t = 0; t < m; ++t)
      if (t < span.start || t >= end) tr[t] = 0;
      else tr[t] = std::max(0.0, tr[t]);
  }
  return r;
}

}  // namespace nlos
