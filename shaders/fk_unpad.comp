#version 450
#extension GL_GOOGLE_include_directive : require
// f-k step 5: the first octant's squared magnitude, volume [z][y][x].
#include "common.glsl"
#include "chunked.glsl"

CHUNKED_BUFFER(work, 0, readonly)
CHUNKED_READER(work)
layout(std430, binding = 8) writeonly buffer Vol { float volume[]; };

layout(push_constant) uniform Push {
  uint n, m;
  uint chunk_floats;
  uint pad0;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.n * pc.n * pc.m) return;
  const uint ix = id % pc.n;
  const uint iy = (id / pc.n) % pc.n;
  const uint z = id / (pc.n * pc.n);
  const vec2 v = work_load2((z * 2u * pc.n + iy) * 2u * pc.n + ix, pc.chunk_floats);
  volume[id] = dot(v, v);
}
