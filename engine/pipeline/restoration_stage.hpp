// The deconvolution front end as a pipeline stage: find and prepare the IRF, restore every
// pixel of a preprocessed cube, and describe what was done for report.json.
#pragma once

#include <functional>
#include <string>

#include "deconv/restoration.hpp"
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

RestorationOutcome run_restoration(const TransientCube& cube, int first_valid_bin, const DeconvolutionOptions& options,
                                   const std::function<void(const std::string&)>& progress);

Json restoration_report(const RestorationOutcome& outcome, const DeconvolutionOptions& options);

}  // namespace nlos
