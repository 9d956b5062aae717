// Shared by every kernel: the work-group size is specialization constant 0 (set by the host
// from the device's limits), and the flat invocation index over a 2-D dispatch grid, so that
// more than 65535 groups along x are never needed.
layout(local_size_x_id = 0) in;

uint flat_index() {
  return gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
}

vec2 complex_mul(vec2 a, vec2 b) {
  return vec2(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x);
}
