// A VkFFT plan for one 3-D transform shape, created once (VkFFT compiles its kernels at plan
// time: 0.1-0.5 s on lavapipe) and recorded into any number of command buffers.
// Layout: x fastest. Real-to-complex plans work in place on the padded real layout VkFFT
// expects: each x line holds 2 * (nx / 2 + 1) floats, i.e. nx / 2 + 1 complex values after the
// forward transform. The inverse is normalised (scaled by 1 / (nx ny nz)).
// The data may span several equal buffers (a SplitBuffer): VkFFT addresses them as one
// sequence. Buffers are passed at record time only: handing VkFFT the same buffer in its
// configuration and in the launch makes its Bluestein path (sizes with prime factors above
// 13) return zeros. The array of buffers handed to VkFFT at each launch is kept by the plan
// (fft_launch_buffers.hpp says why).
#pragma once

#include <cstddef>
#include <memory>

namespace nlos::gpu {

class VulkanContext;
class SplitBuffer;
class CommandRecorder;

struct FftShape {
  int nx = 0, ny = 0, nz = 0;
  bool real_to_complex = false;
  // Floats per x line in the buffer: 2 nx (complex) or 2 (nx / 2 + 1) (real-to-complex).
  std::size_t floats_per_line() const { return real_to_complex ? 2 * static_cast<std::size_t>(nx / 2 + 1) : 2 * static_cast<std::size_t>(nx); }
  std::size_t complex_per_line() const { return floats_per_line() / 2; }
  std::size_t buffer_bytes() const { return floats_per_line() * ny * nz * sizeof(float); }
  bool operator==(const FftShape&) const = default;
};

class FftPlan {
 public:
  // For data stored in `chunk_count` buffers of `chunk_bytes` each.
  FftPlan(VulkanContext& ctx, const FftShape& shape, int chunk_count, std::size_t chunk_bytes);
  ~FftPlan();
  FftPlan(const FftPlan&) = delete;
  FftPlan& operator=(const FftPlan&) = delete;

  const FftShape& shape() const { return shape_; }
  // Whether this plan serves data laid out as `buffer`.
  bool fits(const FftShape& shape, const SplitBuffer& buffer) const;
  // In place on `buffer` (at least shape().buffer_bytes()); barriers are the caller's.
  void record_forward(CommandRecorder& rec, const SplitBuffer& buffer) const;
  void record_inverse(CommandRecorder& rec, const SplitBuffer& buffer) const;

 private:
  struct Impl;
  void record(CommandRecorder& rec, const SplitBuffer& buffer, int direction) const;
  FftShape shape_;
  int chunk_count_ = 1;
  std::size_t chunk_bytes_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nlos::gpu
