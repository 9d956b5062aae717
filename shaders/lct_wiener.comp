#version 450
#extension GL_GOOGLE_include_directive : require
// LCT preparation: turn the PSF spectrum H (in place) into the filter the runs multiply by:
// the Wiener inverse conj(H) / (|H|^2 + 1/snr), or conj(H) for back-projection (inv_snr < 0).
#include "common.glsl"
#include "chunked.glsl"

CHUNKED_BUFFER(spectrum, 0, restrict)
CHUNKED_READER(spectrum)
CHUNKED_WRITER(spectrum)

layout(push_constant) uniform Push {
  uint count;
  float inv_snr;  // negative: back-projection
  uint chunk_floats;
  uint pad0;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.count) return;
  const vec2 h = spectrum_load2(id, pc.chunk_floats);
  const vec2 conj_h = vec2(h.x, -h.y);
  spectrum_store2(id, pc.chunk_floats, pc.inv_snr < 0.0 ? conj_h : conj_h / (dot(h, h) + pc.inv_snr));
}
