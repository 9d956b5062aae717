#include "deconv/prior_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/errors.hpp"

namespace nlos {

CouplingAverage parse_coupling_average(const std::string& name) {
  if (name == "variances") return CouplingAverage::Variances;
  if (name == "precisions") return CouplingAverage::Precisions;
  if (name == "certainty") return CouplingAverage::Certainty;
  throw InputError("unknown --sbl-coupling-average '" + name + "' (expected variances, precisions or certainty)");
}

const char* coupling_average_name(CouplingAverage a) {
  switch (a) {
    case CouplingAverage::Variances: return "variances";
    case CouplingAverage::Precisions: return "precisions";
    case CouplingAverage::Certainty: return "certainty";
  }
  return "variances";
}

namespace {

// (C v)_i unnormalised: v_i + beta (the `earlier` before + the `later` after). With
// `transpose`, (C^T v)_i: the sides swap. Columns past either end are left out.
double coupled_sum(const double* v, int n, int i, const CouplingShape& c, bool transpose) {
  const int before = transpose ? c.later : c.earlier, after = transpose ? c.earlier : c.later;
  double side = 0;
  for (int d = c.stride; d <= before * c.stride; d += c.stride) side += i - d >= 0 ? v[i - d] : 0;
  for (int d = c.stride; d <= after * c.stride; d += c.stride) side += i + d < n ? v[i + d] : 0;
  return v[i] + c.beta * side;
}

// Whether any column coupled to i (itself included, ends left out) is marked unsupported.
bool touches_unsupported(const double* alpha, int n, int i, const CouplingShape& c) {
  if (alpha[i] < 0) return true;
  for (int d = c.stride; d <= c.earlier * c.stride; d += c.stride)
    if (i - d >= 0 && alpha[i - d] < 0) return true;
  for (int d = c.stride; d <= c.later * c.stride; d += c.stride)
    if (i + d < n && alpha[i + d] < 0) return true;
  return false;
}

}  // namespace

void couple_prior(const double* fresh, int n, const CouplingShape& c, CouplingAverage average,
                  double* work, double* gamma, const double* certainty, double certainty_power) {
  const double norm = 1 + (c.earlier + c.later) * c.beta;
  if (average == CouplingAverage::Variances) {
    for (int i = 0; i < n; ++i) gamma[i] = coupled_sum(fresh, n, i, c, false) / norm;
    return;
  }
  if (average == CouplingAverage::Certainty && certainty == nullptr)
    throw std::logic_error("couple_prior: the certainty average needs each bin's certainty");
  // alpha_j = 1 / (C^T fresh)_j; -1 marks a column no fresh variance reaches (infinite precision).
  double* alpha = work;
  for (int j = 0; j < n; ++j) {
    const double w = coupled_sum(fresh, n, j, c, true) / norm;
    alpha[j] = w > 0 ? 1.0 / w : -1.0;
  }
  double most_certain = 0;
  if (average == CouplingAverage::Certainty)
    for (int i = 0; i < n; ++i) most_certain = std::max(most_certain, certainty[i]);
  for (int i = 0; i < n; ++i) {
    double harmonic = 0;
    if (!touches_unsupported(alpha, n, i, c)) {
      const double precision = coupled_sum(alpha, n, i, c, false) / norm;
      harmonic = std::isfinite(precision) && precision > 0 ? 1.0 / precision : 0.0;
    }
    if (average == CouplingAverage::Precisions) {
      gamma[i] = harmonic;
      continue;
    }
    const double relative = most_certain > 0 ? certainty[i] / most_certain : 0.0;
    const double weight = certainty_power == 1 ? relative : std::pow(relative, certainty_power);
    gamma[i] = weight * harmonic + (1 - weight) * coupled_sum(fresh, n, i, c, false) / norm;
  }
}

}  // namespace nlos
