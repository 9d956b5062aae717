#version 450
#extension GL_GOOGLE_include_directive : require
// SBL last step: the restored window and the pixel's status, rendered as
// engine/deconv/residual_smoothing.hpp's render_restored_window: mu x scale (clipped at zero
// unless negative values are kept), convolved with a Gaussian of pc.beam_sigma bins when that
// is > 0, plus, with pc.residual_sigma > 0, the residual tau - K mu smoothed by a Gaussian of
// that many bins. An empty window (restore_facts wrote its gated counts and its status) has
// mu = 0, so with the residual on it becomes its smoothed counts; a fallback pixel keeps its
// gated input. Pixels still running reached the iteration cap.
// With step atoms (pc.param > 0: their e-folding length in bins, engine/deconv/step_atoms.hpp)
// mu holds the atoms' coefficients and the irf buffer the IRF convolved with the atom (its
// pc.irf_length taps), then the IRF itself: the window is synthesised as a * mu and clipped
// there, not before (a point behind a narrow IRF is a step minus a later one), and its
// residual is tau - K (a * mu) through the IRF itself, as the CPU's SblDeconvolver.
// Last, a window whose restoration ran away (engine/deconv/sbl.hpp: restoration_ran_away) is
// left as its gated input and marked a fallback.
#include "sbl_common.glsl"

// engine/deconv/sbl.hpp's kRunawayLightRatio and kRunawaySlackSigmas.
const float kRunawayLightRatio = 2.0, kRunawaySlackSigmas = 5.0;

// sum_j g(j - i) v(j) / sum_j g(j - i) over the window, g a Gaussian of sigma bins with
// ceil(3 sigma) taps each side (residual_smoothing_half_width).
#define SMOOTHED(result, v, i, sigma)                                       \
  {                                                                         \
    const int hw = int(ceil(3.0 * (sigma)));                                \
    float sum = 0.0, weight = 0.0;                                          \
    for (int j = max(0, (i) - hw); j <= min(int(T) - 1, (i) + hw); ++j) {   \
      const float g = exp(-0.5 * float((j - (i)) * (j - (i))) / ((sigma) * (sigma))); \
      sum += g * v(uint(j));                                                \
      weight += g;                                                          \
    }                                                                       \
    result = sum / weight;                                                  \
  }

