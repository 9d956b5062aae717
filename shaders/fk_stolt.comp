#version 450
#extension GL_GOOGLE_include_directive : require
// f-k step 3: Stolt interpolation (algorithms.md §3), out of place. For every frequency
// (kx, ky, kz) on the centred grid, kz > 0: linear interpolation of the spectrum along kz at
// sqrt(c^2 (kx^2 + ky^2) + kz^2), scaled by kz / kz_new; zero for kz <= 0 and past the grid.
// Indices: centred index k <-> stored index (k + size/2) % size (sizes are even).
#include "common.glsl"
#include "chunked.glsl"

CHUNKED_BUFFER(spectrum, 0, readonly)
CHUNKED_READER(spectrum)
CHUNKED_BUFFER(migrated, 8, writeonly)
CHUNKED_WRITER(migrated)

layout(push_constant) uniform Push {
  uint n, m;
  float c;  // n * range / (m * wall_half_width * 4)
  uint chunk_floats;
} pc;

void main() {
  const uint nxy = 2u * pc.n, nz = 2u * pc.m;
  const uint id = flat_index();
  if (id >= nxy * nxy * nz) return;
  const uint sx = id % nxy;
  const uint sy = (id / nxy) % nxy;
  const uint sz = id / (nxy * nxy);
  const uint ux = (sx + pc.n) % nxy, uy = (sy + pc.n) % nxy;
  const uint column = uy * nxy + ux, plane = nxy * nxy;
  const float kx = (float(sx) - float(pc.n)) / float(pc.n);
  const float ky = (float(sy) - float(pc.n)) / float(pc.n);
  const float kz = (float(sz) - float(pc.m)) / float(pc.m);
  vec2 value = vec2(0.0);
  if (kz > 0.0) {
    const float kz_new = sqrt(pc.c * pc.c * (kx * kx + ky * ky) + kz * kz);
    const float pos = kz_new * float(pc.m) + float(pc.m);
    if (pos <= float(nz - 1u)) {
      const uint i0 = uint(floor(pos));
      const float frac = pos - float(i0);
      value = spectrum_load2(((i0 + pc.m) % nz) * plane + column, pc.chunk_floats) * (1.0 - frac);
      if (frac > 0.0) value += spectrum_load2(((i0 + 1u + pc.m) % nz) * plane + column, pc.chunk_floats) * frac;
    }
    value *= kz / max(kz_new, 1e-6);
  }
  migrated_store2(((sz + pc.m) % nz) * plane + column, pc.chunk_floats, value);
}
