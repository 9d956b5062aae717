// Every pixel's restoration status as files, for a person to see where the restoration
// struggled (pixels at SBL's iteration cap, fallbacks, empty pixels) rather than only the
// counts in report.json:
//   status.npy  float32 (Nx, Ny, C), the cube's pixel layout; channels kPixelStatusChannels
//   status.png  the channels as maps, oriented like front.png (x flipped, y down)
// Written by `nlos deconv` and by `nlos reconstruct` when it restores (--deconv other than none).
#pragma once

#include <array>
#include <vector>

#include "deconv/restoration.hpp"
#include "io/atomic_output.hpp"
#include "io/json_writer.hpp"
#include "io/png_writer.hpp"
#include "render/plot.hpp"

namespace nlos {

// status.npy's channels, in order. "state" is PixelState's code (kPixelStateNames);
// "iterations" and "active_bins" are summed over the pixel's windows, "noise_variance" is
// SBL's final sigma^2 of its strongest window (counts^2; 0 for RL and Tikhonov),
// "background_per_bin" the counts per bin removed, "echo_from_neighbourhood" 1 where a window
// too dim alone was restored on its neighbourhood's echo, "starved" 1 where a window was
// restored as photon-starved (SblSettings::starved_photons), "fit_reduced_chi2" Pearson's
// chi-square of the restored windows convolved back with the IRF against the counts, over its
// expectation (deconv/restoration_fit.hpp; about 1 where they explain the counts to the photon
// noise, 0 where nothing was assessed).
inline constexpr std::array<const char*, 8> kPixelStatusChannels = {
    "state",          "iterations",         "active_bins",             "noise_variance",
    "background_per_bin", "echo_from_neighbourhood", "starved", "fit_reduced_chi2"};
// Indexed by PixelState's code: what "state" means.
inline constexpr std::array<const char*, 5> kPixelStateNames = {"empty", "converged", "at_iteration_cap", "fallback",
                                                                "restored"};

// A restoration's per-pixel statuses with the scan grid they belong to.
struct PixelStatusGrid {
  int nx = 0, ny = 0;
  std::vector<PixelRestoration> pixels;  // pixel p = x * ny + y, as in the cube
};

// (Nx, Ny, C) in C order, the channels of kPixelStatusChannels.
std::vector<float> pixel_status_array(const PixelStatusGrid& grid);

// The maps of status.png: state (one colour per PixelState), iterations, active bins, noise
// variance (log10) and background, each captioned with its range, the profile map (which
// pixels SBL restored on their neighbourhood's echo or as photon-starved), the fit's
// reduced chi-square on a fixed scale of 0 to 3 (1, the photon noise, a third of the way up), and a legend with
// the count of pixels in each state and each profile class. Throws InputError if the statuses
// do not fill the grid.
RgbImage render_pixel_status(const PixelStatusGrid& grid);

// The colour of a state in status.png's state map and legend.
Colour pixel_state_colour(PixelState state);

// The colour of a restored pixel in status.png's profile map and legend, by the two flags of
// status.npy's last channels (echo_from_neighbourhood, starved).
Colour pixel_profile_colour(bool echo_from_neighbourhood, bool starved);

// For report.json: the files' layout, channel names and state codes.
Json pixel_status_report();

// Stages status.npy and status.png in `out` (they land with the run's other files on commit).
void stage_pixel_status(OutputFolder& out, const PixelStatusGrid& grid);

}  // namespace nlos
