// Shared by the SBL kernels (sbl_init, sbl_posterior, sbl_update, sbl_finish): one work group
// per pixel, its threads sharing the pixel's work, its state in the scratch buffer between
// dispatches. The algorithm is engine/deconv/sbl.cpp's (scaled form, active set, coupled
// prior), in float32. lavapipe ends an invocation after 65535 loop iterations in total, so an
// SBL iteration is two dispatches and the host checks the per-thread loop budget of both
// against the window and the IRF band before choosing this path.
#include "common.glsl"

layout(std430, binding = 0) readonly buffer Tau { float tau_in[]; };    // pixels x T, counts - background
layout(std430, binding = 1) buffer Restored { float restored[]; };
layout(std430, binding = 2) readonly buffer Irf { float irf[]; };
layout(std430, binding = 3) readonly buffer Gram { float gram_band[]; };  // row i: (K^T K)(i, i+d), d = 0..p
layout(std430, binding = 4) coherent buffer Scratch { float scratch[]; };
layout(std430, binding = 5) buffer Status { uint status[]; };

#include "restoration_push.glsl"
#include "restoration_common.glsl"

// Per-pixel scratch: a block of scalars, then the arrays (offsets in floats from `base`).
const uint kM = 0u, kSigma2 = 1u, kFloor = 2u, kTauNorm2 = 3u, kScale = 4u, kIterations = 5u, kState = 6u,
           kHaveMu = 7u, kNoiseVariance = 8u, kNeighbours = 9u, kScalars = 16u;
// States in the scalar block: the restoration states, plus running.
const uint kRunning = 100u;

uint T, P, base, tid, pixel, local_pixel;
#define SCALAR(k) scratch[base + (k)]
#define TAU(i) scratch[base + kScalars + (i)]
#define KT(i) scratch[base + kScalars + T + (i)]
#define GAMMA(i) scratch[base + kScalars + 2u * T + (i)]
#define MU(i) scratch[base + kScalars + 3u * T + (i)]
#define MU_PREV(i) scratch[base + kScalars + 4u * T + (i)]
#define ACTIVE(a) scratch[base + kScalars + 5u * T + (a)]
#define WORK(a) scratch[base + kScalars + 6u * T + (a)]
#define LB_SCRATCH(r, d) scratch[base + kScalars + 7u * T + (r) * (P + 1u) + (d)]
#define ZB_SCRATCH(r, d) scratch[base + kScalars + 7u * T + T * (P + 1u) + (r) * (P + 1u) + (d)]
// The shared sparsity profile (sbl.hpp: SharedProfile): MU2 the weighted mean of mu^2 over
// the pixel and its neighbours on the active bins, NB_X a neighbour's solve, NB_KT(l, i) the
// K^T tau of neighbour l in this pixel's units (kNeighbours of them).
#define MU2(a) scratch[base + kScalars + 7u * T + 2u * T * (P + 1u) + (a)]
#define NB_X(a) scratch[base + kScalars + 8u * T + 2u * T * (P + 1u) + (a)]
#define NB_KT(l, i) scratch[base + kScalars + 9u * T + 2u * T * (P + 1u) + (l) * T + (i)]
// NoiseModel::Poisson (pc.bin_variance_floor > 0): the data weights w = sigma^2 / variance of
// every bin (photon_bin_variance), and K^T W K's band (row i: (i, i + d), d = 0..p), which
// then stands for the gram of the IRF (gram()). After the neighbours' K^T tau, whose count the
// host and the shaders both take from pc.neighbourhood.
uint profile_neighbour_slots() { return 2u * pc.neighbourhood * (pc.neighbourhood + 1u); }
bool per_bin_noise() { return pc.bin_variance_floor > 0.0; }
#define BIN_WEIGHT(i) scratch[base + kScalars + (9u + profile_neighbour_slots()) * T + 2u * T * (P + 1u) + (i)]
#define WEIGHTED_GRAM(i, d) \
  scratch[base + kScalars + (10u + profile_neighbour_slots()) * T + 2u * T * (P + 1u) + (i) * (P + 1u) + (d)]
// photon_noise.hpp's kMinVarianceHalfWidth: the per-bin variance averages at least this many
// bins each side.
const uint kMinVarianceHalfWidth = 4u;
// The weight of each transient in MU2: the pixel and its neighbours count alike.
float profile_weight() { return 1.0 / (1.0 + SCALAR(kNeighbours)); }
// The Cholesky band LB and the band ZB of B^-1 live in shared memory while they fit one of
// these arrays (a few tens of active bins through a measured SPAD IRF) and the host asks for
// it, else in the scratch: two arrays of 7 KiB, within the 16 KiB every Vulkan device has.
const uint kSharedBandFloats = 1792u;
bool band_fits_shared(uint m) { return pc.band_in_shared != 0u && m * (P + 1u) <= kSharedBandFloats; }
#define ACTIVE_BIN(a) uint(ACTIVE(a))

shared float reduction[gl_WorkGroupSize.x];

// Buffer writes of this work group made visible to all its threads.
void sync() {
  memoryBarrierBuffer();
  memoryBarrierShared();
  barrier();
}

float reduce_sum(float v) {
  reduction[tid] = v;
  barrier();
  for (uint s = gl_WorkGroupSize.x / 2u; s > 0u; s >>= 1u) {
    if (tid < s) reduction[tid] += reduction[tid + s];
    barrier();
  }
  const float r = reduction[0];
  barrier();
  return r;
}

float reduce_max(float v) {
  reduction[tid] = v;
  barrier();
  for (uint s = gl_WorkGroupSize.x / 2u; s > 0u; s >>= 1u) {
    if (tid < s) reduction[tid] = max(reduction[tid], reduction[tid + s]);
    barrier();
  }
  const float r = reduction[0];
  barrier();
  return r;
}

float gram(uint i, uint j) {  // i <= j, j - i <= p: K^T K, or K^T W K with per-bin noise
  return per_bin_noise() ? WEIGHTED_GRAM(i, j - i) : gram_band[i * (pc.band + 1u) + (j - i)];
}

// Sets the globals for this work group; false when its pixel is outside the batch.
bool enter() {
  local_pixel = gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x;
  tid = gl_LocalInvocationID.x;
  if (local_pixel >= pc.pixel_count) return false;
  pixel = pc.pixel_offset + local_pixel;
  T = pc.window_bins;
  P = pc.band;
  base = local_pixel * pc.stride;
  return true;
}
