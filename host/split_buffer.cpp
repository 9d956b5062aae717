#include "split_buffer.hpp"

#include <algorithm>

#include "commands.hpp"
#include "context.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {
namespace {

std::size_t round_up(std::size_t v, std::size_t m) { return (v + m - 1) / m * m; }

}  // namespace

int SplitBuffer::chunks_needed(const VulkanContext& ctx, std::size_t bytes, std::size_t granule) {
  const std::size_t limit = ctx.binding_limit() / granule * granule;
  return static_cast<int>(std::max<std::size_t>(1, (bytes + limit - 1) / limit));
}

SplitBuffer::SplitBuffer(VulkanContext& ctx, std::size_t bytes, const std::string& what, std::size_t granule)
    : bytes_(bytes) {
  const int k = chunks_needed(ctx, bytes, granule);
  if (k > kMaxChunks)
    throw DeviceLimitError(what + " needs " + format_mib(bytes) + ", more than " + std::to_string(kMaxChunks) +
                           " storage bindings of " + format_mib(ctx.binding_limit()) + " on " + ctx.info().name +
                           " (bin the time axis or crop the scan)");
  chunk_bytes_ = round_up((bytes + k - 1) / k, granule);
  for (int i = 0; i < k; ++i)
    chunks_.emplace_back(ctx, chunk_bytes_, k == 1 ? what : what + " (part " + std::to_string(i + 1) + "/" + std::to_string(k) + ")");
}

std::vector<VkBuffer> SplitBuffer::handles() const {
  std::vector<VkBuffer> out;
  for (const DeviceBuffer& c : chunks_) out.push_back(c.handle());
  return out;
}

std::vector<BufferRange> SplitBuffer::bindings() const {
  std::vector<BufferRange> out;
  for (int i = 0; i < kMaxChunks; ++i) out.push_back({&chunks_[std::min(i, chunk_count() - 1)]});
  return out;
}

void SplitBuffer::upload(const void* data, std::size_t bytes) {
  if (bytes > bytes_) throw DeviceError("upload past the end of a split buffer");
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t offset = 0, i = 0; offset < bytes; offset += chunk_bytes_, ++i)
    chunks_[i].upload(p + offset, std::min(chunk_bytes_, bytes - offset));
}

void SplitBuffer::fill_zero(CommandRecorder& rec) const {
  for (const DeviceBuffer& c : chunks_) rec.fill_zero(c.handle(), c.bytes());
}

}  // namespace nlos::gpu
