// Instrument response functions (IRF): the histogram a single, infinitely short return would
// produce. Read from
//   .mat  `t_1` (seconds) and `counts_1`, as the SPAD jitter measurements in ../shared/data
//         (also accepted: `t`/`counts`, or a lone `irf` vector at the capture's bin width);
//   .csv  two columns, time in seconds and counts, an optional header line;
//   .npy  a 1-D vector of counts at the capture's bin width.
// Processing (resampling to the capture's bins, background, normalisation) belongs to the
// deconvolution front end; this only reads and checks.
#pragma once

#include <string>
#include <vector>

namespace nlos {

struct Irf {
  std::vector<double> counts;
  // Sample times in seconds; empty when the samples are at the capture's bin width.
  std::vector<double> time_s;
  std::string source;

  bool has_times() const { return !time_s.empty(); }
  std::size_t peak_index() const;
  // Full width at half maximum in samples (linear interpolation between samples).
  double fwhm_samples() const;
};

Irf read_irf(const std::string& path);  // throws InputError

}  // namespace nlos
