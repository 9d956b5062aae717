#version 450
#extension GL_GOOGLE_include_directive : require
// SBL step 1 (once per pixel and window): scale to the window's largest count, the per-bin
// noise weights and K^T W K (NoiseModel::Poisson), K^T tau (K^T W tau), the noise variance and
// its floor, and the matched-filter start (bins that correlate
// positively with the IRF, with the squared amplitude of a lone return as prior variance).
#include "sbl_common.glsl"

void main() {
  if (!enter()) return;
  const uint s = status_index(pixel);
  const bool empty = status[s] == kEmpty;
  const float noise_variance = uintBitsToFloat(status[s + 3u]);
  float local_max = 0.0;
  for (uint i = tid; i < T; i += gl_WorkGroupSize.x) {
    const float v = tau_in[pixel * T + i];
    TAU(i) = v;
    local_max = max(local_max, abs(v));
    MU(i) = 0.0;
    MU_PREV(i) = 0.0;
    GAMMA(i) = 0.0;
  }
  const float scale = reduce_max(local_max);
  if (empty || !(scale > 0.0) || isinf(scale)) {
    if (tid == 0u) {
      SCALAR(kState) = float(empty ? kEmpty : kConverged);
      SCALAR(kSigma2) = noise_variance;
      SCALAR(kScale) = 0.0;
      SCALAR(kHaveMu) = 0.0;
      SCALAR(kIterations) = 0.0;
      SCALAR(kM) = 0.0;
    }
    return;
  }
  sync();
  float sum2 = 0.0;
  for (uint i = tid; i < T; i += gl_WorkGroupSize.x) {
    const float v = TAU(i) / scale;
    TAU(i) = v;
    sum2 += v * v;
  }
  const float tau_norm2 = reduce_sum(sum2);
  // The model-error floor (SblSettings::model_error, squared on the host), in the units of tau: its largest count is 1.
  const float floor_value = pc.noise_floor;
  const int L = int(pc.irf_length), o = int(pc.irf_origin), n = int(T);
  if (per_bin_noise()) {
    // photon_bin_variance: the mean count of tau + background over bins i - h .. i + h,
    // floored, as the weight w = sigma^2 / variance; then K^T W K's band,
    // (i, i + d) = sum_t h[t - i + o] h[t - i - d + o] w[t] over the window.
    const float bg = uintBitsToFloat(status[s + 4u]);
    const int h = int(max(pc.noise_half_width, kMinVarianceHalfWidth));
    // One photon in the 2h + 1 bins averaged, the background, or a fraction of the window's.
    const float floor_variance = max(max(bg, pc.bin_variance_floor * noise_variance), 1.0 / float(2 * h + 1));
    for (uint ui = tid; ui < T; ui += gl_WorkGroupSize.x) {
      const int i = int(ui), lo = max(0, i - h), hi = min(n - 1, i + h);
      float sum = 0.0;
      for (int u = lo; u <= hi; ++u) sum += tau_in[pixel * T + uint(u)];
      BIN_WEIGHT(ui) = noise_variance / max(sum / float(hi - lo + 1) + bg, floor_variance);
    }
    sync();
    for (uint ui = tid; ui < T; ui += gl_WorkGroupSize.x) {
      const int i = int(ui);
      for (uint d = 0u; d <= P; ++d) {
        const int j = i + int(d);
        float acc = 0.0;
        const int t_lo = max(0, j - o), t_hi = j < n ? min(n, i - o + L) : 0;
        for (int t = t_lo; t < t_hi; ++t) acc += irf[t - i + o] * irf[t - j + o] * BIN_WEIGHT(uint(t));
        WEIGHTED_GRAM(ui, d) = acc;
      }
    }
  }
  // The data's weight at bin t: 1, or the per-bin noise's.
  #define DATA_WEIGHT(t) (per_bin_noise() ? BIN_WEIGHT(t) : 1.0)
  for (uint ui = tid; ui < T; ui += gl_WorkGroupSize.x) {
    const int i = int(ui);
    float acc = 0.0;
    const int k_lo = max(0, o - i), k_hi = min(L, n - i + o);
    for (int k = k_lo; k < k_hi; ++k) acc += irf[k] * TAU(uint(i + k - o)) * DATA_WEIGHT(uint(i + k - o));
    KT(ui) = acc;
  }
  // The profile neighbours (next_profile_neighbour, in restore_cube's order) within the
  // window's radius (status word 8: pc.neighbourhood, the widest, sizes the scratch): their
  // K^T tau, scaled like this pixel's. With the aligned profile (pc.neighbour: the largest
  // shift) each neighbour's window is read shifted by its onset's lag behind this pixel's
  // (status word 9, restore_facts), zero where the shift leaves the window: shift_window.
  uint neighbours = 0u;
  const int r = int(status[s + 8u] & 0xffffu);
  const int max_lag = int(pc.neighbour), own_onset = int(status[s + 9u]);
  for (ivec2 q = next_profile_neighbour(pixel, r, ivec2(-1)); q.x >= 0; q = next_profile_neighbour(pixel, r, q)) {
    const uint nb = grid_pixel(q) * T;
    const int lag = clamp(int(status[status_index(grid_pixel(q)) + 9u]) - own_onset, -max_lag, max_lag);
    for (uint ui = tid; ui < T; ui += gl_WorkGroupSize.x) {
      const int i = int(ui);
      float acc = 0.0;
      const int k_lo = max(0, o - i), k_hi = min(L, n - i + o);
      for (int k = k_lo; k < k_hi; ++k) {
        const int t = i + k - o, from = t + lag;
        if (from >= 0 && from < n) acc += irf[k] * tau_in[nb + uint(from)] * DATA_WEIGHT(uint(t));
      }
      NB_KT(neighbours, ui) = acc / scale;
    }
    ++neighbours;
  }
  if (tid == 0u) SCALAR(kNeighbours) = float(neighbours);
  sync();
  // Matched-filter start on the shared profile: bins whose weighted mean K^T tau is positive,
  // with the weighted mean squared amplitude of a lone return as prior variance.
  const float w = 1.0 / (1.0 + float(neighbours));
  for (uint ui = tid; ui < T; ui += gl_WorkGroupSize.x) {
    float kt = KT(ui), kt2 = KT(ui) * KT(ui);
    for (uint l = 0u; l < neighbours; ++l) {
      kt += NB_KT(l, ui);
      kt2 += NB_KT(l, ui) * NB_KT(l, ui);
    }
    const float d = gram(ui, ui);
    GAMMA(ui) = kt > 0.0 && d > 0.0 ? w * kt2 / (d * d) : 0.0;
  }
  sync();
  if (tid == 0u) {
    uint m = 0u;
    for (uint i = 0u; i < T; ++i)
      if (GAMMA(i) > 0.0) { ACTIVE(m) = float(i); ++m; }
    SCALAR(kM) = float(m);
    SCALAR(kSigma2) = max(noise_variance / (scale * scale), floor_value);
    SCALAR(kFloor) = floor_value;
    SCALAR(kTauNorm2) = tau_norm2;
    SCALAR(kScale) = scale;
    SCALAR(kIterations) = 0.0;
    SCALAR(kHaveMu) = 0.0;
    SCALAR(kNoiseVariance) = noise_variance;
    SCALAR(kState) = float(m > 0u ? kRunning : kConverged);
  }
}
