#include "buffer.hpp"

#include <cstring>
#include <utility>

#include "commands.hpp"
#include "context.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {

void check_bindable(const VulkanContext& ctx, std::size_t bytes, const std::string& what) {
  const DeviceInfo& d = ctx.info();
  if (bytes > ctx.binding_limit())
    throw DeviceLimitError(what + " needs " + format_mib(bytes) + " in one storage binding; " + d.name + " allows " +
                           format_mib(ctx.binding_limit()) + " (bin the time axis or crop the scan)");
}

DeviceBuffer::DeviceBuffer(VulkanContext& ctx, std::size_t bytes, const std::string& what)
    : ctx_(&ctx), bytes_(bytes), name_(what) {
  const DeviceInfo& d = ctx.info();
  if (d.max_allocation_bytes && bytes > d.max_allocation_bytes)
    throw DeviceLimitError(what + " needs " + format_mib(bytes) + "; " + d.name + " allocates at most " +
                           format_mib(d.max_allocation_bytes) + " at once");
  VkBufferCreateInfo bi{};
  bi.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  bi.size = bytes;
  bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  NLOS_VK(vkCreateBuffer(ctx.device(), &bi, nullptr, &buffer_));
  VkMemoryRequirements req{};
  vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
  VkPhysicalDeviceMemoryProperties mem{};
  vkGetPhysicalDeviceMemoryProperties(ctx.physical_device(), &mem);
  const std::uint32_t type = ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                                             VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  const VkMemoryPropertyFlags flags = mem.memoryTypes[type].propertyFlags;
  host_visible_ = (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) && (flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  VkMemoryAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = type;
  const VkResult r = vkAllocateMemory(ctx.device(), &ai, nullptr, &memory_);
  if (r == VK_ERROR_OUT_OF_DEVICE_MEMORY || r == VK_ERROR_OUT_OF_HOST_MEMORY) {
    release();
    throw DeviceLimitError(what + " needs " + format_mib(bytes) + " and " + d.name + " is out of memory (" +
                           vk_result_name(r) + ")");
  }
  if (r != VK_SUCCESS) release();
  vk_check(r, "vkAllocateMemory");
  NLOS_VK(vkBindBufferMemory(ctx.device(), buffer_, memory_, 0));
}

DeviceBuffer::~DeviceBuffer() { release(); }

void DeviceBuffer::release() {
  if (ctx_ && buffer_) vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
  if (ctx_ && memory_) vkFreeMemory(ctx_->device(), memory_, nullptr);
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
}

DeviceBuffer::DeviceBuffer(DeviceBuffer&& o) noexcept { *this = std::move(o); }

DeviceBuffer& DeviceBuffer::operator=(DeviceBuffer&& o) noexcept {
  if (this != &o) {
    release();
    ctx_ = o.ctx_;
    buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(o.memory_, VK_NULL_HANDLE);
    bytes_ = o.bytes_;
    host_visible_ = o.host_visible_;
    name_ = std::move(o.name_);
  }
  return *this;
}

void DeviceBuffer::upload(const void* data, std::size_t bytes, std::size_t offset) {
  if (offset + bytes > bytes_) throw DeviceError("upload past the end of " + name_);
  if (bytes == 0) return;
  if (host_visible_) {
    void* p = nullptr;
    NLOS_VK(vkMapMemory(ctx_->device(), memory_, offset, bytes, 0, &p));
    std::memcpy(p, data, bytes);
    vkUnmapMemory(ctx_->device(), memory_);
    return;
  }
  StagingBuffer staging(*ctx_, bytes);
  std::memcpy(staging.mapped(), data, bytes);
  CommandRecorder rec(*ctx_);
  rec.copy(staging.handle(), 0, buffer_, offset, bytes);
  rec.submit_and_wait();
}

void DeviceBuffer::download(void* data, std::size_t bytes, std::size_t offset) const {
  if (offset + bytes > bytes_) throw DeviceError("download past the end of " + name_);
  if (bytes == 0) return;
  if (host_visible_) {
    void* p = nullptr;
    NLOS_VK(vkMapMemory(ctx_->device(), memory_, offset, bytes, 0, &p));
    std::memcpy(data, p, bytes);
    vkUnmapMemory(ctx_->device(), memory_);
    return;
  }
  StagingBuffer staging(*ctx_, bytes);
  CommandRecorder rec(*ctx_);
  rec.copy(buffer_, offset, staging.handle(), 0, bytes);
  rec.submit_and_wait();
  std::memcpy(data, staging.mapped(), bytes);
}

}  // namespace nlos::gpu
