// nlos devices: every Vulkan device the loader reports, with the limits this engine runs into
// (per-binding storage range, allocation size, shared memory, subgroup size, fp64).
#include <iomanip>
#include <iostream>

#include "arguments.hpp"
#include "commands.hpp"
#include "context.hpp"
#include "core/errors.hpp"
#include "vk_error.hpp"

namespace nlos::cli {
namespace {

std::string mib(std::uint64_t bytes) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(0) << bytes / (1024.0 * 1024.0) << " MiB";
  return s.str();
}

}  // namespace

int run_devices(const std::vector<std::string>& args) {
  const std::vector<FlagSpec> flags;
  Arguments a(flags, args);
  if (a.help_requested()) {
    std::cout << "Usage: nlos devices\n\nLists the Vulkan devices; `--device INDEX|NAME` (or NLOS_DEVICE) picks one.\n";
    return 0;
  }
  if (!a.positional().empty()) throw InputError("devices takes no arguments");
  std::vector<gpu::DeviceInfo> devices;
  try {
    devices = gpu::list_devices();
  } catch (const gpu::DeviceError& e) {
    std::cout << "no Vulkan devices: " << e.what() << "\n";
    return 0;
  }
  if (devices.empty()) std::cout << "no Vulkan devices (install mesa-vulkan-drivers for the CPU device lavapipe)\n";
  for (const gpu::DeviceInfo& d : devices) {
    std::cout << d.index << ": " << d.name << " (" << d.type << ", Vulkan " << d.api_version << ")\n"
              << "   device-local memory " << mib(d.device_local_bytes) << ", largest allocation "
              << mib(d.max_allocation_bytes) << ", storage binding " << mib(d.max_storage_buffer_range) << "\n"
              << "   shared memory " << d.max_shared_memory / 1024 << " KiB, work group <= "
              << d.max_workgroup_invocations << ", subgroup " << d.subgroup_size << ", fp64 "
              << (d.float64 ? "yes" : "no") << ", timestamps " << (d.timestamps ? "yes" : "no") << "\n";
  }
  return 0;
}

}  // namespace nlos::cli
