#include "commands.hpp"

#include <algorithm>

#include "context.hpp"
#include "pipeline.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {

StagingBuffer::StagingBuffer(VulkanContext& ctx, std::size_t bytes) : ctx_(ctx) {
  VkBufferCreateInfo bi{};
  bi.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  bi.size = bytes;
  bi.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  NLOS_VK(vkCreateBuffer(ctx.device(), &bi, nullptr, &buffer_));
  VkMemoryRequirements req{};
  vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
  VkMemoryAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = ctx.memory_type(req.memoryTypeBits,
                                       VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  VkResult r = vkAllocateMemory(ctx.device(), &ai, nullptr, &memory_);
  if (r == VK_SUCCESS) r = vkBindBufferMemory(ctx.device(), buffer_, memory_, 0);
  if (r == VK_SUCCESS) r = vkMapMemory(ctx.device(), memory_, 0, bytes, 0, &mapped_);
  if (r != VK_SUCCESS) {
    release();
    vk_check(r, "staging buffer (vkAllocateMemory/vkBindBufferMemory/vkMapMemory)");
  }
}

StagingBuffer::~StagingBuffer() { release(); }

void StagingBuffer::release() {
  if (mapped_) vkUnmapMemory(ctx_.device(), memory_);
  if (buffer_) vkDestroyBuffer(ctx_.device(), buffer_, nullptr);
  if (memory_) vkFreeMemory(ctx_.device(), memory_, nullptr);
  mapped_ = nullptr;
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
}

CommandRecorder::CommandRecorder(VulkanContext& ctx, int max_marks) : ctx_(ctx) {
  VkCommandBufferAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  ai.commandPool = ctx.command_pool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  NLOS_VK(vkAllocateCommandBuffers(ctx.device(), &ai, &cmd_));
  if (max_marks > 0 && ctx.info().timestamps) {
    VkQueryPoolCreateInfo qi{};
    qi.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = static_cast<std::uint32_t>(max_marks);
    const VkResult r = vkCreateQueryPool(ctx.device(), &qi, nullptr, &queries_);
    if (r != VK_SUCCESS) {
      vkFreeCommandBuffers(ctx.device(), ctx.command_pool(), 1, &cmd_);
      vk_check(r, "vkCreateQueryPool");
    }
    max_marks_ = max_marks;
  }
  VkCommandBufferBeginInfo bi{};
  bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  NLOS_VK(vkBeginCommandBuffer(cmd_, &bi));
  if (queries_) vkCmdResetQueryPool(cmd_, queries_, 0, static_cast<std::uint32_t>(max_marks_));
}

CommandRecorder::~CommandRecorder() {
  if (queries_) vkDestroyQueryPool(ctx_.device(), queries_, nullptr);
  if (cmd_) vkFreeCommandBuffers(ctx_.device(), ctx_.command_pool(), 1, &cmd_);
}

void CommandRecorder::copy(VkBuffer src, std::size_t so, VkBuffer dst, std::size_t dof, std::size_t bytes) {
  VkBufferCopy region{so, dof, bytes};
  vkCmdCopyBuffer(cmd_, src, dst, 1, &region);
}

void CommandRecorder::fill_zero(VkBuffer buffer, std::size_t bytes) { vkCmdFillBuffer(cmd_, buffer, 0, bytes, 0); }

void CommandRecorder::dispatch_raw(const ComputeKernel& kernel, const KernelBindings& bindings, const void* push,
                                   std::size_t bytes, std::uint32_t gx, std::uint32_t gy, std::uint32_t gz) {
  if (bytes != kernel.push_constant_bytes())
    throw DeviceError(kernel.name() + ": push constants of " + std::to_string(bytes) + " bytes, the shader declares " +
                      std::to_string(kernel.push_constant_bytes()));
  vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.pipeline());
  VkDescriptorSet set = bindings.set();
  vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.layout(), 0, 1, &set, 0, nullptr);
  if (bytes) vkCmdPushConstants(cmd_, kernel.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, static_cast<std::uint32_t>(bytes), push);
  vkCmdDispatch(cmd_, gx, gy, gz);
}

void CommandRecorder::dispatch_items_raw(const ComputeKernel& kernel, const KernelBindings& bindings, const void* push,
                                         std::size_t bytes, std::size_t items) {
  dispatch_groups_raw(kernel, bindings, push, bytes, (items + kernel.workgroup_size() - 1) / kernel.workgroup_size());
}

void CommandRecorder::dispatch_groups_raw(const ComputeKernel& kernel, const KernelBindings& bindings, const void* push,
                                          std::size_t bytes, std::size_t groups) {
  constexpr std::size_t kMaxGroupsX = 65535;
  const std::size_t items = groups * kernel.workgroup_size();
  if (groups == 0) return;
  const std::size_t gx = std::min(groups, kMaxGroupsX), gy = (groups + gx - 1) / gx;
  if (gy > kMaxGroupsX) throw DeviceError(kernel.name() + ": " + std::to_string(items) + " items exceed one dispatch");
  dispatch_raw(kernel, bindings, push, bytes, static_cast<std::uint32_t>(gx), static_cast<std::uint32_t>(gy), 1);
}

void CommandRecorder::barrier() {
  VkMemoryBarrier b{};
  b.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  b.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                    VK_ACCESS_TRANSFER_WRITE_BIT;
  const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  vkCmdPipelineBarrier(cmd_, stages, stages, 0, 1, &b, 0, nullptr, 0, nullptr);
}

const KernelBindings& CommandRecorder::hold(std::unique_ptr<KernelBindings> bindings) {
  held_.push_back(std::move(bindings));
  return *held_.back();
}

void CommandRecorder::mark(const std::string& stage) {
  if (!queries_) return;
  if (static_cast<int>(marks_.size()) >= max_marks_) throw DeviceError("more timestamp marks than the recorder holds");
  vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, static_cast<std::uint32_t>(marks_.size()));
  marks_.push_back(stage);
}

void CommandRecorder::submit_and_wait() {
  if (submitted_) throw DeviceError("a command recorder is submitted once");
  submitted_ = true;
  NLOS_VK(vkEndCommandBuffer(cmd_));
  VkSubmitInfo si{};
  si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd_;
  // The context's fence is shared with VkFFT, which submits with it while planning and expects
  // it unsignalled: it is left that way after every wait.
  VkFence fence = *ctx_.fence();
  NLOS_VK(vkQueueSubmit(ctx_.queue(), 1, &si, fence));
  NLOS_VK(vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, UINT64_MAX));
  NLOS_VK(vkResetFences(ctx_.device(), 1, &fence));
  if (queries_ && !marks_.empty()) {
    ticks_.assign(marks_.size(), 0);
    NLOS_VK(vkGetQueryPoolResults(ctx_.device(), queries_, 0, static_cast<std::uint32_t>(marks_.size()),
                                  ticks_.size() * sizeof(std::uint64_t), ticks_.data(), sizeof(std::uint64_t),
                                  VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  }
}

std::vector<std::pair<std::string, double>> CommandRecorder::stage_times() const {
  std::vector<std::pair<std::string, double>> out;
  const double period = ctx_.info().timestamp_period_ns * 1e-9;
  for (std::size_t i = 1; i < ticks_.size(); ++i)
    if (!marks_[i].empty()) out.emplace_back(marks_[i], static_cast<double>(ticks_[i] - ticks_[i - 1]) * period);
  return out;
}

}  // namespace nlos::gpu
