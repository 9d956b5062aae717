#version 450
#extension GL_GOOGLE_include_directive : require
// The pictures' raw material, computed where the volume is: over slices [z0, z1) of a volume
// [z][y][x] (nz, ny, nx), the maximum over depth and the slice of that maximum for every (x, y)
// (front view and depth map), the maximum over y for every (z, x) (top view) and over x for
// every (z, y) (side view). One invocation per output value; outputs are packed one after
// another: front[ny*nx], depth_slice[ny*nx], top[(z1-z0)*nx], side[(z1-z0)*ny].
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Vol { float volume[]; };
layout(std430, binding = 1) writeonly buffer Out { float outputs[]; };

layout(push_constant) uniform Push {
  uint nx, ny, nz;
  uint z0, z1;
  uint pad0, pad1, pad2;
} pc;

void main() {
  const uint id = flat_index();
  const uint plane = pc.nx * pc.ny;
  const uint depth = pc.z1 - pc.z0;
  const uint top_begin = 2u * plane, side_begin = top_begin + depth * pc.nx;
  if (id < plane) {
    float best = -1.0;
    uint best_z = pc.z0;
    for (uint z = pc.z0; z < pc.z1; ++z) {
      const float v = volume[z * plane + id];
      if (v > best) { best = v; best_z = z; }
    }
    outputs[id] = max(best, 0.0);
    outputs[plane + id] = float(best_z - pc.z0);
  } else if (id >= top_begin && id < side_begin) {
    const uint k = id - top_begin, z = pc.z0 + k / pc.nx, x = k % pc.nx;
    float best = 0.0;
    for (uint y = 0u; y < pc.ny; ++y) best = max(best, volume[z * plane + y * pc.nx + x]);
    outputs[id] = best;
  } else if (id >= side_begin && id < side_begin + depth * pc.ny) {
    const uint k = id - side_begin, z = pc.z0 + k / pc.ny, y = k % pc.ny;
    float best = 0.0;
    for (uint x = 0u; x < pc.nx; ++x) best = max(best, volume[z * plane + y * pc.nx + x]);
    outputs[id] = best;
  }
}
