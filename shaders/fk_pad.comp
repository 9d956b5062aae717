#version 450
#extension GL_GOOGLE_include_directive : require
// f-k step 1: amplitude sqrt(max(0, tau * s(t)^2)) of every bin, padded into the first octant
// of the 2M x 2N x 2N grid (zeroed before this dispatch). Work layout [z][y][x]: real lines of
// 2 (2N / 2 + 1) floats for the real-to-complex transform, or complex lines of 4N floats.
#include "common.glsl"
#include "chunked.glsl"

layout(std430, binding = 0) readonly buffer Cube { float cube[]; };
CHUNKED_BUFFER(work, 1, writeonly)
CHUNKED_WRITER(work)

layout(push_constant) uniform Push {
  uint n, m;
  uint chunk_floats;
  uint real_layout;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.n * pc.n * pc.m) return;
  const uint ix = id % pc.n;
  const uint iy = (id / pc.n) % pc.n;
  const uint t = id / (pc.n * pc.n);
  const float s = pc.m > 1u ? float(t) / float(pc.m - 1u) : 0.0;
  const float v = cube[(ix * pc.n + iy) * pc.m + t] * s * s;
  const float amplitude = sqrt(max(v, 0.0));
  if (pc.real_layout != 0u) work_store((t * 2u * pc.n + iy) * 2u * (pc.n + 1u) + ix, pc.chunk_floats, amplitude);
  else work_store2((t * 2u * pc.n + iy) * 2u * pc.n + ix, pc.chunk_floats, vec2(amplitude, 0.0));
}
