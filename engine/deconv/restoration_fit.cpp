#include "deconv/restoration_fit.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/parallel.hpp"
#include "deconv/convolution_model.hpp"

namespace nlos {

TransientFit transient_fit(const float* restored, const float* counts, const std::uint8_t* assessed, int n,
                           const PreparedIrf& irf, double background) {
  std::vector<double> x(restored, restored + n), model(n);
  convolve_with_kernel(irf.h, irf.origin, x.data(), n, model.data());
  double chi2 = 0, expected = 0, light = 0;
  int bins = 0;
  for (int t = 0; t < n; ++t) {
    if (!assessed[t]) continue;
    const double m = std::max(0.0, model[t] + background);
    const double v = std::max(m, kFitMinCounts);
    const double d = counts[t] - m;
    chi2 += d * d / v;
    expected += m / v;
    light += m;
    ++bins;
  }
  TransientFit fit;
  if (bins == 0 || light < kFitMinCounts) return fit;
  fit.reduced_chi2 = chi2 / expected;
  fit.expected = expected;
  fit.bins = bins;
  return fit;
}

namespace {

// The q-quantile (0 <= q <= 1) of `v` by the nearest rank; `v` is reordered.
double quantile(std::vector<double>& v, double q) {
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

void assess_restoration_fit(const TransientCube& counts, const PreparedIrf& irf, RestorationResult& r) {
  const std::size_t pixels = r.pixels.size();
  const int nt = counts.nt;
  // A result without its restored cube or window marks is a caller's bug (a backend that
  // dropped the cube before the fit), not bad input.
  if (r.cube.counts.size() != counts.counts.size() || pixels != counts.pixel_count() ||
      r.window_restored.size() != r.windows.size() * pixels)
    throw std::logic_error("assess_restoration_fit: the restoration does not hold its restored cube and window marks");
  parallel_for(pixels, [&](std::size_t begin, std::size_t end) {
    // The whole transient is convolved, so that light restored near a window's edge lands where
    // the capture saw it; only the restored windows' bins are compared.
    std::vector<float> restored(nt);
    std::vector<std::uint8_t> assessed(nt);
    for (std::size_t p = begin; p < end; ++p) {
      std::fill(restored.begin(), restored.end(), 0.0f);
      std::fill(assessed.begin(), assessed.end(), 0);
      bool any = false;
      for (std::size_t k = 0; k < r.windows.size(); ++k) {
        if (!r.window_restored[k * pixels + p]) continue;
        const TemporalWindow& w = r.windows[k];
        const float* from = r.cube.counts.data() + p * nt;
        std::copy(from + w.start, from + w.start + w.length, restored.begin() + w.start);
        std::fill(assessed.begin() + w.start, assessed.begin() + w.start + w.length, 1);
        any = true;
      }
      PixelRestoration& st = r.pixels[p];
      st.fit_reduced_chi2 = 0;
      st.fit_bins = 0;
      if (!any) continue;
      const TransientFit fit =
          transient_fit(restored.data(), counts.counts.data() + p * nt, assessed.data(), nt, irf, st.background);
      st.fit_reduced_chi2 = static_cast<float>(fit.reduced_chi2);
      st.fit_bins = fit.bins;
    }
  });
  std::vector<double> chi2;
  for (const PixelRestoration& st : r.pixels)
    if (st.fit_bins > 0) chi2.push_back(st.fit_reduced_chi2);
  r.fit_assessed = static_cast<int>(chi2.size());
  r.fit_reduced_chi2_p10 = r.fit_reduced_chi2_median = r.fit_reduced_chi2_p90 = 0;
  if (chi2.empty()) return;
  r.fit_reduced_chi2_p10 = quantile(chi2, 0.1);
  r.fit_reduced_chi2_median = quantile(chi2, 0.5);
  r.fit_reduced_chi2_p90 = quantile(chi2, 0.9);
}

}  // namespace nlos
