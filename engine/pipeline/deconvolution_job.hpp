// `nlos deconv`: read and preprocess a capture, restore its transients, and write the
// restored cube (restored.npy, shape (Nx, Ny, T) at the working bin width), a PNG comparing
// raw and restored transients of a few pixels, every pixel's status (status.npy and
// status.png, pipeline/pixel_status.hpp) and report.json. All or nothing on disk.
#pragma once

#include <utility>
#include <vector>

#include "pipeline/reconstruction.hpp"

namespace nlos {

struct DeconvolutionJobResult {
  RestorationOutcome outcome;
  std::vector<std::pair<int, int>> plotted_pixels;
  std::vector<std::string> files;
  Json report;
};

// `pixels` to plot; empty = four pixels spread over the range of echo strengths.
DeconvolutionJobResult run_deconvolution_job(const ReconstructionJob& job, std::vector<std::pair<int, int>> pixels,
                                             const ProgressFn& progress);

}  // namespace nlos
