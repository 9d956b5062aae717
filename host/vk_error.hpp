// Errors of the Vulkan side. DeviceError names the failing call and its VkResult; a
// DeviceLimitError is an input the device cannot hold (the CLI reports it like any bad input).
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <stdexcept>
#include <string>

#include "core/errors.hpp"

namespace nlos::gpu {

class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DeviceLimitError : public InputError {
 public:
  using InputError::InputError;
};

const char* vk_result_name(VkResult r);

// "258 MiB": sizes in the limit errors.
std::string format_mib(std::size_t bytes);

// Throws DeviceError("CALL failed: VK_ERROR_...") unless r is VK_SUCCESS.
void vk_check(VkResult r, const char* call);

}  // namespace nlos::gpu

#define NLOS_VK(call) ::nlos::gpu::vk_check((call), #call)
