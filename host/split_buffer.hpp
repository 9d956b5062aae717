// A large array stored as several equal storage buffers ("chunks"), each within the device's
// per-binding limit (maxStorageBufferRange: 128 MiB on lavapipe, 4 GiB on most GPUs). The
// work grids of LCT and f-k outgrow one binding long before they outgrow device memory.
// Shaders see the chunks as kMaxChunks bindings (see shaders/chunked.glsl; unused slots
// repeat the last chunk) and VkFFT as a multi-buffer sequence of the same chunks.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "buffer.hpp"
#include "pipeline.hpp"

namespace nlos::gpu {

class SplitBuffer {
 public:
  static constexpr int kMaxChunks = 8;

  SplitBuffer() = default;
  // Chunks are whole multiples of `granule` bytes (8: one complex float never straddles two).
  // Throws DeviceLimitError when more than kMaxChunks would be needed.
  SplitBuffer(VulkanContext& ctx, std::size_t bytes, const std::string& what, std::size_t granule = 8);

  std::size_t bytes() const { return bytes_; }
  std::size_t chunk_bytes() const { return chunk_bytes_; }
  int chunk_count() const { return static_cast<int>(chunks_.size()); }
  const DeviceBuffer& chunk(int i) const { return chunks_[i]; }
  std::vector<VkBuffer> handles() const;
  // kMaxChunks binding ranges, padded with the last chunk.
  std::vector<BufferRange> bindings() const;

  void upload(const void* data, std::size_t bytes);
  void fill_zero(class CommandRecorder& rec) const;

  // How many chunks `bytes` needs on this device.
  static int chunks_needed(const VulkanContext& ctx, std::size_t bytes, std::size_t granule = 8);

 private:
  std::vector<DeviceBuffer> chunks_;
  std::size_t bytes_ = 0, chunk_bytes_ = 0;
};

}  // namespace nlos::gpu
