#version 450
#extension GL_GOOGLE_include_directive : require
// Tikhonov/Wiener, one invocation per (pixel, bin), as engine/deconv/baselines.cpp: the filter
// conj(H) / (|H|^2 + lambda) on a zero-padded length n is applied as the circular convolution
// with its impulse response g (computed once per window on the host):
// y[i] = sum_j g[(i - j) mod n] tau[j], clipped at zero unless negative values are kept.
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Tau { float tau[]; };
layout(std430, binding = 1) writeonly buffer Restored { float restored[]; };
layout(std430, binding = 2) readonly buffer Filter { float filter_response[]; };
layout(std430, binding = 3) readonly buffer Status { uint status[]; };

#include "restoration_push.glsl"
#include "restoration_common.glsl"

void main() {
  const uint id = flat_index();
  const uint T = pc.window_bins, n = uint(pc.param);
  if (id >= pc.pixel_count * T) return;
  const uint pixel = id / T, i = id % T;
  if (status[status_index(pixel)] == kEmpty) return;
  const uint tau0 = pixel * T;
  float acc = 0.0;
  for (uint j = 0u; j < T; ++j) acc += filter_response[(i + n - j) % n] * tau[tau0 + j];
  restored[pixel * pc.nt + pc.window_start + i] = pc.nonnegative != 0u ? max(0.0, acc) : acc;
}
