#version 450
#extension GL_GOOGLE_include_directive : require
// SBL iteration, second half: the band of Z = B^-1 from the Cholesky factor (Takahashi's
// recursion, column by column from the last), Sigma_ii = gamma_i Z_ii, the hyperparameter
// update (majorise-minimise, MacKay or EM), the learned noise if asked for, the coupled prior
// (prior_coupling.hpp) and relative pruning into the next active set.
#include "sbl_common.glsl"

// While the band fits (band_fits_shared), the factor is copied into shared memory and Z's
// band is built there; otherwise both stay in the pixel's scratch.
shared float lb_shared[kSharedBandFloats];
shared float zb_shared[kSharedBandFloats];

#define TAKAHASHI_FN takahashi_in_shared
#define LB(r, d) lb_shared[(r) * (P + 1u) + (d)]
#define ZB(r, d) zb_shared[(r) * (P + 1u) + (d)]
#include "sbl_takahashi_body.glsl"
#undef LB
#undef ZB
#undef TAKAHASHI_FN
#define TAKAHASHI_FN takahashi_in_scratch
#define LB LB_SCRATCH
#define ZB ZB_SCRATCH
#include "sbl_takahashi_body.glsl"
#undef LB
#undef ZB
#undef TAKAHASHI_FN

void main() {
  if (!enter()) return;
  if (uint(SCALAR(kState)) != kRunning) return;
  const uint m = uint(SCALAR(kM));
  const bool in_shared = band_fits_shared(m);
  if (in_shared) {
    for (uint i = tid; i < m * (P + 1u); i += gl_WorkGroupSize.x) lb_shared[i] = LB_SCRATCH(i / (P + 1u), i % (P + 1u));
    sync();
    takahashi_in_shared(m);
  } else {
    takahashi_in_scratch(m);
  }
  // New gamma of the active bins into WORK; sum of (1 - Sigma_ii / gamma_i).
  float well_sum = 0.0, kt_mu = 0.0;
  for (uint a = tid; a < m; a += gl_WorkGroupSize.x) {
    const uint b = ACTIVE_BIN(a);
    const float g_old = GAMMA(b);
    const float sdiag = g_old * (in_shared ? zb_shared[a * (P + 1u)] : ZB_SCRATCH(a, 0u));
    const float well = clamp(1.0 - sdiag / g_old, 1e-12, 1.0);
    well_sum += well;
    const float mu = MU(b);
    kt_mu += mu * KT(b);
    const float mackay = MU2(a) / well;  // the shared profile's evidence, mu^2 when alone
    WORK(a) = pc.update == 0u ? sqrt(g_old * mackay) : pc.update == 1u ? mackay : MU2(a) + sdiag;
  }
  well_sum = reduce_sum(well_sum);
  kt_mu = reduce_sum(kt_mu);
  if (pc.learned_noise != 0u) {
    // |tau - K mu|^2 = |tau|^2 - 2 mu.K^T tau + mu.K^T K mu (banded product)
    float quad = 0.0;
    for (uint i = tid; i < T; i += gl_WorkGroupSize.x) {
      if (MU(i) == 0.0) continue;
      float row = gram(i, i) * MU(i);
      for (uint d = 1u; d <= P; ++d) {
        if (i + d < T) row += gram(i, i + d) * MU(i + d);
        if (d <= i) row += gram(i - d, i) * MU(i - d);
      }
      quad += MU(i) * row;
    }
    quad = reduce_sum(quad);
    if (tid == 0u) {
      const float resid = max(0.0, SCALAR(kTauNorm2) - 2.0 * kt_mu + quad);
      SCALAR(kSigma2) = max(resid / max(1.0, float(T) - well_sum), SCALAR(kFloor));
    }
  }
  sync();
  // Coupled prior (neighbours share variance: averaged, where bins next to the active set may
  // rejoin it, or their precisions averaged, where they may not), or independent bins; then
  // pruning relative to the largest.
  if (pc.coupling > 0.0) {
    for (uint i = tid; i < T; i += gl_WorkGroupSize.x) MU_PREV(i) = 0.0;  // "fresh" gamma on all bins
    sync();
    for (uint a = tid; a < m; a += gl_WorkGroupSize.x) MU_PREV(ACTIVE_BIN(a)) = WORK(a);
    sync();
    float gmax = 0.0;
    const float beta = pc.coupling;
    // The bins earlier and later than a bin that share its variance (SblSettings::coupling_range,
    // coupling_later()), packed as earlier | later << 16, and what they average
    // (SblSettings::coupling_average; prior_coupling.cpp is the CPU twin): precisions (bit 31),
    // or with bit 15 as well the two weighted by each bin's certainty.
    int earlier = int(pc.coupling_range & 0x7fffu), later = int((pc.coupling_range >> 16) & 0x7fffu);
    const int n = int(T);
    // A photon-starved window couples over half the range, rounded half up, by
    // sbl_settings_for_starved_windows' rule: (bins + 1) / 2, so a range of 1 bin stays 1.
    if ((status[status_index(pixel) + 8u] & kStarvedWindow) != 0u) {
      earlier = (earlier + 1) / 2;
      later = (later + 1) / 2;
    }
    const bool precisions = (pc.coupling_range >> 31) != 0u;
    const bool by_certainty = precisions && ((pc.coupling_range >> 15) & 1u) != 0u;
    const float norm = 1.0 + float(earlier + later) * beta;
    float most_certain = 0.0;
    if (by_certainty) {
      // Each bin's 1 - Sigma_ii / gamma_i = 1 - Z_ii into MU2, by bin (its mu^2 by active index
      // was read above; sbl_posterior writes it afresh), 0 where pruned; Z still holds.
      for (uint i = tid; i < T; i += gl_WorkGroupSize.x) MU2(i) = 0.0;
      sync();
      for (uint a = tid; a < m; a += gl_WorkGroupSize.x) {
        const float z = in_shared ? zb_shared[a * (P + 1u)] : ZB_SCRATCH(a, 0u);
        const float certainty = clamp(1.0 - z, 1e-12, 1.0);  // Sigma_ii / gamma_i = Z_ii
        MU2(ACTIVE_BIN(a)) = certainty;
        most_certain = max(most_certain, certainty);
      }
      most_certain = reduce_max(most_certain);
      sync();
    }
    if (precisions) {
      // alpha = 1 / (C^T fresh) into WORK (free once fresh is in MU_PREV), -1 where no fresh
      // variance reaches: C^T swaps the sides.
      for (uint j = tid; j < T; j += gl_WorkGroupSize.x) {
        float side = 0.0;
        for (int d = 1; d <= max(earlier, later); ++d) {
          if (d <= later && int(j) - d >= 0) side += MU_PREV(j - uint(d));
          if (d <= earlier && int(j) + d < n) side += MU_PREV(j + uint(d));
        }
        const float w = (MU_PREV(j) + beta * side) / norm;
        WORK(j) = w > 0.0 ? 1.0 / w : -1.0;
      }
      sync();
    }
    for (uint i = tid; i < T; i += gl_WorkGroupSize.x) {
      float g;
      if (precisions) {
        // gamma = 1 / (C alpha), 0 where any bin it shares with has no support.
        bool unsupported = WORK(i) < 0.0;
        float side = 0.0;
        for (int d = 1; d <= max(earlier, later); ++d) {
          if (d <= earlier && int(i) - d >= 0) { side += WORK(i - uint(d)); unsupported = unsupported || WORK(i - uint(d)) < 0.0; }
          if (d <= later && int(i) + d < n) { side += WORK(i + uint(d)); unsupported = unsupported || WORK(i + uint(d)) < 0.0; }
        }
        const float mean_precision = (WORK(i) + beta * side) / norm;
        g = unsupported || !(mean_precision > 0.0) || isinf(mean_precision) ? 0.0 : 1.0 / mean_precision;
        if (by_certainty) {
          float variances = 0.0;
          for (int d = 1; d <= max(earlier, later); ++d) {
            if (d <= earlier && int(i) - d >= 0) variances += MU_PREV(i - uint(d));
            if (d <= later && int(i) + d < n) variances += MU_PREV(i + uint(d));
          }
          // pc.param: SblSettings::certainty_power (prior_coupling.cpp's sharpened weight).
          const float relative = most_certain > 0.0 ? MU2(i) / most_certain : 0.0;
          const float weight = pc.param == 1.0 || relative <= 0.0 ? relative : pow(relative, pc.param);
          g = weight * g + (1.0 - weight) * (MU_PREV(i) + beta * variances) / norm;
        }
      } else {
        float side = 0.0;
        for (int d = 1; d <= max(earlier, later); ++d) {
          if (d <= earlier && int(i) - d >= 0) side += MU_PREV(i - uint(d));
          if (d <= later && int(i) + d < n) side += MU_PREV(i + uint(d));
        }
        g = (MU_PREV(i) + beta * side) / norm;
      }
      GAMMA(i) = g;
      gmax = max(gmax, g);
    }
    gmax = reduce_max(gmax);
    sync();
    if (tid == 0u) {
      uint kept = 0u;
      for (uint i = 0u; i < T; ++i) {
        if (GAMMA(i) >= pc.prune_threshold * gmax && GAMMA(i) > 0.0) { ACTIVE(kept) = float(i); ++kept; }
        else GAMMA(i) = 0.0;
      }
      SCALAR(kM) = float(kept);
      if (kept == 0u) { SCALAR(kState) = float(kConverged); SCALAR(kHaveMu) = 0.0; }
    }
  } else {
    float gmax = 0.0;
    for (uint a = tid; a < m; a += gl_WorkGroupSize.x) gmax = max(gmax, WORK(a));
    gmax = reduce_max(gmax);
    sync();
    if (tid == 0u) {
      uint kept = 0u;
      for (uint a = 0u; a < m; ++a) {
        const uint b = ACTIVE_BIN(a);
        if (WORK(a) >= pc.prune_threshold * gmax && WORK(a) > 0.0) { GAMMA(b) = WORK(a); ACTIVE(kept) = float(b); ++kept; }
        else GAMMA(b) = 0.0;
      }
      SCALAR(kM) = float(kept);
      if (kept == 0u) { SCALAR(kState) = float(kConverged); SCALAR(kHaveMu) = 0.0; }
    }
  }
}
