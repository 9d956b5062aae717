// A compute kernel (shader module, descriptor-set layout of N storage buffers at bindings
// 0..N-1, push-constant range, pipeline with the work-group size as specialization constant
// 0) and the descriptor set that binds buffers to it. Both own their Vulkan objects.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace nlos::gpu {

class VulkanContext;
class DeviceBuffer;

class ComputeKernel {
 public:
  ComputeKernel(VulkanContext& ctx, std::string name, std::span<const std::uint32_t> spirv, int storage_buffers,
                std::size_t push_constant_bytes, std::uint32_t workgroup_size);
  ~ComputeKernel();
  ComputeKernel(const ComputeKernel&) = delete;
  ComputeKernel& operator=(const ComputeKernel&) = delete;

  const std::string& name() const { return name_; }
  VkPipeline pipeline() const { return pipeline_; }
  VkPipelineLayout layout() const { return layout_; }
  VkDescriptorSetLayout set_layout() const { return set_layout_; }
  int storage_buffers() const { return storage_buffers_; }
  std::size_t push_constant_bytes() const { return push_bytes_; }
  std::uint32_t workgroup_size() const { return workgroup_size_; }

 private:
  void release();
  VulkanContext& ctx_;
  std::string name_;
  int storage_buffers_;
  std::size_t push_bytes_;
  std::uint32_t workgroup_size_;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
};

// One range of a buffer bound to one binding; bytes = 0 binds from offset to the end.
struct BufferRange {
  const DeviceBuffer* buffer;
  std::size_t offset = 0;
  std::size_t bytes = 0;
};

class KernelBindings {
 public:
  // Each range must fit the device's per-binding limit (checked, DeviceLimitError).
  KernelBindings(VulkanContext& ctx, const ComputeKernel& kernel, const std::vector<BufferRange>& buffers);
  ~KernelBindings();
  KernelBindings(const KernelBindings&) = delete;
  KernelBindings& operator=(const KernelBindings&) = delete;
  VkDescriptorSet set() const { return set_; }

 private:
  VulkanContext& ctx_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace nlos::gpu
