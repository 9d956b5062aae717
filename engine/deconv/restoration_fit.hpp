// How well a restoration explains the photon counts it came from, pixel by pixel: the
// goodness of fit TCSPC users read first. Each restored window's transient is convolved back
// with the IRF (the deconvolution's own forward model, convolve_with_kernel), the pixel's
// background added, and the counts compared with that model by Pearson's chi-square,
//   chi2 per bin = (1 / N) sum_t (counts_t - model_t)^2 / max(model_t, 1),
// over the N bins of the pixel's restored windows where the counts, averaged over +-3 bins,
// hold at least one photon a bin (below that the Poisson variance is too small to weigh a
// bin by, and one stray count would outweigh a whole echo; the floor of 1 on the variance
// keeps a bin the model leaves empty finite, and large). For Poisson counts a transient that
// explains them to the photon noise gives about 1 (the truth's own transients give 1 within
// a few sqrt(2 / N)); well above 1 the restoration left signal unexplained (too strong a
// regularisation, a wrong IRF); well below 1 it fitted some of the noise. A value near 1 says
// the restoration is as good as any other the counts allow, not that it is the truth's: what
// the IRF removes the counts cannot tell. Meaningful for photon counts only (not for scaled
// intensities).
#pragma once

#include <cstdint>

#include "core/transient_cube.hpp"
#include "deconv/irf_model.hpp"
#include "deconv/restoration.hpp"

namespace nlos {

// Bins whose counts average fewer photons than this over +-kFitLocalMeanHalfWidth bins are
// left out of a pixel's chi-square; no bin's variance is taken below it.
inline constexpr double kFitMinCounts = 1.0;
inline constexpr int kFitLocalMeanHalfWidth = 3;

struct TransientFit {
  double chi2_per_bin = 0;  // 0 where no bin was assessed
  int bins = 0;             // the N above
};

// One pixel: `restored` and `counts` over the same `n` bins; `assessed[t]` 0 leaves bin t
// out (bins of windows that were not deconvolved). The model is the restored transient
// convolved with `irf` plus `background` counts per bin.
TransientFit transient_fit(const float* restored, const float* counts, const std::uint8_t* assessed, int n,
                           const PreparedIrf& irf, double background);

// Every pixel of `r` (restored from `counts`, the cube restore_cube or a GPU restoration was
// given, with `irf`): fills PixelRestoration::fit_chi2 / fit_bins over the pixel's restored
// windows (RestorationResult::pixels' restored_windows) and the result's fit summary.
void assess_restoration_fit(const TransientCube& counts, const PreparedIrf& irf, RestorationResult& r);

}  // namespace nlos
