#version 450
#extension GL_GOOGLE_include_directive : require
// LCT's choice of Wiener constant by GCV (engine/recon/wiener_gcv.hpp), step 1: for the
// candidate k = gl_WorkGroupID.y, this group's share of the two sums
//   residual_k = sum w r^2 |Y|^2,  trace_k = sum w r,  r = lambda_k / (|H|^2 + lambda_k),
// over pc.items_per_group consecutive values of the spectrum Y (the work grid after the
// forward FFT) and the PSF spectrum H. A real-to-complex half spectrum stores each mirrored
// column once: w = 2 there, 1 on x = 0 and x = nx / 2 (pc.real_nx > 0); a full spectrum: w = 1.
// Candidate k's snr is 2^(first_log2_snr + k * log2_step), as gcv_snr_candidates() lists them.
#include "common.glsl"
#include "chunked.glsl"

CHUNKED_BUFFER(spectrum, 0, readonly)
CHUNKED_READER(spectrum)
CHUNKED_BUFFER(psf, 8, readonly)
CHUNKED_READER(psf)
layout(std430, binding = 16) writeonly buffer Partials { float partial[]; };  // [k][group][residual, trace]

layout(push_constant) uniform Push {
  uint count;            // complex values
  uint chunk_floats;
  uint items_per_group;  // a multiple of the work-group size
  uint complex_per_line;
  uint real_nx;          // 0: a full spectrum
  float first_log2_snr;
  float log2_step;
  uint pad0;
} pc;

shared float residual_part[gl_WorkGroupSize.x];
shared float trace_part[gl_WorkGroupSize.x];

void main() {
  const uint tid = gl_LocalInvocationID.x, group = gl_WorkGroupID.x, k = gl_WorkGroupID.y;
  const float lambda = exp2(-(pc.first_log2_snr + float(k) * pc.log2_step));
  float residual = 0.0, trace = 0.0;
  const uint first = group * pc.items_per_group;
  const uint last = min(pc.count, first + pc.items_per_group);
  for (uint i = first + tid; i < last; i += gl_WorkGroupSize.x) {
    float w = 1.0;
    if (pc.real_nx > 0u) {
      const uint x = i % pc.complex_per_line;
      w = (x == 0u || x == pc.real_nx / 2u) ? 1.0 : 2.0;
    }
    const vec2 h = psf_load2(i, pc.chunk_floats), y = spectrum_load2(i, pc.chunk_floats);
    const float r = lambda / (dot(h, h) + lambda);
    residual += w * r * r * dot(y, y);
    trace += w * r;
  }
  residual_part[tid] = residual;
  trace_part[tid] = trace;
  barrier();
  for (uint s = gl_WorkGroupSize.x / 2u; s > 0u; s >>= 1u) {
    if (tid < s) {
      residual_part[tid] += residual_part[tid + s];
      trace_part[tid] += trace_part[tid + s];
    }
    barrier();
  }
  if (tid == 0u) {
    const uint at = 2u * (k * gl_NumWorkGroups.x + group);
    partial[at] = residual_part[0];
    partial[at + 1u] = trace_part[0];
  }
}
