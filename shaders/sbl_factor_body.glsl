// The factorisation of one SBL iteration on the band LB (a macro: the caller picks shared or
// storage-buffer memory): assemble LB(r, d) = B(r, r - d), banded Cholesky, then WORK <- B^-1 g
// K^T tau / sigma^2 by forward and backward substitution. False when B is not numerically
// positive definite. Included once per memory kind with FACTOR_FN and LB defined.
bool FACTOR_FN(uint m, float sigma2) {
  // Assemble the band: LB(r, d) = B(r, r - d).
  for (uint r = tid; r < m; r += gl_WorkGroupSize.x) {
    const uint br = ACTIVE_BIN(r);
    const float gr = sqrt(GAMMA(br));
    for (uint d = 0u; d <= P; ++d) {
      float v = 0.0;
      if (d <= r) {
        const uint bc = ACTIVE_BIN(r - d);
        if (br - bc <= P) v = gr * sqrt(GAMMA(bc)) * gram(bc, br) / sigma2;
      }
      LB(r, d) = v + (d == 0u ? 1.0 : 0.0);
    }
  }
  sync();
  // Right-looking banded Cholesky.
  for (uint j = 0u; j < m; ++j) {
    if (tid == 0u) {
      const float d = LB(j, 0u);
      if (!(d > 0.0) || isinf(d)) failed = true;
      else LB(j, 0u) = sqrt(d);
    }
    sync();
    if (failed) break;
    const uint q = min(P, m - 1u - j);
    const float ljj = LB(j, 0u);
    for (uint u = tid + 1u; u <= q; u += gl_WorkGroupSize.x) LB(j + u, u) /= ljj;
    sync();
    // Trailing triangle, one row u (1 <= u <= q) of it per thread at a time: rows are taken
    // in pairs (u, q + 1 - u) so that every thread does about the same number of entries.
    const uint half_rows = (q + 1u) / 2u;
    for (uint r = tid; r < half_rows; r += gl_WorkGroupSize.x) {
      for (uint side = 0u; side < 2u; ++side) {
        const uint u = side == 0u ? r + 1u : q - r;
        if (side == 1u && u == r + 1u) break;  // the middle row of an odd q, done once
        const float lu = LB(j + u, u);
        for (uint v = 1u; v <= u; ++v) LB(j + u, u - v) -= lu * LB(j + v, v);
      }
    }
    sync();
  }
  if (failed) return false;
  // Forward substitution L w = g K^T tau / sigma^2 (column by column).
  for (uint a = tid; a < m; a += gl_WorkGroupSize.x) WORK(a) = sqrt(GAMMA(ACTIVE_BIN(a))) * KT(ACTIVE_BIN(a)) / sigma2;
  sync();
  for (uint a = 0u; a < m; ++a) {
    if (tid == 0u) WORK(a) /= LB(a, 0u);
    sync();
    for (uint u = tid + 1u; u <= min(P, m - 1u - a); u += gl_WorkGroupSize.x) WORK(a + u) -= LB(a + u, u) * WORK(a);
    sync();
  }
  // Backward substitution L^T x = w.
  for (uint step = 0u; step < m; ++step) {
    const uint a = m - 1u - step;
    if (tid == 0u) WORK(a) /= LB(a, 0u);
    sync();
    for (uint u = tid + 1u; u <= min(P, a); u += gl_WorkGroupSize.x) WORK(a - u) -= LB(a, u) * WORK(a);
    sync();
  }
  return true;
}
