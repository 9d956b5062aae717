// The body of fk_stolt.comp and fk_stolt_fp64.comp (STOLT_FP64: positions in double).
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
#ifdef STOLT_FP64
    // The interpolation position in double: in float its fraction loses ~1e-4 at 2M = 2048
    // bins, which shows as ~3e-5 relative error in the volume.
    const double dkx = double(int(sx) - int(pc.n)) / double(pc.n), dky = double(int(sy) - int(pc.n)) / double(pc.n);
    const double dkz = double(int(sz) - int(pc.m)) / double(pc.m), dc = double(pc.c);
    const double dkz_new = sqrt(dc * dc * (dkx * dkx + dky * dky) + dkz * dkz);
    const double dpos = dkz_new * double(pc.m) + double(pc.m);
    const float kz_new = float(dkz_new);
    if (dpos <= double(nz - 1u)) {
      const uint i0 = uint(floor(dpos));
      const float frac = float(dpos - double(i0));
#else
    const float kz_new = sqrt(pc.c * pc.c * (kx * kx + ky * ky) + kz * kz);
    const float pos = kz_new * float(pc.m) + float(pc.m);
    if (pos <= float(nz - 1u)) {
      const uint i0 = uint(floor(pos));
      const float frac = pos - float(i0);
#endif
      value = spectrum_load2(((i0 + pc.m) % nz) * plane + column, pc.chunk_floats) * (1.0 - frac);
      if (frac > 0.0) value += spectrum_load2(((i0 + 1u + pc.m) % nz) * plane + column, pc.chunk_floats) * frac;
    }
    value *= kz / max(kz_new, 1e-6);
  }
  migrated_store2(((sz + pc.m) % nz) * plane + column, pc.chunk_floats, value);
}
