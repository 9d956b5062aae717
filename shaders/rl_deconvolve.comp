#version 450
#extension GL_GOOGLE_include_directive : require
// Richardson-Lucy, as engine/deconv/baselines.cpp: y <- y * K^T[tau / (K y + b)] / K^T 1 from
// a flat start at the signal's mean level, on the raw window counts with the pixel's
// background b. One invocation per (pixel, bin) and two dispatches per iteration, selected by
// pc.update: 0 flat start, 1 ratio = max(0, raw) / (K y + b), 2 y <- y * K^T ratio / K^T 1
// (written to the restored cube on the last iteration, pc.learned_noise = 1).
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Cube { float cube[]; };
layout(std430, binding = 1) writeonly buffer Restored { float restored[]; };
layout(std430, binding = 2) readonly buffer Irf { float irf[]; };
layout(std430, binding = 3) buffer Work { float work[]; };  // y then ratio, T each per pixel
layout(std430, binding = 4) readonly buffer Status { uint status[]; };

#include "restoration_push.glsl"
#include "restoration_common.glsl"

void main() {
  const uint id = flat_index();
  const int T = int(pc.window_bins), L = int(pc.irf_length), o = int(pc.irf_origin);
  if (id >= pc.pixel_count * uint(T)) return;
  const uint pixel = id / uint(T);
  const int i = int(id % uint(T));
  const uint s = status_index(pixel);
  if (status[s] == kEmpty) return;
  const uint y0 = pixel * 2u * uint(T), r0 = y0 + uint(T);
  const float bg = uintBitsToFloat(status[s + 4u]);
  if (pc.update == 0u) {
    work[y0 + uint(i)] = max(uintBitsToFloat(status[s + 6u]) / float(T), 1e-12);
  } else if (pc.update == 1u) {
    float blurred = 0.0;  // (K y)[i] = sum_k h[k] y[i - k + o]
    const int k_lo = max(0, i + o - T + 1), k_hi = min(L, i + o + 1);
    for (int k = k_lo; k < k_hi; ++k) blurred += irf[k] * work[y0 + uint(i - k + o)];
    const float raw = cube[pixel * pc.nt + pc.window_start + uint(i)];
    work[r0 + uint(i)] = max(0.0, raw) / (blurred + max(bg, 1e-12));
  } else {
    float corr = 0.0, kt1 = 0.0;  // K^T ratio and K^T 1
    const int k_lo = max(0, o - i), k_hi = min(L, T - i + o);
    for (int k = k_lo; k < k_hi; ++k) {
      corr += irf[k] * work[r0 + uint(i + k - o)];
      kt1 += irf[k];
    }
    const float y = kt1 > 0.0 ? work[y0 + uint(i)] * corr / kt1 : 0.0;
    work[y0 + uint(i)] = y;
    if (pc.learned_noise != 0u) restored[pixel * pc.nt + pc.window_start + uint(i)] = y;
  }
}
