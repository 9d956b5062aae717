// Flags shared by the subcommands that read a capture (reconstruct, deconv): how to read and
// preprocess it, and how to restore its transients.
#pragma once

#include <memory>
#include <vector>

#include "arguments.hpp"
#include "pipeline/reconstruction.hpp"

namespace nlos::cli {

std::vector<FlagSpec> capture_flag_specs();
std::vector<FlagSpec> deconv_flag_specs(bool deconv_required);
std::vector<FlagSpec> run_flag_specs();  // --threads, --quiet
std::vector<FlagSpec> backend_flag_specs();  // --backend, --device

void apply_capture_flags(const Arguments& a, ReconstructionJob& job);
void apply_deconv_flags(const Arguments& a, DeconvolutionOptions& options, DeconvMethod default_method);
// Applies --threads; returns the progress printer (null with --quiet).
ProgressFn apply_run_flags(const Arguments& a);
// --backend gpu|cpu and --device: the Vulkan backend, or null for the CPU reference. Without
// --backend: the GPU where a Vulkan device exists, else the CPU with a one-line notice.
std::unique_ptr<ReconstructionBackend> make_backend(const Arguments& a);

template <typename... Lists>
std::vector<FlagSpec> join(Lists... lists) {
  std::vector<FlagSpec> out;
  (out.insert(out.end(), lists.begin(), lists.end()), ...);
  return out;
}

}  // namespace nlos::cli
