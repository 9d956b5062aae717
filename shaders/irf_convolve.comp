#version 450
#extension GL_GOOGLE_include_directive : require
// Every transient of a cube convolved with the IRF, the twin of convolve_cube_with_irf
// (engine/deconv/convolution_model): out[t] = sum_k h[k] y[t - k + origin] over the bins of
// the transient. --snr auto scores a restored cube so before LCT reconstructs it (GCV then
// sees what the photons determine, not what the restoration's prior put where the IRF removes
// everything). One invocation per output bin; the host keeps the taps within lavapipe's loop budget.
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Input { float y[]; };
layout(std430, binding = 1) readonly buffer Taps { float h[]; };
layout(std430, binding = 2) writeonly buffer Output { float convolved[]; };

layout(push_constant) uniform Push {
  uint count;  // bins of the whole cube
  uint nt;     // bins of one transient
  uint taps;
  int origin;  // the tap of the IRF's time zero
} pc;

void main() {
  const uint id = flat_index();
  if (id >= pc.count) return;
  const int t = int(id % pc.nt);
  const uint first = id - uint(t);
  // Bins i = t - k + origin inside [0, nt): k from max(0, t + origin - nt + 1) to min(taps - 1, t + origin).
  const int k_lo = max(0, t + pc.origin - int(pc.nt) + 1), k_hi = min(int(pc.taps) - 1, t + pc.origin);
  float acc = 0.0;
  for (int k = k_lo; k <= k_hi; ++k) acc += h[k] * y[first + uint(t - k + pc.origin)];
  convolved[id] = acc;
}
