// How well a restoration explains the photon counts it came from, pixel by pixel: the
// goodness of fit TCSPC users read first. Each restored window's transient is convolved back
// with the IRF (the deconvolution's own forward model, convolve_with_kernel), the pixel's
// background added, and the counts compared with that model m by Pearson's chi-square over
// every bin of the pixel's restored windows, divided by what it would be on average were the
// counts Poisson draws of m:
//   reduced chi2 = sum_t (counts_t - m_t)^2 / v_t  /  sum_t m_t / v_t,   v_t = max(m_t, 1).
// A bin the model expects a photon or more in adds 1 to the expectation (its Poisson
// variance is m_t), so where every bin does this is chi-square per bin; a bin of less weighs
// by its variance floored at one photon, so that one stray count in the background does not
// outweigh a whole echo, and adds its m_t. So the value is about 1 at any brightness when the
// restoration explains the counts to the photon noise (the truth's own transients give 1
// within a few sqrt(2 / bins)); well above 1 it left signal unexplained (too strong a
// regularisation, a wrong IRF); below 1 it followed some of the noise. A value near 1 says
// the restoration is as good as any other the counts allow, not that it is the truth's: what
// the IRF removes the counts cannot tell. Meaningful for photon counts only (not for scaled
// intensities).
#pragma once

#include <cstdint>

#include "core/transient_cube.hpp"
#include "deconv/irf_model.hpp"
#include "deconv/restoration.hpp"

namespace nlos {

// The floor of a bin's variance, and what a pixel's model must expect over its restored
// windows to be assessed: one photon.
inline constexpr double kFitMinCounts = 1.0;

struct TransientFit {
  double reduced_chi2 = 0;  // 0 where nothing was assessed
  double expected = 0;      // the chi-square's expectation, sum_t m_t / v_t: the effective bins
  int bins = 0;             // bins compared; 0 where the model expects under a photon in all
};

// One pixel: `restored` and `counts` over the same `n` bins; `assessed[t]` 0 leaves bin t
// out (bins of windows that were not deconvolved). The model is the restored transient
// convolved with `irf` plus `background` counts per bin.
TransientFit transient_fit(const float* restored, const float* counts, const std::uint8_t* assessed, int n,
                           const PreparedIrf& irf, double background);

// Every pixel of `r` (restored from `counts`, the cube restore_cube or a GPU restoration was
// given, with `irf`): fills PixelRestoration::fit_reduced_chi2 / fit_bins over the pixel's restored
// windows (RestorationResult::window_restored) and the result's fit summary.
void assess_restoration_fit(const TransientCube& counts, const PreparedIrf& irf, RestorationResult& r);

}  // namespace nlos
