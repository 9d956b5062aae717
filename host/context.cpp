#include "context.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "core/errors.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

const char* type_name(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

// Lower is preferred.
int type_rank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

bool layer_available(const char* name) {
  std::uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  return std::any_of(layers.begin(), layers.end(), [&](auto& l) { return std::strcmp(l.layerName, name) == 0; });
}

VkInstance create_instance(bool validation) {
  VkApplicationInfo app{};
  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "nlos";
  app.pEngineName = "nlos";
  app.apiVersion = VK_API_VERSION_1_1;
  VkInstanceCreateInfo ci{};
  ci.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  ci.pApplicationInfo = &app;
  const char* layer = kValidationLayer;
  const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  if (validation) {
    ci.enabledLayerCount = 1;
    ci.ppEnabledLayerNames = &layer;
    ci.enabledExtensionCount = 1;
    ci.ppEnabledExtensionNames = &extension;
  }
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&ci, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
    throw DeviceError(std::string("no Vulkan driver (vkCreateInstance: ") + vk_result_name(r) +
                      "); install mesa-vulkan-drivers or use --backend cpu");
  vk_check(r, "vkCreateInstance");
  return instance;
}

DeviceInfo describe(VkPhysicalDevice pd, int index) {
  VkPhysicalDeviceSubgroupProperties subgroup{};
  subgroup.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
  VkPhysicalDeviceProperties2 props2{};
  props2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  VkPhysicalDeviceMaintenance3Properties maint3{};
  maint3.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES;
  props2.pNext = &subgroup;
  subgroup.pNext = &maint3;
  vkGetPhysicalDeviceProperties2(pd, &props2);
  const VkPhysicalDeviceProperties& p = props2.properties;
  VkPhysicalDeviceFeatures features{};
  vkGetPhysicalDeviceFeatures(pd, &features);
  VkPhysicalDeviceMemoryProperties mem{};
  vkGetPhysicalDeviceMemoryProperties(pd, &mem);
  DeviceInfo d;
  d.index = index;
  d.name = p.deviceName;
  d.type = type_name(p.deviceType);
  for (std::uint32_t h = 0; h < mem.memoryHeapCount; ++h)
    if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) d.device_local_bytes += mem.memoryHeaps[h].size;
  d.max_storage_buffer_range = p.limits.maxStorageBufferRange;
  d.max_allocation_bytes = maint3.maxMemoryAllocationSize;
  d.max_shared_memory = p.limits.maxComputeSharedMemorySize;
  d.max_storage_buffers_per_stage = p.limits.maxPerStageDescriptorStorageBuffers;
  d.max_workgroup_invocations = p.limits.maxComputeWorkGroupInvocations;
  d.subgroup_size = subgroup.subgroupSize;
  d.timestamp_period_ns = p.limits.timestampPeriod;
  d.timestamps = p.limits.timestampComputeAndGraphics == VK_TRUE;
  d.float64 = features.shaderFloat64 == VK_TRUE;
  d.api_version = std::to_string(VK_API_VERSION_MAJOR(p.apiVersion)) + "." +
                  std::to_string(VK_API_VERSION_MINOR(p.apiVersion)) + "." +
                  std::to_string(VK_API_VERSION_PATCH(p.apiVersion));
  return d;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
  std::uint32_t n = 0;
  NLOS_VK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
  std::vector<VkPhysicalDevice> out(n);
  NLOS_VK(vkEnumeratePhysicalDevices(instance, &n, out.data()));
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

int choose_device(const std::vector<DeviceInfo>& devices, const std::vector<VkPhysicalDevice>& pds,
                  const std::string& selector) {
  if (devices.empty()) throw DeviceError("the Vulkan driver reports no device; use --backend cpu");
  if (!selector.empty()) {
    const bool numeric = std::all_of(selector.begin(), selector.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
    if (numeric) {
      const int i = std::stoi(selector);
      if (i < 0 || i >= static_cast<int>(devices.size()))
        throw InputError("--device " + selector + ": no such device index (this machine has " +
                         std::to_string(devices.size()) + " Vulkan device(s), see nlos devices)");
      return i;
    }
    for (const DeviceInfo& d : devices)
      if (lower(d.name).find(lower(selector)) != std::string::npos) return d.index;
    throw InputError("--device " + selector + ": no Vulkan device has that in its name (see nlos devices)");
  }
  int best = 0;
  VkPhysicalDeviceProperties p{}, q{};
  for (int i = 1; i < static_cast<int>(pds.size()); ++i) {
    vkGetPhysicalDeviceProperties(pds[i], &p);
    vkGetPhysicalDeviceProperties(pds[best], &q);
    if (type_rank(p.deviceType) < type_rank(q.deviceType)) best = i;
  }
  return best;
}

}  // namespace

std::vector<DeviceInfo> list_devices() {
  VkInstance instance = create_instance(false);
  std::vector<DeviceInfo> out;
  try {
    const auto pds = physical_devices(instance);
    for (std::size_t i = 0; i < pds.size(); ++i) out.push_back(describe(pds[i], static_cast<int>(i)));
  } catch (...) {
    vkDestroyInstance(instance, nullptr);
    throw;
  }
  vkDestroyInstance(instance, nullptr);
  return out;
}

VkBool32 VKAPI_PTR VulkanContext::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void* self) {
  auto* ctx = static_cast<VulkanContext*>(self);
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    ++ctx->validation_errors_;
    const std::string msg = data && data->pMessage ? data->pMessage : "(no message)";
    if (ctx->messages_.size() < 32) ctx->messages_.push_back(msg);
    std::cerr << "vulkan validation error: " << msg << "\n";
  }
  return VK_FALSE;
}

