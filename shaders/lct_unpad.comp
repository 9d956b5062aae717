#version 450
#extension GL_GOOGLE_include_directive : require
// LCT step 5: keep the first octant, resample v -> t with the transpose of the resampling
// operator (stored row by row as mtx^T) and clamp at zero. Output volume [z][y][x].
#include "common.glsl"
#include "chunked.glsl"

CHUNKED_BUFFER(work, 0, readonly)
CHUNKED_READER(work)
layout(std430, binding = 8) readonly buffer RowStart { uint row_start[]; };
layout(std430, binding = 9) readonly buffer Cols { uint cols[]; };
layout(std430, binding = 10) readonly buffer Values { float values[]; };
layout(std430, binding = 11) writeonly buffer Vol { float volume[]; };

layout(push_constant) uniform Push {
  uint n;
  uint m;
  uint line_floats;
  uint chunk_floats;
  uint x_stride;     // 1: real-to-complex layout; 2: complex layout (real parts)
  uint pad1, pad2, pad3;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.n * pc.n * pc.m) return;
  const uint ix = id % pc.n;
  const uint iy = (id / pc.n) % pc.n;
  const uint z = id / (pc.n * pc.n);
  float acc = 0.0;
  for (uint k = row_start[z]; k < row_start[z + 1]; ++k)
    acc += values[k] * work_load((cols[k] * 2u * pc.n + iy) * pc.line_floats + ix * pc.x_stride, pc.chunk_floats);
  volume[id] = max(acc, 0.0);
}
