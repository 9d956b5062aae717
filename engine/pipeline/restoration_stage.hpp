// The deconvolution front end as a pipeline stage: find and prepare the IRF, restore every
// pixel of a preprocessed cube, and describe what was done for report.json.
#pragma once

#include <functional>
#include <string>

#include "deconv/restoration.hpp"
#include "pipeline/reconstruction_backend.hpp"
#include "io/json_writer.hpp"

namespace nlos {

struct DeconvolutionOptions {
  RestorationSettings settings;
  std::string irf;  // file, gauss:FWHM_PS, emg:FWHM_PS,TAIL_PS; empty = the bundled measured IRF
};

struct RestorationOutcome {
  RestorationResult result;
  PreparedIrf irf;
};

// The measured SPAD IRF bundled in assets/ (found through $NLOS_ASSETS or next to the
// executable's build tree); throws InputError if it cannot be found.
std::string default_irf_path();

using MessageFn = std::function<void(const std::string&)>;

// Loads and prepares the IRF for the cube's bin width (reported through `progress`).
PreparedIrf prepare_deconvolution_irf(const TransientCube& cube, const DeconvolutionOptions& options,
                                      const MessageFn& progress);

// The request a backend restores with; `irf` and `options` must outlive it.
RestorationRequest make_restoration_request(int first_valid_bin, const PreparedIrf& irf,
                                            const DeconvolutionOptions& options, const MessageFn& progress);

// One line for people: the windows, how many pixels were restored (converged, at the cap,
// fallbacks, restored on their neighbourhood's echo), how many were empty, and the time.
std::string restoration_summary(const RestorationResult& r);

// IRF preparation and restoration on `backend`; the outcome holds the restored cube.
RestorationOutcome run_restoration(const TransientCube& cube, int first_valid_bin, const DeconvolutionOptions& options,
                                   const MessageFn& progress, ReconstructionBackend& backend, StageTimes* times);

Json restoration_report(const RestorationOutcome& outcome, const DeconvolutionOptions& options);

}  // namespace nlos
