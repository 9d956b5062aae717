#version 450
#extension GL_GOOGLE_include_directive : require
// f-k step 3: Stolt interpolation (algorithms.md §3), out of place. For every frequency
// (kx, ky, kz) on the centred grid, kz > 0: linear interpolation of the spectrum along kz at
// sqrt(c^2 (kx^2 + ky^2) + kz^2), scaled by kz / kz_new; zero for kz <= 0 and past the grid.
// Indices: centred index k <-> stored index (k + size/2) % size (sizes are even).
#include "fk_stolt_body.glsl"
