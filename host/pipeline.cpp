#include "pipeline.hpp"

#include "buffer.hpp"
#include "context.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {

ComputeKernel::ComputeKernel(VulkanContext& ctx, std::string name, std::span<const std::uint32_t> spirv,
                             int storage_buffers, std::size_t push_constant_bytes, std::uint32_t workgroup_size)
    : ctx_(ctx), name_(std::move(name)), storage_buffers_(storage_buffers), push_bytes_(push_constant_bytes),
      workgroup_size_(workgroup_size) {
  if (workgroup_size > ctx.info().max_workgroup_invocations)
    throw DeviceError(name_ + ": work-group size " + std::to_string(workgroup_size) + " exceeds the device's " +
                      std::to_string(ctx.info().max_workgroup_invocations));
  if (static_cast<std::uint32_t>(storage_buffers) > ctx.info().max_storage_buffers_per_stage)
    throw DeviceError(name_ + ": " + std::to_string(storage_buffers) + " storage buffers, the device allows " +
                      std::to_string(ctx.info().max_storage_buffers_per_stage) + " per shader stage");
  try {
    VkShaderModuleCreateInfo mi{};
    mi.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    mi.codeSize = spirv.size_bytes();
    mi.pCode = spirv.data();
    NLOS_VK(vkCreateShaderModule(ctx.device(), &mi, nullptr, &module_));

    std::vector<VkDescriptorSetLayoutBinding> bindings(storage_buffers);
    for (int i = 0; i < storage_buffers; ++i) {
      bindings[i].binding = static_cast<std::uint32_t>(i);
      bindings[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      bindings[i].descriptorCount = 1;
      bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo li{};
    li.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    li.bindingCount = static_cast<std::uint32_t>(bindings.size());
    li.pBindings = bindings.data();
    NLOS_VK(vkCreateDescriptorSetLayout(ctx.device(), &li, nullptr, &set_layout_));

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, static_cast<std::uint32_t>(push_constant_bytes)};
    VkPipelineLayoutCreateInfo pli{};
    pli.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    pli.setLayoutCount = 1;
    pli.pSetLayouts = &set_layout_;
    pli.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    pli.pPushConstantRanges = &range;
    NLOS_VK(vkCreatePipelineLayout(ctx.device(), &pli, nullptr, &layout_));

    VkSpecializationMapEntry entry{0, 0, sizeof(std::uint32_t)};
    VkSpecializationInfo spec{1, &entry, sizeof(std::uint32_t), &workgroup_size_};
    VkComputePipelineCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module_;
    ci.stage.pName = "main";
    ci.stage.pSpecializationInfo = &spec;
    ci.layout = layout_;
    NLOS_VK(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &pipeline_));
  } catch (...) {
    release();
    throw;
  }
}

ComputeKernel::~ComputeKernel() { release(); }

void ComputeKernel::release() {
  VkDevice d = ctx_.device();
  if (pipeline_) vkDestroyPipeline(d, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(d, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(d, set_layout_, nullptr);
  if (module_) vkDestroyShaderModule(d, module_, nullptr);
  pipeline_ = VK_NULL_HANDLE;
  layout_ = VK_NULL_HANDLE;
  set_layout_ = VK_NULL_HANDLE;
  module_ = VK_NULL_HANDLE;
}

KernelBindings::KernelBindings(VulkanContext& ctx, const ComputeKernel& kernel, const std::vector<BufferRange>& buffers)
    : ctx_(ctx) {
  if (static_cast<int>(buffers.size()) != kernel.storage_buffers())
    throw DeviceError(kernel.name() + ": " + std::to_string(buffers.size()) + " buffers bound, the shader has " +
                      std::to_string(kernel.storage_buffers()));
  std::vector<VkDescriptorBufferInfo> infos;
  for (const BufferRange& b : buffers) {
    const std::size_t bytes = b.bytes ? b.bytes : b.buffer->bytes() - b.offset;
    check_bindable(ctx, bytes, b.buffer->name());
    infos.push_back({b.buffer->handle(), b.offset, bytes});
  }
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, static_cast<std::uint32_t>(buffers.size())};
  VkDescriptorPoolCreateInfo pi{};
  pi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
  pi.maxSets = 1;
  pi.poolSizeCount = 1;
  pi.pPoolSizes = &size;
  NLOS_VK(vkCreateDescriptorPool(ctx.device(), &pi, nullptr, &pool_));
  VkDescriptorSetLayout layout = kernel.set_layout();
  VkDescriptorSetAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
  ai.descriptorPool = pool_;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &layout;
  const VkResult r = vkAllocateDescriptorSets(ctx.device(), &ai, &set_);
  if (r != VK_SUCCESS) {
    vkDestroyDescriptorPool(ctx.device(), pool_, nullptr);
    vk_check(r, "vkAllocateDescriptorSets");
  }
  std::vector<VkWriteDescriptorSet> writes(infos.size());
  for (std::size_t i = 0; i < infos.size(); ++i) {
    writes[i] = {};
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = set_;
    writes[i].dstBinding = static_cast<std::uint32_t>(i);
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(ctx.device(), static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
}

KernelBindings::~KernelBindings() {
  if (pool_) vkDestroyDescriptorPool(ctx_.device(), pool_, nullptr);
}

}  // namespace nlos::gpu
