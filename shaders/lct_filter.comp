#version 450
#extension GL_GOOGLE_include_directive : require
// LCT step 3: multiply the spectrum by the cached filter spectrum (Wiener inverse of the
// light-cone PSF, or its conjugate for back-projection), element by element. With a Wiener
// constant chosen per run (pc.wiener_from_psf), the cache holds the PSF spectrum H and the
// filter conj(H) / (|H|^2 + 1/snr) is formed here, with 1/snr from lct_gcv_choose.comp.
#include "common.glsl"
#include "chunked.glsl"

CHUNKED_BUFFER(spectrum, 0, restrict)
CHUNKED_READER(spectrum)
CHUNKED_WRITER(spectrum)
CHUNKED_BUFFER(filter_spectrum, 8, readonly)
CHUNKED_READER(filter_spectrum)
layout(std430, binding = 16) readonly buffer Choice { float choice[]; };  // [1 / snr, ...]

layout(push_constant) uniform Push {
  uint count;  // complex values
  uint chunk_floats;
  uint wiener_from_psf;
  uint pad0;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.count) return;
  vec2 g = filter_spectrum_load2(id, pc.chunk_floats);
  if (pc.wiener_from_psf != 0u) g = vec2(g.x, -g.y) / (dot(g, g) + choice[0]);
  spectrum_store2(id, pc.chunk_floats, complex_mul(spectrum_load2(id, pc.chunk_floats), g));
}
