#include "metrics/signal_stats.hpp"

namespace nlos {

std::size_t argmax(const double* v, std::size_t n) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (v[i] > v[best]) best = i;
  return best;
}

HalfMaximumCrossings half_maximum_crossings(const double* v, std::size_t n) {
  HalfMaximumCrossings c;
  if (n == 0) return c;
  const std::size_t p = argmax(v, n);
  const double half = v[p] / 2;
  c.peak = p;
  c.before = 0;
  c.after = static_cast<double>(n - 1);
  for (std::size_t i = p; i > 0; --i)
    if (v[i - 1] < half) {
      c.before = (i - 1) + (half - v[i - 1]) / (v[i] - v[i - 1]);
      break;
    }
  for (std::size_t i = p; i + 1 < n; ++i)
    if (v[i + 1] < half) {
      c.after = i + (v[i] - half) / (v[i] - v[i + 1]);
      break;
    }
  return c;
}

double fwhm_samples(const double* v, std::size_t n) { return half_maximum_crossings(v, n).width(); }

}  // namespace nlos
