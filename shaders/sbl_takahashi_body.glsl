// Takahashi's recursion for the band ZB of Z = B^-1 from the Cholesky band LB, column by
// column from the last (LB and ZB are macros: the caller picks shared or storage-buffer
// memory). Included once per memory kind with TAKAHASHI_FN, LB and ZB defined.
#define Z_AT(i, k) ((i) >= (k) ? ZB(i, (i) - (k)) : ZB(k, (k) - (i)))
void TAKAHASHI_FN(uint m) {
  for (uint step = 0u; step < m; ++step) {
    const uint a = m - 1u - step;
    const uint hi = min(m, a + P + 1u);
    const float laa = LB(a, 0u);
    for (uint i = a + 1u + tid; i < hi; i += gl_WorkGroupSize.x) {
      float s = 0.0;
      for (uint k = a + 1u; k < hi; ++k) s += LB(k, k - a) * Z_AT(i, k);
      ZB(i, i - a) = -s / laa;
    }
    sync();
    float part = 0.0;
    for (uint k = a + 1u + tid; k < hi; k += gl_WorkGroupSize.x) part += LB(k, k - a) * ZB(k, k - a);
    const float s = reduce_sum(part);
    if (tid == 0u) ZB(a, 0u) = 1.0 / (laa * laa) - s / laa;
    sync();
  }
}
#undef Z_AT
