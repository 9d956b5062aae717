// Small statistics of 1-D signals shared by the IRF reader and the metrics.
#pragma once

#include <cstddef>

namespace nlos {

std::size_t argmax(const double* v, std::size_t n);
// Full width at half maximum around the global maximum, in samples, with linear
// interpolation of the half-maximum crossings (the ends of the signal bound it).
double fwhm_samples(const double* v, std::size_t n);

}  // namespace nlos
