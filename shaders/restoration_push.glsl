// The push constants of every restoration kernel (mirrored by RestorationPush in
// push_constants.hpp). One window per dispatch; the status layout is in
// restoration_common.glsl.
layout(push_constant) uniform Push {
  uint nt, window_start, window_bins, bg_begin;            // cube bins; window; background range
  uint bg_end, irf_length, irf_origin, band;               // band: K^T K half-bandwidth p (SBL)
  uint pixel_offset, pixel_count, max_iterations, update;  // update: 0 mm, 1 mackay, 2 em
  uint learned_noise, nonnegative, stride, status_offset;  // stride: scratch floats per invocation
  float empty_sigma, tolerance, prune_threshold, coupling;
  float noise_floor, param;                                // param: RL iterations / filter length / SBL iteration / sbl_update: certainty power / sbl_finish: step atoms' bins
  uint noise_half_width, band_in_shared;                   // band_in_shared: SBL may keep small bands in shared memory
  uint grid_nx, grid_ny, neighbourhood, neighbour;         // SBL's shared profile: scan grid, radius, which neighbour (restore_facts, sbl_init: the largest alignment shift)
  float residual_sigma, beam_sigma;                        // sbl_finish: residual smoothing and restoring beam in bins, 0 = off
  uint coupling_range;                                     // sbl_update: bins earlier | bins later << 16 sharing prior variance, | 1 << 31: precisions
  float bin_variance_floor;                                // SBL: per-bin (Poisson) variance floor, 0 = one per window
} pc;
