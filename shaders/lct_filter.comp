#version 450
#extension GL_GOOGLE_include_directive : require
// LCT step 3: multiply the spectrum by the cached filter spectrum (Wiener inverse of the
// light-cone PSF, or its conjugate for back-projection), element by element.
#include "common.glsl"
#include "chunked.glsl"

CHUNKED_BUFFER(spectrum, 0, restrict)
CHUNKED_READER(spectrum)
CHUNKED_WRITER(spectrum)
CHUNKED_BUFFER(filter_spectrum, 8, readonly)
CHUNKED_READER(filter_spectrum)

layout(push_constant) uniform Push {
  uint count;  // complex values
  uint chunk_floats;
  uint pad0, pad1;
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.count) return;
  spectrum_store2(id, pc.chunk_floats,
                  complex_mul(spectrum_load2(id, pc.chunk_floats), filter_spectrum_load2(id, pc.chunk_floats)));
}
