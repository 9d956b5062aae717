#version 450
#extension GL_GOOGLE_include_directive : require
// SBL last step: the restored window (mu x scale, clipped at zero unless negative values are
// kept; a fallback pixel keeps its gated input) and the pixel's status. Pixels still running
// reached the iteration cap.
#include "sbl_common.glsl"

void main() {
  if (!enter()) return;
  const uint s = status_index(pixel);
  uint state = uint(SCALAR(kState));
  if (state == kEmpty) return;  // restore_facts wrote the gated counts
  if (state == kRunning) state = kNotConverged;
  const float scale = SCALAR(kScale);
  const bool have_mu = SCALAR(kHaveMu) > 0.0;
  const uint out_base = pixel * pc.nt + pc.window_start;
  for (uint i = tid; i < T; i += gl_WorkGroupSize.x) {
    float v = 0.0;
    if (state == kFallback) v = max(0.0, tau_in[pixel * T + i]);
    else if (have_mu) v = pc.nonnegative != 0u ? max(0.0, MU(i) * scale) : MU(i) * scale;
    restored[out_base + i] = v;
  }
  if (tid == 0u) {
    const float sigma2 = SCALAR(kSigma2);
    status[s] = state;
    status[s + 1u] = state == kNotConverged ? pc.max_iterations : uint(SCALAR(kIterations));
    status[s + 2u] = state == kFallback ? 0u : uint(SCALAR(kM));
    status[s + 3u] = floatBitsToUint(scale > 0.0 ? sigma2 * scale * scale : sigma2);
  }
}
