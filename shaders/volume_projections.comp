#version 450
#extension GL_GOOGLE_include_directive : require
// The pictures' inputs, computed where the volume lives: maximum-intensity projections over
// slices [first, first + count) and the slice of each column's maximum. The device twin of
// project_volume (engine/render/projections.cpp): same display orientation (x flipped), same
// comparisons (a NaN voxel never wins, the first slice wins ties), so the two agree exactly
// on the same volume. One invocation per output pixel, looping over the projected axis;
// mode 0: front view and peak slice, 1: top view (max over y), 2: side view (max over x).
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Vol { float volume[]; };
layout(std430, binding = 1) writeonly buffer Front { float front[]; };
layout(std430, binding = 2) writeonly buffer Peak { int peak_slice[]; };
layout(std430, binding = 3) writeonly buffer Top { float top[]; };
layout(std430, binding = 4) writeonly buffer Side { float side[]; };

layout(push_constant) uniform Push {
  uint nx;
  uint ny;
  uint first;
  uint count;
  uint mode;
  uint pad0, pad1, pad2;
} pc;

float voxel(uint z, uint y, uint x) { return volume[(z * pc.ny + y) * pc.nx + x]; }

void main() {
  const uint id = flat_index();
  if (pc.mode == 0u) {
    if (id >= pc.nx * pc.ny) return;
    const uint x = id % pc.nx, y = id / pc.nx;
    float projected = 0.0;
    float peak = uintBitsToFloat(0xff800000u);  // -infinity, as the CPU twin starts
    uint at = pc.first;
    for (uint z = pc.first; z < pc.first + pc.count; ++z) {
      const float v = voxel(z, y, x);
      if (v > projected) projected = v;
      if (v > peak) {
        peak = v;
        at = z;
      }
    }
    const uint out_index = y * pc.nx + (pc.nx - 1u - x);
    front[out_index] = projected;
    peak_slice[out_index] = int(at);
  } else if (pc.mode == 1u) {
    if (id >= pc.nx * pc.count) return;
    const uint x = id % pc.nx, dz = id / pc.nx;
    float projected = 0.0;
    for (uint y = 0u; y < pc.ny; ++y) {
      const float v = voxel(pc.first + dz, y, x);
      if (v > projected) projected = v;
    }
    top[dz * pc.nx + (pc.nx - 1u - x)] = projected;
  } else {
    if (id >= pc.count * pc.ny) return;
    const uint dz = id % pc.count, y = id / pc.count;
    float projected = 0.0;
    for (uint x = 0u; x < pc.nx; ++x) {
      const float v = voxel(pc.first + dz, y, x);
      if (v > projected) projected = v;
    }
    side[y * pc.count + dz] = projected;
  }
}
