#include "deconv/step_atoms.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace nlos {

std::vector<double> causal_decay_taps(double decay_bins, int max_taps) {
  if (!(decay_bins > 0) || !std::isfinite(decay_bins))
    throw InputError("SBL's step and decay atoms need a decay length above 0 bins");
  const int len = std::max(1, std::min(max_taps, static_cast<int>(std::ceil(6 * decay_bins - 1e-3))));
  std::vector<double> taps(len);
  double sum = 0;
  for (int k = 0; k < len; ++k) sum += taps[k] = std::exp(-k / decay_bins);
  for (double& a : taps) a /= sum;
  return taps;
}

PreparedIrf irf_convolved_with_atom(const PreparedIrf& irf, const std::vector<double>& atom) {
  PreparedIrf out = irf;
  const int l = irf.length(), len = static_cast<int>(atom.size());
  out.h.assign(l + len - 1, 0.0);
  for (int i = 0; i < l; ++i)
    for (int k = 0; k < len; ++k) out.h[i + k] += irf.h[i] * atom[k];
  out.peak = static_cast<int>(std::max_element(out.h.begin(), out.h.end()) - out.h.begin());
  out.source = irf.source + " convolved with a step atom";
  return out;
}

void synthesise_steps(const std::vector<double>& atom, double* y, int t) {
  const int len = static_cast<int>(atom.size());
  // From the last bin down, so that each bin's own value is read before anything is added to it.
  for (int i = t - 1; i >= 0; --i) {
    const double v = y[i];
    if (v == 0) continue;
    y[i] = v * atom[0];
    for (int k = 1; k < len && i + k < t; ++k) y[i + k] += v * atom[k];
  }
}

}  // namespace nlos