void main() {
  if (!enter()) return;
  const uint s = status_index(pixel);
  uint state = uint(SCALAR(kState));
  const bool empty = state == kEmpty;
  const bool add_residual = pc.residual_sigma > 0.0 && state != kFallback;
  if (empty && !add_residual) return;  // restore_facts wrote the gated counts
  const bool add_beam = pc.beam_sigma > 0.0 && state != kFallback && !empty;
  if (state == kRunning) state = kNotConverged;
  const float scale = SCALAR(kScale);
  const bool have_mu = !empty && SCALAR(kHaveMu) > 0.0;
  const float step_bins = pc.param;
  const bool steps = step_bins > 0.0 && state != kFallback && !empty;
  const bool render = add_residual || add_beam || steps;
  const uint out_base = pixel * pc.nt + pc.window_start;
  const bool clip = pc.nonnegative != 0u && !steps;  // steps: clipped after the synthesis
  for (uint i = tid; i < T; i += gl_WorkGroupSize.x) {
    float v = 0.0;
    if (state == kFallback) v = max(0.0, tau_in[pixel * T + i]);
    else if (have_mu) v = clip ? max(0.0, MU(i) * scale) : MU(i) * scale;
    if (render) MU_PREV(i) = v;  // the posterior mean, in counts
    else restored[out_base + i] = v;
  }
  if (render) {
    sync();
    // The step atom's taps, as causal_decay_taps: exp(-k / step_bins) / their sum over
    // ceil(6 step_bins - 1e-3) taps.
    const int atom_taps = steps ? max(1, int(ceil(6.0 * step_bins - 1e-3))) : 0;
    if (steps) {  // MU_PREV = the steps' synthesis a * mu, clipped (the scaled mu is no longer needed)
      float atom_sum = 0.0;
      for (int k = 0; k < atom_taps; ++k) atom_sum += exp(-float(k) / step_bins);
      for (uint ut = tid; ut < T; ut += gl_WorkGroupSize.x) {
        const int t = int(ut);
        float acc = 0.0;
        for (int k = 0; k < min(atom_taps, t + 1); ++k) acc += exp(-float(k) / step_bins) * MU_PREV(uint(t - k));
        MU(ut) = acc / atom_sum;
      }
      sync();
      for (uint ut = tid; ut < T; ut += gl_WorkGroupSize.x)
        MU_PREV(ut) = pc.nonnegative != 0u ? max(0.0, MU(ut)) : MU(ut);
      sync();
    }
    // The IRF the window is blurred by: the irf buffer's first taps, or with steps the
    // instrument's own, after the convolved IRF's (which is atom_taps - 1 taps longer).
    const int first_tap = steps ? int(pc.irf_length) : 0;
    const int L = steps ? int(pc.irf_length) - atom_taps + 1 : int(pc.irf_length);
    const int o = int(pc.irf_origin), n = int(T);
    // WORK = tau - K y, with (K y)[t] = sum_k h[k] y[t - k + o] over the window.
    if (add_residual)
      for (uint ut = tid; ut < T; ut += gl_WorkGroupSize.x) {
        const int t = int(ut);
        float acc = 0.0;
        const int k_lo = max(0, t + o - n + 1), k_hi = min(L, t + o + 1);
        for (int k = k_lo; k < k_hi; ++k) acc += irf[first_tap + k] * MU_PREV(uint(t - k + o));
        WORK(ut) = tau_in[pixel * T + ut] - acc;
      }
    sync();
    // MU = the beam's rendering of the window.
    for (uint ut = tid; ut < T; ut += gl_WorkGroupSize.x) {
      float rendered = MU_PREV(ut);
      if (add_beam) SMOOTHED(rendered, MU_PREV, int(ut), pc.beam_sigma);
      MU(ut) = rendered;
    }
    sync();
    for (uint ui = tid; ui < T; ui += gl_WorkGroupSize.x) {
      float residual = 0.0;
      if (add_residual) SMOOTHED(residual, WORK, int(ui), pc.residual_sigma);
      const float v = MU(ui) + residual;
      restored[out_base + ui] = pc.nonnegative != 0u ? max(0.0, v) : v;
    }
  }
  // Each thread reads back the bins it wrote itself, so no barrier is needed before the sums.
  if (!empty && state != kFallback) {
    float light = 0.0, restored_light = 0.0;
    for (uint i = tid; i < T; i += gl_WorkGroupSize.x) {
      light += tau_in[pixel * T + i];
      restored_light += abs(restored[out_base + i]);
    }
    light = reduce_sum(light);
    restored_light = reduce_sum(restored_light);
    const float counts = max(light + uintBitsToFloat(status[s + 4u]) * float(T), 0.0);  // restore_facts' background
    if (restored_light > kRunawayLightRatio * max(light, 0.0) + kRunawaySlackSigmas * sqrt(counts + 1.0)) {
      for (uint i = tid; i < T; i += gl_WorkGroupSize.x) restored[out_base + i] = max(0.0, tau_in[pixel * T + i]);
      state = kFallback;
    }
  }
  if (tid == 0u && !empty) {
    const float sigma2 = SCALAR(kSigma2);
    status[s] = state;
    status[s + 1u] = state == kNotConverged ? pc.max_iterations : uint(SCALAR(kIterations));
    status[s + 2u] = state == kFallback ? 0u : uint(SCALAR(kM));
    status[s + 3u] = floatBitsToUint(scale > 0.0 ? sigma2 * scale * scale : sigma2);
  }
}
