// The SPIR-V of every compute shader, embedded at build time (see CMakeLists.txt).
#pragma once

#include <cstdint>
#include <span>

namespace nlos::shaders {

enum class Shader { LctPad, LctWiener, LctFilter, LctGcvSums, LctGcvChoose, LctUnpad, IrfConvolve, FkPad, FkStolt, FkUnpad, RestoreFacts, RestoreNeighbourhood, SblInit, SblPosterior, SblShared, SblUpdate, SblFinish, RlDeconvolve,
                    TikhonovDeconvolve, VolumeProjections };

std::span<const std::uint32_t> spirv(Shader s);
const char* name(Shader s);

}  // namespace nlos::shaders
