#version 450
#extension GL_GOOGLE_include_directive : require
// SBL iteration, first half: B = I + G K^T K G / sigma^2 on the active set (banded, half-
// bandwidth p), its banded Cholesky (right-looking, the trailing triangle updated by all
// threads), mu = G B^-1 G K^T tau / sigma^2 by forward and backward substitution
// (sbl_factor_body.glsl), the pixel's share of the profile's mean mu^2, and the convergence
// test on the change of mu. pc.param: the iteration number (1-based).
#include "sbl_common.glsl"

shared bool failed;
// A small band (m (p + 1) floats) is factored in shared memory and then stored for
// sbl_update; a larger one works in the pixel's scratch.
shared float lb_shared[kSharedBandFloats];

#define LB_SHARED(r, d) lb_shared[(r) * (P + 1u) + (d)]
#define FACTOR_FN factor_in_shared
#define LB LB_SHARED
#include "sbl_factor_body.glsl"
#undef LB
#undef FACTOR_FN
#define FACTOR_FN factor_in_scratch
#define LB LB_SCRATCH
#include "sbl_factor_body.glsl"
#undef LB
#undef FACTOR_FN

void main() {
  if (!enter()) return;
  if (uint(SCALAR(kState)) != kRunning) return;  // converged pixels stop working
  const uint m = uint(SCALAR(kM));
  const float sigma2 = SCALAR(kSigma2);
  const uint iteration = uint(pc.param);
  if (tid == 0u) { SCALAR(kIterations) = float(iteration); failed = false; }
  const bool in_shared = band_fits_shared(m);
  bool factored;
  if (in_shared) factored = factor_in_shared(m, sigma2);
  else factored = factor_in_scratch(m, sigma2);
  if (!factored) {
    if (tid == 0u) SCALAR(kState) = float(kFallback);
    return;
  }
  if (in_shared) {
    for (uint i = tid; i < m * (P + 1u); i += gl_WorkGroupSize.x) LB_SCRATCH(i / (P + 1u), i % (P + 1u)) = lb_shared[i];
    sync();
  }
  // mu on all bins, its change, finiteness.
  for (uint i = tid; i < T; i += gl_WorkGroupSize.x) { MU_PREV(i) = MU(i); MU(i) = 0.0; }
  sync();
  float bad = 0.0;
  const float w = profile_weight();
  for (uint a = tid; a < m; a += gl_WorkGroupSize.x) {
    const float mu = sqrt(GAMMA(ACTIVE_BIN(a))) * WORK(a);
    if (isnan(mu) || isinf(mu)) bad = 1.0;
    MU(ACTIVE_BIN(a)) = mu;
    MU2(a) = w * mu * mu;  // sbl_shared adds the neighbours'
  }
  sync();
  float mu_max = 0.0, change = 0.0;
  for (uint i = tid; i < T; i += gl_WorkGroupSize.x) {
    mu_max = max(mu_max, abs(MU(i)));
    change = max(change, abs(MU(i) - MU_PREV(i)));
  }
  const float any_bad = reduce_max(bad);
  mu_max = reduce_max(mu_max);
  change = reduce_max(change);
  if (tid == 0u) {
    if (any_bad > 0.0) {
      SCALAR(kState) = float(kFallback);
    } else {
      SCALAR(kHaveMu) = 1.0;
      if (iteration > 1u && mu_max > 0.0 && change / mu_max < pc.tolerance) SCALAR(kState) = float(kConverged);
    }
  }
}
