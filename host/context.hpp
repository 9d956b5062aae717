// The Vulkan instance, the chosen physical device, its logical device with one compute queue,
// and a command pool. Device choice: the best of discrete, integrated, virtual, CPU (the first
// of each kind in enumeration order), unless a selector names one: its index in `nlos devices`
// or a case-insensitive part of its name. The selector comes from `--device` or from the
// environment variable NLOS_DEVICE.
// Validation: on request (tests always ask), VK_LAYER_KHRONOS_validation is enabled and a debug
// messenger counts every message of error severity and prints it; tests fail on any.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace nlos::gpu {

struct DeviceInfo {
  int index = 0;
  std::string name;
  std::string type;  // discrete, integrated, virtual, cpu, other
  std::uint64_t device_local_bytes = 0;
  std::uint64_t max_storage_buffer_range = 0;
  std::uint64_t max_allocation_bytes = 0;
  std::uint32_t max_shared_memory = 0;
  std::uint32_t max_storage_buffers_per_stage = 0;
  std::uint32_t max_workgroup_invocations = 0;
  std::uint32_t subgroup_size = 0;
  double timestamp_period_ns = 0;
  bool timestamps = false;
  bool float64 = false;
  std::string api_version;
};

struct ContextOptions {
  std::string device_selector;  // empty: NLOS_DEVICE, then the automatic choice
  bool validation = false;      // also switched on by NLOS_VULKAN_VALIDATION=1
  // Largest storage binding the engine uses, if below the device's own limit (0: the device's).
  // Also NLOS_MAX_BINDING_BYTES. Lets tests exercise split buffers on small volumes.
  std::size_t max_binding_bytes = 0;
};

// All devices the loader reports; empty when there is no Vulkan driver at all.
std::vector<DeviceInfo> list_devices();

class VulkanContext {
 public:
  explicit VulkanContext(const ContextOptions& options = {});
  ~VulkanContext();
  VulkanContext(const VulkanContext&) = delete;
  VulkanContext& operator=(const VulkanContext&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queue_family() const { return queue_family_; }
  VkCommandPool command_pool() const { return pool_; }
  const DeviceInfo& info() const { return info_; }
  // The per-binding size the engine respects: the device's, or less if asked for.
  std::size_t binding_limit() const { return binding_limit_; }
  bool validation_enabled() const { return validation_; }

  // Error-severity validation messages seen so far.
  int validation_errors() const { return validation_errors_.load(); }
  const std::vector<std::string>& validation_messages() const { return messages_; }

  // A memory type index with all of `required` among `type_bits`, preferring `preferred` too.
  std::uint32_t memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred = 0) const;

  // The fence VkFFT's configuration points at; also used for one-off submissions.
  VkFence* fence() { return &fence_; }

 private:
  void release();
  static VkBool32 VKAPI_PTR on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                       VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                       void* self);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  std::uint32_t queue_family_ = 0;
  DeviceInfo info_;
  bool validation_ = false;
  std::size_t binding_limit_ = 0;
  std::atomic<int> validation_errors_{0};
  std::vector<std::string> messages_;
};

}  // namespace nlos::gpu
