#version 450
#extension GL_GOOGLE_include_directive : require
// LCT step 1: weight, resample t -> v and pad, as one gather. For scan point (ix, iy) and
// resampled bin i: work[i][iy][ix] = sum_k w[k] * cube[(ix * n + iy) * m + col[k]] over row i
// of the sparse resampling operator, whose values already hold the s(t)^2 or s(t)^4 weight of
// their column. work uses VkFFT's padded real layout (line_floats floats per x line, 2n lines
// per z plane); the rest of it was zeroed before this dispatch.
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Cube { float cube[]; };
layout(std430, binding = 1) readonly buffer RowStart { uint row_start[]; };
layout(std430, binding = 2) readonly buffer Cols { uint cols[]; };
layout(std430, binding = 3) readonly buffer Values { float values[]; };
layout(std430, binding = 4) writeonly buffer Work { float work[]; };

layout(push_constant) uniform Push {
  uint n;           // scan points per side
  uint m;           // time bins
  uint line_floats; // floats per padded x line
  uint pad0;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.n * pc.n * pc.m) return;
  const uint ix = id % pc.n;
  const uint iy = (id / pc.n) % pc.n;
  const uint i = id / (pc.n * pc.n);
  const uint base = (ix * pc.n + iy) * pc.m;
  float acc = 0.0;
  for (uint k = row_start[i]; k < row_start[i + 1]; ++k) acc += values[k] * cube[base + cols[k]];
  work[(i * 2u * pc.n + iy) * pc.line_floats + ix] = acc;
}
