#version 450
#extension GL_GOOGLE_include_directive : require
// SBL last step: the restored window and the pixel's status. The window is mu x scale (clipped
// at zero unless negative values are kept) plus, with pc.residual_sigma > 0, the residual
// tau - K y smoothed by a Gaussian of that many bins (engine/deconv/residual_smoothing.hpp);
// a fallback pixel keeps its gated input. Pixels still running reached the iteration cap.
#include "sbl_common.glsl"

void main() {
  if (!enter()) return;
  const uint s = status_index(pixel);
  uint state = uint(SCALAR(kState));
  if (state == kEmpty) return;  // restore_facts wrote the gated counts
  if (state == kRunning) state = kNotConverged;
  const float scale = SCALAR(kScale);
  const bool have_mu = SCALAR(kHaveMu) > 0.0;
  const bool add_residual = pc.residual_sigma > 0.0 && state != kFallback;
  const uint out_base = pixel * pc.nt + pc.window_start;
  for (uint i = tid; i < T; i += gl_WorkGroupSize.x) {
    float v = 0.0;
    if (state == kFallback) v = max(0.0, tau_in[pixel * T + i]);
    else if (have_mu) v = pc.nonnegative != 0u ? max(0.0, MU(i) * scale) : MU(i) * scale;
    if (add_residual) MU_PREV(i) = v;  // the posterior mean, in counts
    else restored[out_base + i] = v;
  }
  if (add_residual) {
    sync();
    // WORK = tau - K y, with (K y)[t] = sum_k h[k] y[t - k + o] over the window.
    const int L = int(pc.irf_length), o = int(pc.irf_origin), n = int(T);
    for (uint ut = tid; ut < T; ut += gl_WorkGroupSize.x) {
      const int t = int(ut);
      float acc = 0.0;
      const int k_lo = max(0, t + o - n + 1), k_hi = min(L, t + o + 1);
      for (int k = k_lo; k < k_hi; ++k) acc += irf[k] * MU_PREV(uint(t - k + o));
      WORK(ut) = tau_in[pixel * T + ut] - acc;
    }
    sync();
    const float sigma = pc.residual_sigma;
    const int half_width = int(ceil(3.0 * sigma));
    for (uint ui = tid; ui < T; ui += gl_WorkGroupSize.x) {
      const int i = int(ui);
      float sum = 0.0, weight = 0.0;
      for (int j = max(0, i - half_width); j <= min(n - 1, i + half_width); ++j) {
        const float g = exp(-0.5 * float((j - i) * (j - i)) / (sigma * sigma));
        sum += g * WORK(uint(j));
        weight += g;
      }
      const float v = MU_PREV(ui) + sum / weight;
      restored[out_base + ui] = pc.nonnegative != 0u ? max(0.0, v) : v;
    }
  }
  if (tid == 0u) {
    const float sigma2 = SCALAR(kSigma2);
    status[s] = state;
    status[s + 1u] = state == kNotConverged ? pc.max_iterations : uint(SCALAR(kIterations));
    status[s + 2u] = state == kFallback ? 0u : uint(SCALAR(kM));
    status[s + 3u] = floatBitsToUint(scale > 0.0 ? sigma2 * scale * scale : sigma2);
  }
}
