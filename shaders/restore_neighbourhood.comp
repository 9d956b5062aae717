#version 450
#extension GL_GOOGLE_include_directive : require
// Restoration step 2 under SBL's shared profile (pc.neighbourhood > 0), one invocation per
// pixel for one window, after restore_facts: a window empty alone is tested again with its
// profile neighbours' counts and backgrounds summed in (restore_cube's neighbourhood test),
// and if that neighbourhood holds an echo it is restored after all; status word 7 marks it.
// It reads the counts and backgrounds restore_facts measured (status words 5 and 4), so a
// test costs one read per neighbour, not their background ranges and windows again. It
// writes only words 0 and 7 of its own pixel, which no other invocation reads.
#include "common.glsl"

layout(std430, binding = 0) buffer Status { uint status[]; };

#include "restoration_push.glsl"
#include "restoration_common.glsl"

void main() {
  const uint pixel = flat_index();
  if (pixel >= pc.pixel_count) return;
  const uint s = status_index(pixel);
  if (status[s] != kEmpty) return;
  const float bins = float(pc.window_bins);
  float counts = uintBitsToFloat(status[s + 5u]), expected = uintBitsToFloat(status[s + 4u]) * bins;
  for (ivec2 q = next_profile_neighbour(pixel, ivec2(-1)); q.x >= 0; q = next_profile_neighbour(pixel, q)) {
    const uint n = status_index(grid_pixel(q));
    counts += uintBitsToFloat(status[n + 5u]);
    expected += uintBitsToFloat(status[n + 4u]) * bins;
  }
  if (holds_echo(counts, expected)) {
    status[s] = kRestored;
    status[s + 7u] = 1u;
  }
}
