// A storage buffer and its memory, owned. Device-local memory is preferred; on devices where
// that memory is also host-visible (lavapipe, integrated GPUs, resizable BAR) upload() and
// download() map it directly, elsewhere they go through a temporary staging buffer.
// A buffer larger than the device's per-binding limit (maxStorageBufferRange, 128 MiB on
// lavapipe) can exist, but binding it whole is refused by check_bindable().
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <string>

namespace nlos::gpu {

class VulkanContext;

class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  // `what` names the buffer in errors ("LCT work grid").
  DeviceBuffer(VulkanContext& ctx, std::size_t bytes, const std::string& what);
  ~DeviceBuffer();
  DeviceBuffer(DeviceBuffer&& other) noexcept;
  DeviceBuffer& operator=(DeviceBuffer&& other) noexcept;
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  std::size_t bytes() const { return bytes_; }
  const std::string& name() const { return name_; }

  void upload(const void* data, std::size_t bytes, std::size_t offset = 0);
  void download(void* data, std::size_t bytes, std::size_t offset = 0) const;

 private:
  void release();
  VulkanContext* ctx_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  std::size_t bytes_ = 0;
  bool host_visible_ = false;
  std::string name_;
};

// Throws DeviceLimitError naming the size and the limit if `bytes` cannot be one binding.
void check_bindable(const VulkanContext& ctx, std::size_t bytes, const std::string& what);

}  // namespace nlos::gpu
