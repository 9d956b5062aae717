// C++ mirrors of the shaders' push-constant blocks (std430 scalars, padded to 16 bytes).
// A field added on one side only is caught by the size checks here and by the size the
// kernel declares when it is dispatched. `chunk_floats`: floats per chunk of a split buffer.
#pragma once

#include <cstdint>

namespace nlos::shaders {

// lct_pad.comp, lct_unpad.comp
struct LctGridPush {
  std::uint32_t n, m, line_floats, chunk_floats;
  std::uint32_t x_stride;  // floats between neighbouring x: 1 real layout, 2 complex layout
  std::uint32_t pad0, pad1, pad2;
};
static_assert(sizeof(LctGridPush) == 32);

// lct_filter.comp
struct LctFilterPush {
  std::uint32_t count, chunk_floats;
  std::uint32_t wiener_from_psf;  // 1: the cache holds H, 1/snr comes from lct_gcv_choose.comp
  std::uint32_t pad0;
};
static_assert(sizeof(LctFilterPush) == 16);

// irf_convolve.comp
struct IrfConvolvePush {
  std::uint32_t count, nt, taps;
  std::int32_t origin;
};
static_assert(sizeof(IrfConvolvePush) == 16);

// lct_gcv_sums.comp
struct GcvSumsPush {
  std::uint32_t count, chunk_floats, items_per_group, complex_per_line;
  std::uint32_t real_nx;  // 0: a full (complex-to-complex) spectrum
  float first_log2_snr, log2_step;
  std::uint32_t candidates;
};
static_assert(sizeof(GcvSumsPush) == 32);

// lct_gcv_choose.comp
struct GcvChoosePush {
  std::uint32_t candidates, groups;
  float grid_size, first_log2_snr, log2_step;
  float max_inverse_snr;  // 1 / LctSettings::snr_floor; +inf: no floor
  std::uint32_t pad1, pad2;
};
static_assert(sizeof(GcvChoosePush) == 32);


// lct_wiener.comp
struct WienerPush {
  std::uint32_t count;
  float inv_snr;
  std::uint32_t chunk_floats, pad0;
};
static_assert(sizeof(WienerPush) == 16);

// fk_pad.comp, fk_unpad.comp
struct FkGridPush {
  std::uint32_t n, m, chunk_floats;
  std::uint32_t real_layout;  // fk_pad: 1 writes the real-to-complex input layout, 0 the complex one
};
static_assert(sizeof(FkGridPush) == 16);

// fk_stolt.comp
struct StoltPush {
  std::uint32_t n, m;
  float c;
  std::uint32_t chunk_floats;
  std::uint32_t half_spectrum;  // 1: the spectrum is a real-to-complex one (kx >= 0 stored)
  std::uint32_t migrated_chunk_floats;  // chunk_floats is the spectrum's; the grids may split differently
  std::uint32_t pad0, pad1;
};
static_assert(sizeof(StoltPush) == 32);

// restore_facts, sbl_*, rl_deconvolve, tikhonov_deconvolve (restoration_push.glsl)
struct RestorationPush {
  std::uint32_t nt, window_start, window_bins, bg_begin;
  std::uint32_t bg_end, irf_length, irf_origin, band;
  std::uint32_t pixel_offset, pixel_count, max_iterations, update;
  std::uint32_t learned_noise, nonnegative, stride, status_offset;
  float empty_sigma, tolerance, prune_threshold, coupling;
  // param: RL's iterations, the Tikhonov filter's length, sbl_posterior's iteration number,
  // sbl_update's certainty power (SblSettings::certainty_power), sbl_finish's step atoms' bins.
  float noise_floor, param;
  std::uint32_t noise_half_width;  // photon_noise_variance's smoothing
  std::uint32_t band_in_shared;    // SBL: small bands in shared memory (sbl_common.glsl)
  // SBL's shared sparsity profile: the scan grid, the radius (SblSettings::neighbourhood) and,
  // for sbl_shared, which neighbour it solves for; for restore_facts and sbl_init, the
  // aligned profile's largest shift in bins (SblSettings::align_neighbours_bins, 0 = pooled as
  // they are).
  std::uint32_t grid_nx, grid_ny, neighbourhood, neighbour;
  // sbl_finish: the Gaussian (bins) that smooths the residual added back, 0 = the posterior
  // mean alone (SblSettings::keep_residual), and the restoring beam the posterior mean is
  // rendered with, 0 = none (SblSettings::restoring_beam_bins, as applied).
  // 128 bytes: every device's push-constant minimum.
  float residual_sigma, beam_sigma;
  // sbl_update: the bins earlier | the bins later << 16 that share a bin's prior variance
  // (SblSettings::coupling_range, coupling_later(), 15 bits each), | 1 << 31 where they
  // average precisions (SblSettings::coupling_average).
  std::uint32_t coupling_range;
  // SBL's NoiseModel::Poisson: the floor of a bin's variance as a fraction of the window's
  // (SblSettings::bin_variance_floor); 0 = one variance for the window.
  float bin_variance_floor;
};
static_assert(sizeof(RestorationPush) == 128);

// volume_projections.comp; mode 0 front + peak slice, 1 top, 2 side
struct ProjectionPush {
  std::uint32_t nx, ny, first, count;
  std::uint32_t mode, pad0, pad1, pad2;
};
static_assert(sizeof(ProjectionPush) == 32);

// Words per (window, pixel) in the restoration status buffer (restoration_common.glsl):
// state, iterations, active bins, sigma^2, background, window counts, positive signal, echo
// from the neighbourhood, SBL's shared profile (its radius | kStarvedWindow), and the
// window's onset bin where the profile is aligned.
constexpr std::uint32_t kRestorationStatusWords = 10;
// Status word 8's flag: the window was restored as photon-starved (SblSettings::starved_photons).
constexpr std::uint32_t kStarvedWindow = 1u << 16;

// Floats of each SBL band array in shared memory (sbl_common.glsl: kSharedBandFloats).
constexpr std::uint32_t kSblSharedBandFloats = 1792;

}  // namespace nlos::shaders
