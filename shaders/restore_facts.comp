#version 450
#extension GL_GOOGLE_include_directive : require
// Restoration step 1, one invocation per pixel for one window: the pixel's background (mean
// of its bins in [bg_begin, bg_end)), the window's counts, the empty test (counts not above
// background by empty_sigma Poisson standard deviations), the count-weighted Poisson
// variance sum c^2 / sum c (SBL's sigma^2), tau = counts - background into the tau buffer,
// and for an empty window its gated, background-free counts straight into the restored cube.
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Cube { float cube[]; };
layout(std430, binding = 1) writeonly buffer Restored { float restored[]; };
layout(std430, binding = 2) writeonly buffer Tau { float tau[]; };
layout(std430, binding = 3) writeonly buffer Status { uint status[]; };

#include "restoration_push.glsl"
#include "restoration_common.glsl"

void main() {
  const uint pixel = flat_index();
  if (pixel >= pc.pixel_count) return;
  const uint base = pixel * pc.nt;
  float bg = 0.0;
  if (pc.bg_end > pc.bg_begin) {
    for (uint t = pc.bg_begin; t < pc.bg_end; ++t) bg += cube[base + t];
    bg /= float(pc.bg_end - pc.bg_begin);
  }
  float counts = 0.0, sum_c2 = 0.0, positive = 0.0;
  const uint w0 = base + pc.window_start, tau0 = pixel * pc.window_bins;
  for (uint t = 0u; t < pc.window_bins; ++t) {
    const float c = cube[w0 + t];
    counts += c;
    sum_c2 += c * c;
    positive += max(0.0, c - bg);
    tau[tau0 + t] = c - bg;
  }
  const float expected = bg * float(pc.window_bins);
  const bool empty = !(counts - expected > pc.empty_sigma * sqrt(expected + 1.0));
  if (empty)
    for (uint t = 0u; t < pc.window_bins; ++t) restored[w0 + t] = max(0.0, cube[w0 + t] - bg);
  const uint s = status_index(pixel);
  status[s] = empty ? kEmpty : kRestored;
  status[s + 1u] = 0u;
  status[s + 2u] = 0u;
  status[s + 3u] = floatBitsToUint(max(counts > 0.0 ? sum_c2 / counts : 1.0, 1e-12));
  status[s + 4u] = floatBitsToUint(bg);
  status[s + 5u] = floatBitsToUint(counts);
  status[s + 6u] = floatBitsToUint(positive);
  status[s + 7u] = 0u;
}
