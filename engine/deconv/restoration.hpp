// Restoring a whole cube: temporal gating, per-pixel background, then the chosen
// deconvolution of every pixel that has an echo, in parallel.
//
// Gating: one window of bins around the cube's echo energy (the paper deconvolves a 256-bin
// window around the dominant return), chosen from the temporal profile unless given. The
// window's start leaves room for the IRF's rise and its length for the IRF's tail.
// Background: per pixel, the mean of the bins between the trimmed direct return and the
// window (or after the window when there is no room before it).
// Empty pixels: window counts not above the background by `empty_sigma` Poisson standard
// deviations. They are not deconvolved; like every pixel they are gated and have their
// background removed.
// The restored cube is zero outside the window; inside it holds the restored transients
// (restored pixels) or max(0, counts - background) (empty pixels).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/transient_cube.hpp"
#include "deconv/baselines.hpp"
#include "deconv/irf_model.hpp"
#include "deconv/sbl.hpp"

namespace nlos {

enum class DeconvMethod { None, Sbl, RichardsonLucy, Tikhonov };
DeconvMethod parse_deconv_method(const std::string& name);  // throws InputError
const char* deconv_method_name(DeconvMethod m);

struct TemporalWindow {
  int start = 0;
  int length = 0;
};
TemporalWindow parse_window(const std::string& start_colon_length);  // "START:LEN", throws InputError

struct RestorationSettings {
  DeconvMethod method = DeconvMethod::None;  // None: gating and background removal only
  SblSettings sbl;
  RichardsonLucySettings rl;
  TikhonovSettings tikhonov;
  std::optional<TemporalWindow> window;  // in working (binned) bins; none = automatic
  int default_window_bins = 256;
  double empty_sigma = 3.0;
  bool nonnegative = true;
};

enum class PixelState : std::uint8_t { Empty, Converged, NotConverged, Fallback, Restored };

struct PixelRestoration {
  PixelState state = PixelState::Empty;
  int iterations = 0;
  int active_bins = 0;
  float sigma2 = 0;
  float background = 0;  // counts per bin
};

struct RestorationResult {
  TransientCube cube;
  TemporalWindow window;
  std::string window_chosen_by;
  std::vector<PixelRestoration> pixels;  // indexed like the cube's pixels
  int empty = 0, converged = 0, not_converged = 0, fallback = 0, restored = 0;
  double seconds = 0;
  double seconds_per_pixel = 0;  // over the pixels actually deconvolved
  double mean_iterations = 0, mean_active_bins = 0;
  double mean_background = 0;
  std::vector<std::string> notes;
};

using PixelProgressFn = std::function<void(std::size_t done, std::size_t total)>;

// `first_valid_bin`: bins before it were zeroed (direct return) and hold no information.
RestorationResult restore_cube(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                               const RestorationSettings& settings, const PixelProgressFn& progress = nullptr);

// The window restore_cube would choose (exposed for `nlos info`-style reporting and tests).
TemporalWindow choose_window(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                             const RestorationSettings& settings, std::string* chosen_by = nullptr);

}  // namespace nlos
