// Small statistics of 1-D signals shared by the IRF reader and the metrics.
#pragma once

#include <cstddef>

namespace nlos {

std::size_t argmax(const double* v, std::size_t n);
// Where a signal crosses half its global maximum on either side of it, in (fractional)
// samples, by linear interpolation between samples; the ends of the signal bound it.
struct HalfMaximumCrossings {
  double before = 0;     // the last crossing before the peak
  std::size_t peak = 0;  // the global maximum
  double after = 0;      // the first crossing after the peak
  double width() const { return after - before; }
};
HalfMaximumCrossings half_maximum_crossings(const double* v, std::size_t n);

// Full width at half maximum around the global maximum, in samples (half_maximum_crossings).
double fwhm_samples(const double* v, std::size_t n);

}  // namespace nlos
