// Shared by the restoration kernels (mirrors engine/deconv/restoration.cpp). Per (window,
// pixel) the status buffer holds kStatusWords words from pc.status_offset:
//   0 state, 1 iterations, 2 active bins, 3 sigma^2 (float bits), 4 background (float bits),
//   5 window counts (float bits), 6 sum of max(0, counts - background) (float bits), 7 1 when
//   the window was empty alone and restored on its neighbourhood's echo (SBL).
// The tau buffer holds the window's background-subtracted counts, pixel-major (T per pixel);
// kernels that restore bin by bin dispatch one invocation per (pixel, bin).
// lavapipe ends every shader invocation after 65535 loop iterations in total (all loops
// together; gallivm's LP_MAX_TGSI_LOOP_ITERATIONS), silently: per-invocation loops here are
// kept to one window or one IRF length.
const uint kEmpty = 0u, kConverged = 1u, kNotConverged = 2u, kFallback = 3u, kRestored = 4u;
const uint kStatusWords = 8u;

uint status_index(uint pixel) { return pc.status_offset + pixel * kStatusWords; }
