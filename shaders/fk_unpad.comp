#version 450
#extension GL_GOOGLE_include_directive : require
// f-k step 5: the first octant's squared magnitude, volume [z][y][x].
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Work { vec2 work[]; };
layout(std430, binding = 1) writeonly buffer Vol { float volume[]; };

layout(push_constant) uniform Push {
  uint n, m;
  uint pad0, pad1;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.n * pc.n * pc.m) return;
  const uint ix = id % pc.n;
  const uint iy = (id / pc.n) % pc.n;
  const uint z = id / (pc.n * pc.n);
  const vec2 v = work[(z * 2u * pc.n + iy) * 2u * pc.n + ix];
  volume[id] = dot(v, v);
}
