// What every GPU test shares: one Vulkan backend for the test program, with validation layers
// on, and the rule for a machine without a Vulkan device — skip with a message, unless
// NLOS_REQUIRE_GPU=1 (set by tools/run_tests.sh and CI), where it is a failure: a GPU test
// that silently skips is a test that does not exist.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "stages/gpu_backend.hpp"

namespace nlos::test {

inline bool gpu_required() {
  const char* v = std::getenv("NLOS_REQUIRE_GPU");
  return v && std::strcmp(v, "1") == 0;
}

// The backend, or null with the reason in `why`.
inline gpu::GpuBackend* shared_gpu_backend(std::string* why) {
  static std::unique_ptr<gpu::GpuBackend> backend;
  static std::string failure;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      gpu::ContextOptions options;
      options.validation = true;
      backend = std::make_unique<gpu::GpuBackend>(options);
      backend->force_device_sbl(true);  // the tests exercise every device stage, lavapipe included
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  if (why) *why = failure;
  return backend.get();
}

// A fixture whose tests run on the shared backend and fail on any validation error.
class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    gpu_ = shared_gpu_backend(&why);
    if (!gpu_) {
      if (gpu_required()) FAIL() << "no usable Vulkan device and NLOS_REQUIRE_GPU=1: " << why;
      GTEST_SKIP() << "no usable Vulkan device (" << why << "); install mesa-vulkan-drivers";
    }
    errors_before_ = gpu_->context().validation_errors();
  }
  void TearDown() override {
    if (gpu_) {
      EXPECT_EQ(gpu_->context().validation_errors(), errors_before_) << "Vulkan validation reported errors";
    }
  }
  gpu::GpuBackend& gpu() { return *gpu_; }

 private:
  gpu::GpuBackend* gpu_ = nullptr;
  int errors_before_ = 0;
};

}  // namespace nlos::test
