// What SBL's sparse prior leaves out, put back at the IRF's resolution (SblSettings::
// keep_residual). The prior keeps the returns that stand above the noise and prunes the
// rest, but on an extended surface much of the rest is light: the low, dense tail of returns
// from the surface's far parts, a fraction of a count per bin over a hundred bins, which LCT
// needs to place those parts. Behind a 36 ps SPAD IRF the posterior mean of a photon-starved
// letter keeps about a third of its counts above background. So the restored window is the posterior mean plus
// the residual tau - K mu low-passed by a Gaussian of the IRF's width (structure finer than
// the IRF in what the model did not explain is noise): the sparse returns sharp, the rest as
// measured but denoised, as a CLEAN image is its components plus the residual.
#pragma once

#include "deconv/convolution_model.hpp"

namespace nlos {

// The Gaussian's standard deviation in bins: the IRF's (FWHM / 2.355), at least 2 bins. The
// floor was chosen on the measured-IRF scenes of the evaluation (README): a 1-bin Gaussian
// leaves a photon-starved residual too noisy to help LCT.
double residual_smoothing_bins(double irf_fwhm_bins);

// The taps on each side of that Gaussian: ceil(3 sigma). sbl_finish.comp computes the same
// from the float sigma it is given, and the host's lavapipe loop budget counts them.
int residual_smoothing_half_width(double sigma_bins);

// Taps of that Gaussian, tap d at index d + half_width; not normalised, because the window's
// edges renormalise over the taps inside it. Built once per window (SblDeconvolver).
std::vector<double> residual_smoothing_taps(double sigma_bins);

// y += smooth(tau - K y) over the model's window with `taps` (residual_smoothing_taps);
// clipped at zero when `nonnegative`.
void add_smoothed_residual(const ConvolutionModel& model, const double* tau, const std::vector<double>& taps,
                           bool nonnegative, double* y);

}  // namespace nlos
