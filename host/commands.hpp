// Recording and submitting work: one primary command buffer, begun on construction and
// submitted once. Every stage boundary gets an explicit barrier() (shader writes and transfers
// made visible to the next shader reads and transfers); VkFFT syncs only between its own
// dispatches, so a barrier goes before and after each FFT too.
// Timestamps: mark("stage") writes a timestamp after all work recorded so far; after
// submit_and_wait() stage_times() gives the device time between consecutive marks; a mark
// with an empty name only starts the clock (the interval before it is not reported).
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace nlos::gpu {

class VulkanContext;
class ComputeKernel;
class KernelBindings;

// A host-visible, coherent transfer buffer, mapped for its whole life.
class StagingBuffer {
 public:
  StagingBuffer(VulkanContext& ctx, std::size_t bytes);
  ~StagingBuffer();
  StagingBuffer(const StagingBuffer&) = delete;
  StagingBuffer& operator=(const StagingBuffer&) = delete;
  VkBuffer handle() const { return buffer_; }
  void* mapped() const { return mapped_; }

 private:
  void release();
  VulkanContext& ctx_;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  void* mapped_ = nullptr;
};

class CommandRecorder {
 public:
  explicit CommandRecorder(VulkanContext& ctx, int max_marks = 0);
  ~CommandRecorder();
  CommandRecorder(const CommandRecorder&) = delete;
  CommandRecorder& operator=(const CommandRecorder&) = delete;

  VkCommandBuffer handle() const { return cmd_; }

  void copy(VkBuffer src, std::size_t src_offset, VkBuffer dst, std::size_t dst_offset, std::size_t bytes);
  void fill_zero(VkBuffer buffer, std::size_t bytes);
  // Push constants of type P are checked against the kernel's declared size.
  template <typename P>
  void dispatch(const ComputeKernel& kernel, const KernelBindings& bindings, const P& push, std::uint32_t groups_x,
                std::uint32_t groups_y = 1, std::uint32_t groups_z = 1) {
    dispatch_raw(kernel, bindings, &push, sizeof(P), groups_x, groups_y, groups_z);
  }
  // One invocation per item, over as many groups as needed (split over y past 65535 groups
  // along x; shaders recover the item from flat_index() in common.glsl).
  template <typename P>
  void dispatch_items(const ComputeKernel& kernel, const KernelBindings& bindings, const P& push, std::size_t items) {
    dispatch_items_raw(kernel, bindings, &push, sizeof(P), items);
  }
  // `groups` work groups, split over y past 65535 along x (shaders number them x + y * nx).
  template <typename P>
  void dispatch_groups(const ComputeKernel& kernel, const KernelBindings& bindings, const P& push, std::size_t groups) {
    dispatch_groups_raw(kernel, bindings, &push, sizeof(P), groups);
  }
  void barrier();
  // Descriptor sets made for this submission live as long as the recorder.
  const KernelBindings& hold(std::unique_ptr<KernelBindings> bindings);
  // Timestamp at this point; the first mark starts the clock. Ignored without timestamp support.
  void mark(const std::string& stage);

  void submit_and_wait();
  // Device seconds between consecutive marks, labelled by the later mark.
  std::vector<std::pair<std::string, double>> stage_times() const;

 private:
  void dispatch_raw(const ComputeKernel& kernel, const KernelBindings& bindings, const void* push, std::size_t bytes,
                    std::uint32_t gx, std::uint32_t gy, std::uint32_t gz);
  void dispatch_groups_raw(const ComputeKernel& kernel, const KernelBindings& bindings, const void* push,
                           std::size_t bytes, std::size_t groups);
  void dispatch_items_raw(const ComputeKernel& kernel, const KernelBindings& bindings, const void* push,
                          std::size_t bytes, std::size_t items);
  VulkanContext& ctx_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  int max_marks_ = 0;
  std::vector<std::string> marks_;
  std::vector<std::uint64_t> ticks_;
  std::vector<std::unique_ptr<KernelBindings>> held_;
  bool submitted_ = false;
};

// Work-group count covering `items` with groups of `size`.
inline std::uint32_t groups_for(std::size_t items, std::uint32_t size) {
  return static_cast<std::uint32_t>((items + size - 1) / size);
}

}  // namespace nlos::gpu
