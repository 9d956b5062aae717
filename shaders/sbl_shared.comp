#version 450
#extension GL_GOOGLE_include_directive : require
// SBL iteration, between sbl_posterior and sbl_update, once per neighbour (pc.neighbour) of
// the shared sparsity profile: that neighbour's posterior mean under this pixel's prior, by
// forward and backward substitution with the Cholesky factor sbl_posterior left in the
// scratch, and its share of MU2 (engine/deconv/sbl.cpp: the weighted mean of mu^2). One
// dispatch per neighbour keeps each invocation within lavapipe's loop budget.
#include "sbl_common.glsl"

void main() {
  if (!enter()) return;
  if (uint(SCALAR(kState)) != kRunning) return;
  if (float(pc.neighbour) >= SCALAR(kNeighbours)) return;  // a pixel at the grid's edge
  const uint m = uint(SCALAR(kM)), l = pc.neighbour;
  const float sigma2 = SCALAR(kSigma2);
  for (uint a = tid; a < m; a += gl_WorkGroupSize.x) NB_X(a) = sqrt(GAMMA(ACTIVE_BIN(a))) * NB_KT(l, ACTIVE_BIN(a)) / sigma2;
  sync();
  for (uint a = 0u; a < m; ++a) {
    if (tid == 0u) NB_X(a) /= LB_SCRATCH(a, 0u);
    sync();
    for (uint u = tid + 1u; u <= min(P, m - 1u - a); u += gl_WorkGroupSize.x) NB_X(a + u) -= LB_SCRATCH(a + u, u) * NB_X(a);
    sync();
  }
  for (uint step = 0u; step < m; ++step) {
    const uint a = m - 1u - step;
    if (tid == 0u) NB_X(a) /= LB_SCRATCH(a, 0u);
    sync();
    for (uint u = tid + 1u; u <= min(P, a); u += gl_WorkGroupSize.x) NB_X(a - u) -= LB_SCRATCH(a, u) * NB_X(a);
    sync();
  }
  const float w = profile_weight();
  for (uint a = tid; a < m; a += gl_WorkGroupSize.x) {
    const float mu = sqrt(GAMMA(ACTIVE_BIN(a))) * NB_X(a);
    MU2(a) += w * mu * mu;
  }
}
