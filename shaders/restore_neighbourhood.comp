#version 450
#extension GL_GOOGLE_include_directive : require
// Restoration step 2 under SBL's shared profile, one invocation per pixel for one window,
// after restore_facts, with the profile neighbours' counts and backgrounds summed in (it
// reads the counts and backgrounds restore_facts measured, status words 5 and 4, so a test
// costs one read per neighbour, not their background ranges and windows again):
//   - where pc.neighbourhood > 0, a window empty alone is tested again on that neighbourhood
//     (restore_cube's neighbourhood test), and if it holds an echo it is restored after all;
//     status word 7 marks it;
//   - where pc.param > 0 (SblSettings::starved_photons), a window to be restored whose
//     neighbourhood holds fewer signal photons than that (counts above the backgrounds) is
//     photon-starved: status word 8 becomes the wider radius | kStarvedWindow, which sbl_init
//     and sbl_update read (restore_cube's starved test).
// It writes only words 0, 7 and 8 of its own pixel, which no other invocation reads.
#include "common.glsl"

layout(std430, binding = 0) buffer Status { uint status[]; };

#include "restoration_push.glsl"
#include "restoration_common.glsl"

void main() {
  const uint pixel = flat_index();
  if (pixel >= pc.pixel_count) return;
  const uint s = status_index(pixel);
  const bool test_starved = pc.param > 0.0;
  if (status[s] != kEmpty && !test_starved) return;
  const float bins = float(pc.window_bins);
  float counts = uintBitsToFloat(status[s + 5u]), expected = uintBitsToFloat(status[s + 4u]) * bins;
  const int r = int(pc.neighbourhood);
  for (ivec2 q = next_profile_neighbour(pixel, r, ivec2(-1)); q.x >= 0; q = next_profile_neighbour(pixel, r, q)) {
    const uint n = status_index(grid_pixel(q));
    counts += uintBitsToFloat(status[n + 5u]);
    expected += uintBitsToFloat(status[n + 4u]) * bins;
  }
  if (status[s] == kEmpty && r > 0 && holds_echo(counts, expected)) {
    status[s] = kRestored;
    status[s + 7u] = 1u;
  }
  if (test_starved && status[s] != kEmpty && counts - expected < pc.param) status[s + 8u] = uint(r + 1) | kStarvedWindow;
}
