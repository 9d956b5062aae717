#include "vk_error.hpp"

#include <sstream>

namespace nlos::gpu {

const char* vk_result_name(VkResult r) {
  switch (r) {
#define NLOS_CASE(x) case x: return #x;
    NLOS_CASE(VK_SUCCESS)
    NLOS_CASE(VK_NOT_READY)
    NLOS_CASE(VK_TIMEOUT)
    NLOS_CASE(VK_INCOMPLETE)
    NLOS_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    NLOS_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    NLOS_CASE(VK_ERROR_INITIALIZATION_FAILED)
    NLOS_CASE(VK_ERROR_DEVICE_LOST)
    NLOS_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    NLOS_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    NLOS_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    NLOS_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    NLOS_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    NLOS_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    NLOS_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    NLOS_CASE(VK_ERROR_FRAGMENTED_POOL)
    NLOS_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    NLOS_CASE(VK_ERROR_UNKNOWN)
#undef NLOS_CASE
    default: return "VkResult(unknown)";
  }
}

std::string format_mib(std::size_t bytes) {
  std::ostringstream s;
  s.precision(4);
  s << bytes / (1024.0 * 1024.0) << " MiB";
  return s.str();
}

void vk_check(VkResult r, const char* call) {
  if (r == VK_SUCCESS) return;
  throw DeviceError(std::string(call) + " failed: " + vk_result_name(r) + " (" + std::to_string(static_cast<int>(r)) + ")");
}

}  // namespace nlos::gpu
