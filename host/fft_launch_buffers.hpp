// The buffer array an FFT plan hands VkFFT at each launch.
//
// VkFFT 1.2.26 decides whether to rewrite a plan's descriptor sets by comparing the ADDRESS
// of the launch's buffer array with the address it kept from the last launch, and keeps that
// address. An array that lives only for the call is freed afterwards; the next launch's array
// can be allocated at the same address with other buffers in it, and VkFFT then transforms
// the previous launch's buffer again and leaves the new one as it was. (Seen as an LCT whose
// spectrum came out untransformed, about once in 600 runs, and its PSF spectrum transformed
// twice.) So the arrays live here, two of them: a launch on the same buffers as the last
// gets the same address, a launch on other buffers gets the other array, whose address
// cannot be the live one VkFFT kept.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <vector>

namespace nlos::gpu {

class FftLaunchBuffers {
 public:
  // The array to pass as VkFFTLaunchParams::buffer: it holds `handles`, keeps its address
  // until a later call with other handles, and has a new address whenever the handles differ
  // from the last call's.
  VkBuffer* for_launch(const std::vector<VkBuffer>& handles) {
    if (handles != arrays_[current_]) {
      current_ ^= 1;
      arrays_[current_] = handles;
    }
    return arrays_[current_].data();
  }

 private:
  std::array<std::vector<VkBuffer>, 2> arrays_;
  int current_ = 0;
};

}  // namespace nlos::gpu
