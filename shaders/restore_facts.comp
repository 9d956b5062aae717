#version 450
#extension GL_GOOGLE_include_directive : require
// Restoration step 1, one invocation per pixel for one window: the pixel's background (mean
// of its bins in [bg_begin, bg_end)), the window's counts, the empty test (counts not above
// background by empty_sigma Poisson standard deviations), SBL's noise variance (the expected
// count where the photons are: photon_noise_variance in engine/deconv/restoration),
// tau = counts - background into the tau buffer, and for an empty window its gated,
// background-free counts straight into the restored cube (SBL's sbl_finish overwrites them
// if restore_neighbourhood.comp then finds an echo in the window's neighbourhood). Where SBL
// aligns its shared profile (pc.neighbour: the largest shift), also the window's onset: the
// first bin by which the positive part of tau has gathered kOnsetFraction of its sum
// (profile_alignment.hpp's window_onset_bin).
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Cube { float cube[]; };
layout(std430, binding = 1) writeonly buffer Restored { float restored[]; };
layout(std430, binding = 2) writeonly buffer Tau { float tau[]; };
layout(std430, binding = 3) writeonly buffer Status { uint status[]; };

#include "restoration_push.glsl"
#include "restoration_common.glsl"

// profile_alignment.hpp's kOnsetFraction.
const float kOnsetFraction = 0.2;

float background_of(uint base) {
  float bg = 0.0;
  if (pc.bg_end > pc.bg_begin) {
    for (uint t = pc.bg_begin; t < pc.bg_end; ++t) bg += cube[base + t];
    bg /= float(pc.bg_end - pc.bg_begin);
  }
  return bg;
}

void main() {
  const uint pixel = flat_index();
  if (pixel >= pc.pixel_count) return;
  const uint base = pixel * pc.nt;
  const float bg = background_of(base);
  float counts = 0.0, weighted = 0.0, positive = 0.0, running = 0.0;
  const uint w0 = base + pc.window_start, tau0 = pixel * pc.window_bins;
  const int n = int(pc.window_bins), h = int(pc.noise_half_width);
  int lo = 0, hi = -1;  // bins [lo, hi] of the running sum: the mean count around t
  for (int t = 0; t < n; ++t) {
    const float c = cube[w0 + uint(t)];
    counts += c;
    positive += max(0.0, c - bg);
    tau[tau0 + uint(t)] = c - bg;
    for (; hi < min(n - 1, t + h); ++hi) running += cube[w0 + uint(hi + 1)];
    for (; lo < t - h; ++lo) running -= cube[w0 + uint(lo)];
    if (c != 0.0) weighted += c * running / float(hi - lo + 1);
  }
  const float expected = bg * float(pc.window_bins);
  const bool empty = !holds_echo(counts, expected);
  if (empty)
    for (uint t = 0u; t < pc.window_bins; ++t) restored[w0 + t] = max(0.0, cube[w0 + t] - bg);
  uint onset = 0u;
  if (pc.neighbour > 0u && positive > 0.0) {
    onset = uint(n - 1);
    float gathered = 0.0;
    for (int t = 0; t < n; ++t) {
      gathered += max(0.0, cube[w0 + uint(t)] - bg);
      if (gathered >= kOnsetFraction * positive) {
        onset = uint(t);
        break;
      }
    }
  }
  const uint s = status_index(pixel);
  status[s] = empty ? kEmpty : kRestored;
  status[s + 1u] = 0u;
  status[s + 2u] = 0u;
  status[s + 3u] = floatBitsToUint(counts > 0.0 ? max(max(weighted / counts, bg), 1e-12) : 1.0);
  status[s + 4u] = floatBitsToUint(bg);
  status[s + 5u] = floatBitsToUint(counts);
  status[s + 6u] = floatBitsToUint(positive);
  status[s + 7u] = 0u;  // restore_neighbourhood may set it
  status[s + 8u] = pc.neighbourhood;  // the shared profile's radius; restore_neighbourhood may widen it
  status[s + 9u] = onset;
}
