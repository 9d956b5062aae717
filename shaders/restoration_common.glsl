// Shared by the restoration kernels (mirrors engine/deconv/restoration.cpp). Per (window,
// pixel) the status buffer holds kStatusWords words from pc.status_offset:
//   0 state, 1 iterations, 2 active bins, 3 sigma^2 (float bits), 4 background (float bits),
//   5 window counts (float bits), 6 sum of max(0, counts - background) (float bits), 7 1 when
//   the window was empty alone and restored on its neighbourhood's echo (SBL), 8 the radius of
//   SBL's shared profile for the window, | kStarvedWindow where it was restored as
//   photon-starved (one grid step wider, the coupling range halved), 9 the window's onset bin
//   where SBL aligns its shared profile (profile_alignment.hpp's window_onset_bin; else 0).
// The tau buffer holds the window's background-subtracted counts, pixel-major (T per pixel);
// kernels that restore bin by bin dispatch one invocation per (pixel, bin).
// lavapipe ends every shader invocation after 65535 loop iterations in total (all loops
// together; gallivm's LP_MAX_TGSI_LOOP_ITERATIONS), silently: per-invocation loops here are
// kept to one window or one IRF length.
const uint kEmpty = 0u, kConverged = 1u, kNotConverged = 2u, kFallback = 3u, kRestored = 4u;
const uint kStatusWords = 10u;
const uint kStarvedWindow = 1u << 16;

uint status_index(uint pixel) { return pc.status_offset + pixel * kStatusWords; }

// The empty test (engine/deconv/restoration.cpp's holds_echo): a window's counts above its
// expected background by more than pc.empty_sigma Poisson standard deviations.
bool holds_echo(float counts, float expected) {
  return counts - expected > pc.empty_sigma * sqrt(expected + 1.0);
}

// SBL's shared-profile neighbourhood of a pixel, in the order of engine/deconv/restoration.cpp's
// for_each_neighbour: the scan points within r grid steps (|dx| + |dy| <= r),
// the pixel itself left out. One step of the walk: from q = ivec2(-1) to the first neighbour,
// from a neighbour to the next, and to ivec2(-1) after the last. Its loop visits each point of
// the (2r + 1)^2 box once over the whole walk, which lavapipe's loop budget counts.
ivec2 next_profile_neighbour(uint pixel, int r, ivec2 q) {
  if (r <= 0) return ivec2(-1);
  const ivec2 p = ivec2(int(pixel / pc.grid_ny), int(pixel % pc.grid_ny));
  const ivec2 lo = max(ivec2(0), p - r), hi = min(ivec2(int(pc.grid_nx), int(pc.grid_ny)) - 1, p + r);
  if (q.x < 0) q = ivec2(lo.x, lo.y - 1);
  for (;;) {
    if (++q.y > hi.y) {
      q.y = lo.y;
      if (++q.x > hi.x) return ivec2(-1);
    }
    const int steps = abs(q.x - p.x) + abs(q.y - p.y);
    if (steps != 0 && steps <= r) return q;
  }
}

uint grid_pixel(ivec2 q) { return uint(q.x) * pc.grid_ny + uint(q.y); }
