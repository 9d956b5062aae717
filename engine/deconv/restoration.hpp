// Restoring a whole cube: temporal gating (deconv/temporal_gating.hpp), per-pixel
// background, then the chosen deconvolution of every pixel that has an echo, in parallel.
//
// Empty: a pixel's window whose counts are not above the background by `empty_sigma`
// Poisson standard deviations is not deconvolved; like every window it is gated and has
// its background removed. A pixel is empty when all its windows are. Under SBL with a
// shared profile the test sums the pixel's window with its profile neighbours' (the same
// scan points whose evidence the prior shares): a photon-starved pixel whose own few counts
// cannot show an echo, but whose neighbourhood does, is restored with the neighbours'
// support instead of being left as noise.
// The restored cube is zero outside the windows; inside it holds the restored transients
// (restored windows) or max(0, counts - background) (empty windows; SBL with its residual
// smooths those at the IRF's width, SblDeconvolver::restore_empty).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/transient_cube.hpp"
#include "deconv/baselines.hpp"
#include "deconv/irf_model.hpp"
#include "deconv/photon_noise.hpp"
#include "deconv/sbl.hpp"
#include "deconv/temporal_gating.hpp"
#include "deconv/volume_em.hpp"

namespace nlos {

// VolumeEm restores every pixel at once from the volume that explains them all
// (deconv/volume_em.hpp); the others restore each pixel's windows alone.
enum class DeconvMethod { None, Sbl, RichardsonLucy, Tikhonov, VolumeEm };
DeconvMethod parse_deconv_method(const std::string& name);  // throws InputError
const char* deconv_method_name(DeconvMethod m);

struct RestorationSettings {
  DeconvMethod method = DeconvMethod::None;  // None: gating and background removal only
  SblSettings sbl;
  RichardsonLucySettings rl;
  TikhonovSettings tikhonov;
  VolumeEmSettings volume_em;
  std::vector<TemporalWindow> windows;  // in working (binned) bins; empty = automatic
  int default_window_bins = 256;       // one window of at least this length holds echoes that fit it
  double empty_sigma = 3.0;
  bool nonnegative = true;
};

enum class PixelState : std::uint8_t { Empty, Converged, NotConverged, Fallback, Restored };

// Over all windows of the pixel: the worst state of its non-empty windows (Fallback, then
// NotConverged), iterations and active bins summed, sigma^2 of its strongest window.
struct PixelRestoration {
  PixelState state = PixelState::Empty;
  int iterations = 0;
  int active_bins = 0;
  float sigma2 = 0;
  float background = 0;  // counts per bin
  bool echo_from_neighbourhood = false;  // a window too dim alone, restored on its neighbourhood's echo
  bool starved = false;  // a window restored as photon-starved (SblSettings::starved_photons)
  // How well the restored windows explain the counts (deconv/restoration_fit.hpp): Pearson's
  // chi-square over its expectation, over fit_bins bins; 0 and 0 until assessed, and where
  // nothing was.
  float fit_reduced_chi2 = 0;
  int fit_bins = 0;
};

struct RestorationResult {
  TransientCube cube;
  std::vector<TemporalWindow> windows;  // sorted, disjoint
  std::string window_chosen_by;
  TemporalWindow span() const;          // first window's start to last window's end
  std::vector<PixelRestoration> pixels;  // indexed like the cube's pixels
  // 1 where window k of pixel p was deconvolved (not left empty), at k * pixels.size() + p.
  std::vector<std::uint8_t> window_restored;
  int empty = 0, converged = 0, not_converged = 0, fallback = 0, restored = 0;
  int echo_from_neighbourhood = 0;  // restored pixels with a window empty alone (SBL's shared profile)
  int starved = 0;                  // restored pixels with a photon-starved window (SblSettings::starved_photons)
  double seconds = 0;
  double seconds_per_pixel = 0;  // over the pixels actually deconvolved (CPU-seconds on the CPU path)
  double mean_iterations = 0, mean_active_bins = 0;
  double mean_background = 0;
  // The fit's summary over the assessed pixels (assess_restoration_fit): how many, and the
  // 10th, 50th and 90th percentiles of their reduced chi-square.
  int fit_assessed = 0;
  double fit_reduced_chi2_p10 = 0, fit_reduced_chi2_median = 0, fit_reduced_chi2_p90 = 0;
  std::vector<std::string> notes;
};

using PixelProgressFn = std::function<void(std::size_t done, std::size_t total)>;

// `first_valid_bin`: bins before it were zeroed (direct return) and hold no information.
RestorationResult restore_cube(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                               const RestorationSettings& settings, const PixelProgressFn& progress = nullptr);

// The whole-cube summary (counts per state, means, time per deconvolved pixel) from the
// per-pixel statuses; used by the CPU path and the GPU twin alike. `workers`: the parallel
// workers the seconds were spent on (per-pixel time is seconds x workers / pixels).
void summarise_restoration(RestorationResult& r, double seconds, double workers);

// The empty test: a window's `counts` stand `sigmas` Poisson standard deviations above the
// `expected` background counts (for a neighbourhood: both summed over its pixels).
bool holds_echo(double counts, double expected, double sigmas);

// The rule that folds one window's outcome into its pixel's status (see PixelRestoration).
void add_window_status(PixelRestoration& pixel, PixelState window_state, int iterations, int active_bins, float sigma2,
                       double window_counts, double& strongest_counts);

}  // namespace nlos
