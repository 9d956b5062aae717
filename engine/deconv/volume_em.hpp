// A restoration across pixels: the hidden volume whose returns, blurred by the IRF, best
// explain every pixel's counts at once, and the transients that volume returns.
//
// The per-pixel restorations (SBL, RL, Tikhonov) choose each transient alone, and behind a
// broad IRF the counts of one pixel cannot tell a filled surface's run of returns (starting
// at once, decaying over tens of bins) from a lump at the run's centre of light (README: the
// counts cannot choose). A surface is one set of voxels for all the pixels that see it, so
// fitting the volume instead couples them: the counts are Poisson draws of
//   mu = IRF (*)_t (A rho) + b,   rho >= 0,
// A the light-cone model (recon/light_cone_model.hpp), b each pixel's background, and rho is
// found by maximum-likelihood expectation-maximisation (Shepp-Vardi; Richardson-Lucy in the
// volume):
//   rho <- rho . F^T(y / mu) / F^T 1,   F = IRF (*)_t A.
// Each iteration keeps rho >= 0 and never lowers the likelihood. The restored transients are
// A rho: impulse transients (the IRF removed) in the counts' photon scale, for LCT or f-k.
// Only the bins of the restoration's span enter the likelihood, empty pixels included (their
// counts say that nothing is there). Voxels outside the span's depths, or seen by too little of
// the scan (their sensitivity F^T 1 below support_fraction of the largest at their depth, the
// volume's edges, where EM would otherwise pile up light), are held at 0.
#pragma once

#include <functional>
#include <vector>

#include "core/radiometry.hpp"
#include "core/transient_cube.hpp"
#include "deconv/irf_model.hpp"
#include "deconv/temporal_gating.hpp"

namespace nlos {

struct VolumeEmSettings {
  int max_iterations = 100;
  // Converged when an iteration raises the log-likelihood by less than this fraction of what
  // the first iteration raised it by.
  double tolerance = 1e-5;
  double support_fraction = 0.1;
  // The light-cone model's weighting: the reconstruction's (nlos reconstruct sets it from
  // --diffuse / --weighting), retroreflective unless told.
  Falloff falloff = Falloff::Retroreflective;
};

struct VolumeEmResult {
  std::vector<double> transients;  // A rho, the cube's layout; 0 outside the span
  std::vector<double> volume;      // rho, [z][y][x]
  int iterations = 0;
  bool converged = false;
  // The Poisson log-likelihood (without the constant log y! terms) before each iteration's
  // update, and after the last: iterations + 1 values, never decreasing.
  std::vector<double> log_likelihood;
};

using IterationProgressFn = std::function<void(int iteration, int max_iterations)>;

// `background`: counts per bin of each pixel (restore_cube's estimates); `span`: the bins
// fitted. Throws InputError on a cube LCT could not reconstruct, a background of the wrong
// size, a span outside the cube, or settings out of range.
VolumeEmResult volume_em(const TransientCube& counts, const std::vector<double>& background, TemporalWindow span,
                         const PreparedIrf& irf, const VolumeEmSettings& settings,
                         const IterationProgressFn& progress = nullptr);

}  // namespace nlos
