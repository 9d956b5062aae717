#version 450
#extension GL_GOOGLE_include_directive : require
// LCT's choice of Wiener constant by GCV, step 2 (one work group): each invocation k < pc.candidates
// adds up candidate k's group sums from lct_gcv_sums.comp (compensated, the partials span
// orders of magnitude), scores V_k = N residual / trace^2 as GcvSums::finish() does, and the
// first invocation keeps the smallest: choice = [1 / snr_best, best index, V_0 .. V_{K-1}], with
// snr_best raised to the floor where it lies below (as WienerGcv::chosen_snr on the CPU).
// lct_filter.comp then reads 1 / snr_best from choice[0], all without a trip to the host.
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Partials { float partial[]; };
layout(std430, binding = 1) writeonly buffer Choice { float choice[]; };

layout(push_constant) uniform Push {
  uint candidates;
  uint groups;      // group sums per candidate
  float grid_size;  // N: complex values of the full spectrum
  float first_log2_snr;
  float log2_step;
  float max_inverse_snr;  // 1 / the floor on the constant (LctSettings::snr_floor); +inf: none
  uint pad1, pad2;
} pc;

shared float score[64];

vec2 compensated_add(vec2 sum_and_error, float v) {
  const float y = v - sum_and_error.y;
  const float t = sum_and_error.x + y;
  return vec2(t, (t - sum_and_error.x) - y);
}

void main() {
  const uint k = gl_LocalInvocationID.x;
  if (k < pc.candidates) {
    vec2 residual = vec2(0.0), trace = vec2(0.0);
    for (uint g = 0u; g < pc.groups; ++g) {
      residual = compensated_add(residual, partial[2u * (k * pc.groups + g)]);
      trace = compensated_add(trace, partial[2u * (k * pc.groups + g) + 1u]);
    }
    // (residual / trace) * (N / trace): no intermediate overflows float for counts-scale spectra.
    score[k] = trace.x > 0.0 ? (residual.x / trace.x) * (pc.grid_size / trace.x) : uintBitsToFloat(0x7f800000u);
  }
  barrier();
  if (k == 0u) {
    uint best = 0u;
    for (uint j = 1u; j < pc.candidates; ++j)
      if (score[j] < score[best]) best = j;
    choice[0] = min(exp2(-(pc.first_log2_snr + float(best) * pc.log2_step)), pc.max_inverse_snr);
    choice[1] = float(best);
    for (uint j = 0u; j < pc.candidates; ++j) choice[2u + j] = score[j];
  }
}