VulkanContext::VulkanContext(const ContextOptions& options) {
  validation_ = options.validation || env_flag("NLOS_VULKAN_VALIDATION");
  if (validation_ && !layer_available(kValidationLayer))
    throw DeviceError(std::string("validation requested but ") + kValidationLayer +
                      " is not installed (Debian: vulkan-validationlayers)");
  instance_ = create_instance(validation_);
  try {
    if (validation_) {
      auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
      if (!create) throw DeviceError("vkCreateDebugUtilsMessengerEXT is not available");
      VkDebugUtilsMessengerCreateInfoEXT mi{};
      mi.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
      mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
      mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
      mi.pfnUserCallback = &VulkanContext::on_message;
      mi.pUserData = this;
      NLOS_VK(create(instance_, &mi, nullptr, &messenger_));
    }
    const auto pds = physical_devices(instance_);
    std::vector<DeviceInfo> infos;
    for (std::size_t i = 0; i < pds.size(); ++i) infos.push_back(describe(pds[i], static_cast<int>(i)));
    std::string selector = options.device_selector;
    if (selector.empty())
      if (const char* env = std::getenv("NLOS_DEVICE")) selector = env;
    const int chosen = choose_device(infos, pds, selector);
    physical_ = pds[chosen];
    info_ = infos[chosen];
    binding_limit_ = info_.max_storage_buffer_range;
    std::size_t cap = options.max_binding_bytes;
    if (const char* env = std::getenv("NLOS_MAX_BINDING_BYTES")) cap = std::strtoull(env, nullptr, 10);
    if (cap > 0) binding_limit_ = std::min(binding_limit_, cap);

    std::uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> families(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &nq, families.data());
    bool found = false;
    for (std::uint32_t i = 0; i < nq && !found; ++i)
      if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) {
        queue_family_ = i;
        found = true;
      }
    if (!found) throw DeviceError(info_.name + " has no compute queue");
    info_.timestamps = info_.timestamps && families[queue_family_].timestampValidBits > 0;

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo qi{};
    qi.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    qi.queueFamilyIndex = queue_family_;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    // No optional feature is needed: every kernel is float32 (the f-k Stolt positions are
    // written to keep float32's precision, see fk_stolt.comp).
    VkPhysicalDeviceFeatures features{};
    VkDeviceCreateInfo di{};
    di.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.pEnabledFeatures = &features;
    NLOS_VK(vkCreateDevice(physical_, &di, nullptr, &device_));
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

    VkCommandPoolCreateInfo pi{};

    pi.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pi.queueFamilyIndex = queue_family_;
    NLOS_VK(vkCreateCommandPool(device_, &pi, nullptr, &pool_));
    VkFenceCreateInfo fi{};
    fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    NLOS_VK(vkCreateFence(device_, &fi, nullptr, &fence_));
  } catch (...) {
    release();
    throw;
  }
}

VulkanContext::~VulkanContext() { release(); }

void VulkanContext::release() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    if (fence_) vkDestroyFence(device_, fence_, nullptr);
    if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
  device_ = VK_NULL_HANDLE;
  fence_ = VK_NULL_HANDLE;
  pool_ = VK_NULL_HANDLE;
  messenger_ = VK_NULL_HANDLE;
  instance_ = VK_NULL_HANDLE;
}

std::uint32_t VulkanContext::memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                                         VkMemoryPropertyFlags preferred) const {
  VkPhysicalDeviceMemoryProperties mem{};
  vkGetPhysicalDeviceMemoryProperties(physical_, &mem);
  for (int pass = 0; pass < 2; ++pass) {
    const VkMemoryPropertyFlags want = pass == 0 ? (required | preferred) : required;
    for (std::uint32_t i = 0; i < mem.memoryTypeCount; ++i)
      if ((type_bits & (1u << i)) && (mem.memoryTypes[i].propertyFlags & want) == want) return i;
  }
  throw DeviceError(info_.name + " has no memory type with the required properties");
}

}  // namespace nlos::gpu
