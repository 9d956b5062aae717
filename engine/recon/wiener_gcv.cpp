#include "recon/wiener_gcv.hpp"

#include <algorithm>
#include <cmath>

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

WienerGcv GcvSums::finish(double grid_size) const {
  WienerGcv out;
  out.snr = snr_;
  out.score.resize(snr_.size());
  for (std::size_t j = 0; j < snr_.size(); ++j)
    out.score[j] = trace_[j] > 0 ? grid_size * residual_[j] / (trace_[j] * trace_[j]) : INFINITY;
  out.best = static_cast<std::size_t>(std::min_element(out.score.begin(), out.score.end()) - out.score.begin());
  return out;
}

}  // namespace nlos
