#include "stages/kernels.hpp"

#include <algorithm>

#include "context.hpp"

namespace nlos::gpu {

std::uint32_t default_workgroup_size(const VulkanContext& ctx) {
  return std::min<std::uint32_t>(128, ctx.info().max_workgroup_invocations);
}

}  // namespace nlos::gpu
