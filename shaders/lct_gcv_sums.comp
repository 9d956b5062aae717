#version 450
#extension GL_GOOGLE_include_directive : require
// LCT's choice of Wiener constant by GCV (engine/recon/wiener_gcv.hpp), step 1: this group's
// share, for every candidate k, of the two sums
//   residual_k = sum w r^2 |Y|^2,  trace_k = sum w r,  r = lambda_k / (|H|^2 + lambda_k),
// over pc.items_per_group consecutive values of the spectrum Y (the work grid after the
// forward FFT) and the PSF spectrum H. A real-to-complex half spectrum stores each mirrored
// column once: w = 2 there, 1 on x = 0 and x = nx / 2 (pc.real_nx > 0); a full spectrum: w = 1.
// Candidate k's snr is 2^(first_log2_snr + k * log2_step), as gcv_snr_candidates() lists them.
// Each value is read once and scored for every candidate in registers; the group then adds
// its invocations' sums through shared memory, one candidate per invocation, with four
// barriers whatever the number of candidates (the host runs this kernel with 64 invocations:
// kMaxCandidates x 64 floats of stage fit the 16 KiB every device has).
#include "common.glsl"
#include "chunked.glsl"

const uint kMaxCandidates = 64u;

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
  uint candidates;       // at most kMaxCandidates
} pc;

shared float stage[kMaxCandidates * gl_WorkGroupSize.x];

void main() {
  const uint tid = gl_LocalInvocationID.x, group = gl_WorkGroupID.x, size = gl_WorkGroupSize.x;
  const uint k_count = min(pc.candidates, kMaxCandidates);
  float lambda[kMaxCandidates], residual[kMaxCandidates], trace[kMaxCandidates];
  for (uint k = 0u; k < k_count; ++k) {
    lambda[k] = exp2(-(pc.first_log2_snr + float(k) * pc.log2_step));
    residual[k] = 0.0;
    trace[k] = 0.0;
  }
  const uint first = group * pc.items_per_group;
  const uint last = min(pc.count, first + pc.items_per_group);
  for (uint i = first + tid; i < last; i += size) {
    float w = 1.0;
    if (pc.real_nx > 0u) {
      const uint x = i % pc.complex_per_line;
      w = (x == 0u || x == pc.real_nx / 2u) ? 1.0 : 2.0;
    }
    const vec2 h = psf_load2(i, pc.chunk_floats), y = spectrum_load2(i, pc.chunk_floats);
    const float p = dot(h, h), wy2 = w * dot(y, y);
    for (uint k = 0u; k < k_count; ++k) {
      const float r = lambda[k] / (p + lambda[k]);
      residual[k] += r * r * wy2;
      trace[k] += w * r;
    }
  }
  // The group's sums: each invocation's values staged, then candidate k added up by invocation k.
  for (uint k = 0u; k < k_count; ++k) stage[k * size + tid] = residual[k];
  barrier();
  float sum = 0.0;
  if (tid < k_count)
    for (uint t = 0u; t < size; ++t) sum += stage[tid * size + t];
  barrier();
  if (tid < k_count) partial[2u * (tid * gl_NumWorkGroups.x + group)] = sum;
  for (uint k = 0u; k < k_count; ++k) stage[k * size + tid] = trace[k];
  barrier();
  sum = 0.0;
  if (tid < k_count)
    for (uint t = 0u; t < size; ++t) sum += stage[tid * size + t];
  if (tid < k_count) partial[2u * (tid * gl_NumWorkGroups.x + group) + 1u] = sum;
}
