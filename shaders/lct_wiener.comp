#version 450
#extension GL_GOOGLE_include_directive : require
// LCT preparation: turn the PSF spectrum H (in place) into the filter the runs multiply by:
// the Wiener inverse conj(H) / (|H|^2 + 1/snr), or conj(H) for back-projection (inv_snr < 0).
#include "common.glsl"

layout(std430, binding = 0) buffer Spectrum { vec2 spectrum[]; };

layout(push_constant) uniform Push {
  uint count;
  float inv_snr;  // negative: back-projection
  uint pad0, pad1;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.count) return;
  const vec2 h = spectrum[id];
  const vec2 conj_h = vec2(h.x, -h.y);
  spectrum[id] = pc.inv_snr < 0.0 ? conj_h : conj_h / (dot(h, h) + pc.inv_snr);
}
