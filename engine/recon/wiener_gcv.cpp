#include "recon/wiener_gcv.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace nlos {

const std::vector<double>& gcv_snr_candidates() {
  static const std::vector<double> candidates = [] {
    std::vector<double> c;
    for (int k = -20; k <= 28; ++k) c.push_back(std::pow(2.0, k / 2.0));
    return c;
  }();
  return candidates;
}

GcvSums::GcvSums(const std::vector<double>& snrs)
    : snr_(snrs), lambda_(snrs.size()), residual_(snrs.size(), 0.0), trace_(snrs.size(), 0.0) {
  for (std::size_t j = 0; j < snrs.size(); ++j) lambda_[j] = 1.0 / snrs[j];
}

void GcvSums::add(double psf_power, double data_power, double weight) {
  for (std::size_t j = 0; j < lambda_.size(); ++j) {
    const double r = lambda_[j] / (psf_power + lambda_[j]);
    residual_[j] += weight * r * r * data_power;
    trace_[j] += weight * r;
  }
}

void GcvSums::merge(const GcvSums& other) {
  for (std::size_t j = 0; j < residual_.size(); ++j) {
    residual_[j] += other.residual_[j];
    trace_[j] += other.trace_[j];
  }
}

WienerGcv GcvSums::finish(double grid_size) const { return wiener_gcv_from_sums(snr_, residual_, trace_, grid_size); }

WienerGcv wiener_gcv_from_sums(const std::vector<double>& snrs, const std::vector<double>& residual,
                               const std::vector<double>& trace, double grid_size) {
  if (snrs.empty() || residual.size() != snrs.size() || trace.size() != snrs.size())
    throw InputError("GCV: one residual and one trace per candidate are needed");
  WienerGcv out;
  out.snr = snrs;
  out.score.resize(snrs.size());
  for (std::size_t j = 0; j < snrs.size(); ++j)
    out.score[j] = trace[j] > 0 ? grid_size * residual[j] / (trace[j] * trace[j]) : INFINITY;
  out.best = static_cast<std::size_t>(std::min_element(out.score.begin(), out.score.end()) - out.score.begin());
  return out;
}

}  // namespace nlos
