#version 450
#extension GL_GOOGLE_include_directive : require
// LCT step 3: multiply the spectrum by the cached filter spectrum (Wiener inverse of the
// light-cone PSF, or its conjugate for back-projection), element by element.
#include "common.glsl"

layout(std430, binding = 0) buffer Work { vec2 spectrum[]; };
layout(std430, binding = 1) readonly buffer Filter { vec2 filter_spectrum[]; };

layout(push_constant) uniform Push {
  uint count;  // complex values
  uint pad0, pad1, pad2;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.count) return;
  spectrum[id] = complex_mul(spectrum[id], filter_spectrum[id]);
}
