#version 450
#extension GL_GOOGLE_include_directive : require
// LCT step 1: weight, resample t -> v and pad, as one gather. For scan point (ix, iy) and
// resampled bin i: work[i][iy][ix] = sum_k w[k] * cube[(ix * n + iy) * m + col[k]] over row i
// of the sparse resampling operator, whose values already hold the s(t)^2 or s(t)^4 weight of
// their column. work uses VkFFT's padded real layout (line_floats floats per x line, 2n lines
// per z plane, split in chunks), or the complex layout (real parts at x_stride 2) where the
// grid is split over several bindings; the rest of it was zeroed before this dispatch.
#include "common.glsl"
#include "chunked.glsl"

layout(std430, binding = 0) readonly buffer Cube { float cube[]; };
layout(std430, binding = 1) readonly buffer RowStart { uint row_start[]; };
layout(std430, binding = 2) readonly buffer Cols { uint cols[]; };
layout(std430, binding = 3) readonly buffer Values { float values[]; };
CHUNKED_BUFFER(work, 4, writeonly)
CHUNKED_WRITER(work)

layout(push_constant) uniform Push {
  uint n;           // scan points per side
  uint m;           // time bins
  uint line_floats; // floats per padded x line
  uint chunk_floats; // floats per work chunk
  uint x_stride;     // 1: real-to-complex layout; 2: complex layout (real parts)
  uint pad1, pad2, pad3;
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
  work_store((i * 2u * pc.n + iy) * pc.line_floats + ix * pc.x_stride, pc.chunk_floats, acc);
}
