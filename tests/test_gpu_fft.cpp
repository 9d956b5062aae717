// The VkFFT plan wrapper (host/fft_plan.*): the launch buffer arrays it hands VkFFT, and one
// plan taking turns on two buffers, each transform checked against the CPU's Fft3d.
// Tolerance: relative L2 <= 1e-5 (float32 on the device against double on the host).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "commands.hpp"
#include "context.hpp"
#include "fft_launch_buffers.hpp"
#include "fft_plan.hpp"
#include "gpu_test_support.hpp"
#include "recon/fft3d.hpp"
#include "split_buffer.hpp"

namespace nlos {
namespace {

VkBuffer fake_handle(std::uintptr_t v) { return reinterpret_cast<VkBuffer>(v); }

// VkFFT rewrites its descriptor sets only when the array's address changes: the same buffers
// must keep the address (no needless rewrite), other buffers must get another one, and the
// array must hold the buffers of the call.
TEST(FftLaunchBuffers, SameBuffersKeepTheAddressOtherBuffersGetAnother) {
  gpu::FftLaunchBuffers launches;
  const std::vector<VkBuffer> a{fake_handle(0x10)}, b{fake_handle(0x20)}, ab{fake_handle(0x10), fake_handle(0x20)};
  const std::vector<std::vector<VkBuffer>> sequence{a, a, b, a, b, b, ab, a, ab, ab, b};
  const VkBuffer* last = nullptr;
  const std::vector<VkBuffer>* last_handles = nullptr;
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    const VkBuffer* got = launches.for_launch(sequence[i]);
    ASSERT_NE(got, nullptr) << i;
    EXPECT_EQ(std::vector<VkBuffer>(got, got + sequence[i].size()), sequence[i]) << i;
    if (last_handles) {
      if (*last_handles == sequence[i]) EXPECT_EQ(got, last) << "launch " << i << ": same buffers, new address";
      else EXPECT_NE(got, last) << "launch " << i << ": other buffers at the last launch's address";
    }
    last = got;
    last_handles = &sequence[i];
  }
}

// A seeded real grid in the plan's real-to-complex layout, and its half spectrum from Fft3d.
struct RealGrid {
  std::vector<float> device_layout;
  std::vector<Complex> half_spectrum;  // [z][y][x < nx / 2 + 1]
};

RealGrid random_real_grid(const gpu::FftShape& shape, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  const Fft3d fft(shape.nz, shape.ny, shape.nx);
  ComplexGrid full(fft.size());
  RealGrid g;
  g.device_layout.assign(shape.buffer_bytes() / sizeof(float), 0.0f);
  const std::size_t line = shape.floats_per_line(), half = shape.complex_per_line();
  for (std::size_t row = 0; row < static_cast<std::size_t>(shape.nz) * shape.ny; ++row)
    for (int x = 0; x < shape.nx; ++x) {
      const float v = normal(rng);
      g.device_layout[row * line + x] = v;
      full[row * shape.nx + x] = v;
    }
  fft.forward(full);
  for (std::size_t row = 0; row < static_cast<std::size_t>(shape.nz) * shape.ny; ++row)
    for (std::size_t x = 0; x < half; ++x) g.half_spectrum.push_back(full[row * shape.nx + x]);
  return g;
}

double relative_error(const std::vector<float>& device_layout, const std::vector<Complex>& reference) {
  double diff = 0, norm = 0;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    diff += std::norm(Complex(device_layout[2 * k], device_layout[2 * k + 1]) - reference[k]);
    norm += std::norm(reference[k]);
  }
  return std::sqrt(diff / norm);
}

class GpuFftPlan : public test::GpuTest, public ::testing::WithParamInterface<gpu::FftShape> {};

// The LCT transforms its PSF with a plan and then the cube's grid with the same plan; a plan
// that kept working on the buffer of its last launch left the grid untransformed. Each turn
// uploads new data to one buffer and transforms it: that buffer must hold its spectrum and
// the other must still hold the spectrum of its own last turn.
TEST_P(GpuFftPlan, TakingTurnsOnTwoBuffersTransformsEachOneItIsGiven) {
  const gpu::FftShape shape = GetParam();
  gpu::VulkanContext& ctx = gpu().context();
  gpu::SplitBuffer buffers[2] = {gpu::SplitBuffer(ctx, shape.buffer_bytes(), "test grid A"),
                                 gpu::SplitBuffer(ctx, shape.buffer_bytes(), "test grid B")};
  const gpu::FftPlan plan(ctx, shape, buffers[0].chunk_count(), buffers[0].chunk_bytes());
  std::vector<Complex> expected[2];
  for (int turn = 0; turn < 24; ++turn) {
    const int mine = turn % 3 == 2 ? 1 - turn % 2 : turn % 2;  // mostly alternating, sometimes twice running
    const RealGrid grid = random_real_grid(shape, 100u + turn);
    buffers[mine].upload(grid.device_layout.data(), shape.buffer_bytes());
    gpu::CommandRecorder rec(ctx);
    rec.barrier();
    plan.record_forward(rec, buffers[mine]);
    rec.barrier();
    rec.submit_and_wait();
    expected[mine] = grid.half_spectrum;
    for (int which = 0; which < 2; ++which) {
      if (expected[which].empty()) continue;
      std::vector<float> got(shape.buffer_bytes() / sizeof(float));
      buffers[which].chunk(0).download(got.data(), shape.buffer_bytes());
      EXPECT_LE(relative_error(got, expected[which]), 1e-5) << "turn " << turn << ", buffer " << which;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, GpuFftPlan,
                         ::testing::Values(gpu::FftShape{32, 32, 128, true}, gpu::FftShape{24, 24, 68, true}),
                         [](const auto& info) {
                           const gpu::FftShape& s = info.param;
                           return std::to_string(s.nx) + "x" + std::to_string(s.ny) + "x" + std::to_string(s.nz);
                         });

}  // namespace
}  // namespace nlos
