// Building a stage's kernels from the embedded shaders with the engine's work-group size.
#pragma once

#include "pipeline.hpp"
#include "shader_library.hpp"

namespace nlos::gpu {

// 128 invocations (a multiple of every real subgroup size: 8 on lavapipe, 32 NVIDIA, 64 AMD),
// capped by the device's limit.
std::uint32_t default_workgroup_size(const VulkanContext& ctx);

inline ComputeKernel make_kernel(VulkanContext& ctx, shaders::Shader s, int storage_buffers, std::size_t push_bytes,
                                 std::uint32_t workgroup_size = 0) {
  return ComputeKernel(ctx, shaders::name(s), shaders::spirv(s), storage_buffers, push_bytes,
                       workgroup_size ? workgroup_size : default_workgroup_size(ctx));
}

}  // namespace nlos::gpu
