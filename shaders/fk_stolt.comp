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
  uint half_spectrum;
  uint migrated_chunk_floats;
  uint pad0, pad1;
} pc;

// Where one column (ux, uy) of the spectrum is read. A real-to-complex spectrum holds kx >= 0
// only (n + 1 values a line); a column with kx < 0 is read at (-kx, -ky, -kz) and conjugated:
// F(-k) = conj(F(k)) for a real input. Worked out once per invocation, not per load.
struct SpectrumColumn {
  uint offset, plane;
  bool mirrored;
};

SpectrumColumn spectrum_column(uint ux, uint uy) {
  const uint nxy = 2u * pc.n;
  if (pc.half_spectrum == 0u) return SpectrumColumn(uy * nxy + ux, nxy * nxy, false);
  if (ux <= pc.n) return SpectrumColumn(uy * (pc.n + 1u) + ux, nxy * (pc.n + 1u), false);
  const uint my = uy == 0u ? 0u : nxy - uy;
  return SpectrumColumn(my * (pc.n + 1u) + (nxy - ux), nxy * (pc.n + 1u), true);
}

vec2 spectrum_at(SpectrumColumn col, uint uz) {
  const uint z = col.mirrored && uz != 0u ? 2u * pc.m - uz : uz;
  const vec2 v = spectrum_load2(z * col.plane + col.offset, pc.chunk_floats);
  return col.mirrored ? vec2(v.x, -v.y) : v;
}

void main() {
  const uint nxy = 2u * pc.n, nz = 2u * pc.m;
  const uint id = flat_index();
  if (id >= nxy * nxy * nz) return;
  const uint sx = id % nxy;
  const uint sy = (id / nxy) % nxy;
  const uint sz = id / (nxy * nxy);
  const uint ux = (sx + pc.n) % nxy, uy = (sy + pc.n) % nxy;
  const uint column = uy * nxy + ux, plane = nxy * nxy;
  // Centred integer frequencies; kz = iz / m and kx, ky = ix, iy / n.
  const int ix = int(sx) - int(pc.n), iy = int(sy) - int(pc.n), iz = int(sz) - int(pc.m);
  vec2 value = vec2(0.0);
  if (iz > 0) {
    // The new kz in bins: m kz_new = sqrt(A + iz^2), A = (c m / n)^2 (ix^2 + iy^2). Written as
    // iz + delta with delta = A / (sqrt(A + iz^2) + iz), the interpolation fraction comes
    // without the cancellation of (m kz_new + m) - floor(.), which in float32 loses ~1e-4 at
    // 2m = 2048 bins (2.8e-5 relative L2 on the 1024-bin data_outdoor_s; 6.5e-7 this way,
    // as good as positions in double).
    const float a2 = pc.c * float(pc.m) / float(pc.n);
    const float big_a = a2 * a2 * float(ix * ix + iy * iy);
    const float fz = float(iz);
    const float delta = big_a / (sqrt(big_a + fz * fz) + fz);
    const bool inside = delta <= float(int(pc.m) - 1 - iz);
    const uint whole = inside ? uint(floor(delta)) : 0u;
    const float frac = delta - floor(delta);
    const float kz = float(iz) / float(pc.m);
    const float kz_new = (float(iz) + delta) / float(pc.m);
    // Shifted-grid position m + iz + delta; past the last bin (2m - 1) the spectrum is zero.
    if (inside) {
      const uint i0 = pc.m + uint(iz) + whole;
      const SpectrumColumn col = spectrum_column(ux, uy);
      value = spectrum_at(col, (i0 + pc.m) % nz) * (1.0 - frac);
      if (frac > 0.0) value += spectrum_at(col, (i0 + 1u + pc.m) % nz) * frac;
    }
    value *= kz / max(kz_new, 1e-6);
  }
  migrated_store2(((sz + pc.m) % nz) * plane + column, pc.migrated_chunk_floats, value);
}
