// How SBL's restored window is rendered from the posterior mean mu, the way a CLEAN image in
// radio astronomy is rendered from its components: the components convolved with a restoring
// beam, plus the residual.
//
// * The residual (SblSettings::keep_residual). The sparse prior keeps the returns that stand
//   above the noise and prunes the rest, but on an extended surface much of the rest is light:
//   the low, dense tail of returns from the surface's far parts, a fraction of a count per bin
//   over a hundred bins, which LCT needs to place those parts. Behind a 36 ps SPAD IRF the
//   posterior mean of a photon-starved letter keeps about a third of its counts above
//   background. So tau - K mu is added back, low-passed by a Gaussian of the IRF's width
//   (structure finer than the IRF in what the model did not explain is noise). A window with
//   no detectable echo has mu = 0: its restoration is its counts so smoothed.
// * The restoring beam (SblSettings::restoring_beam_bins). mu puts each return on whole bins,
//   and with a few counts a bin the noise decides which of two neighbouring bins takes a
//   return that arrived between them; behind an IRF a few bins wide that snapping is the
//   restoration's largest error (README). mu is therefore convolved with a Gaussian of about
//   a bin, never wider than the IRF's own standard deviation, so the restoration is never
//   blurrier than the capture.
#pragma once

#include "deconv/convolution_model.hpp"

namespace nlos {

// The residual Gaussian's standard deviation in bins: the IRF's (FWHM / 2.355), at least 2
// bins. The floor was chosen on the measured-IRF scenes of the evaluation (README): a 1-bin
// Gaussian leaves a photon-starved residual too noisy to help LCT.
double residual_smoothing_bins(double irf_fwhm_bins);

// The restoring beam's standard deviation in bins: the requested one, at most the IRF's
// (FWHM / 2.355); 0 leaves mu as it is.
double restoring_beam_bins(double requested_bins, double irf_fwhm_bins);

// The taps on each side of a Gaussian of sigma bins: ceil(3 sigma). sbl_finish.comp computes
// the same from the float sigma it is given, and the host's lavapipe loop budget counts them.
int residual_smoothing_half_width(double sigma_bins);

// Taps of that Gaussian, tap d at index d + half_width; not normalised, because the window's
// edges renormalise over the taps inside it. Built once per window (SblDeconvolver). Empty
// for sigma <= 0.
std::vector<double> residual_smoothing_taps(double sigma_bins);

// The restored window from the posterior mean, which `y` holds on entry (counts, the
// window's bins): y = beam * mu + residual * (tau - K mu), where each Gaussian is applied
// only when its taps are not empty, clipped at zero when `nonnegative`.
void render_restored_window(const ConvolutionModel& model, const double* tau, const std::vector<double>& beam_taps,
                            const std::vector<double>& residual_taps, bool nonnegative, double* y);

}  // namespace nlos
