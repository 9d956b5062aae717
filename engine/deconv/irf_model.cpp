#include "deconv/irf_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/number_text.hpp"
#include "metrics/signal_stats.hpp"

namespace nlos {
namespace {

constexpr double kFwhmToSigma = 1.0 / 2.354820045030949;  // 1 / (2 sqrt(2 ln 2))
// A synthetic IRF is sampled every picosecond over its whole span (12 sigma plus 12 tails), so
// its widths are bounded before sampling: at 100 ns each the span is 1.7 us, 1.7 M samples,
// where gauss:1e9 would ask for 5e9 and exhaust memory. No detector or laser is that slow,
// and the IRF must in any case be shorter than the capture (restoration_stage.cpp).
constexpr double kMaxSyntheticWidthPs = 1e5;

std::vector<double> parse_numbers(const std::string& spec, const std::string& args) {
  std::vector<double> v;
  std::stringstream ss(args);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const double x = finite_number(item).value_or(0);
    if (!(x > 0))
      throw InputError("--irf " + spec + ": '" + item + "' is not a positive number of picoseconds");
    if (x > kMaxSyntheticWidthPs)
      throw InputError("--irf " + spec + ": " + item + " ps is longer than a synthetic IRF may be (at most 100000 ps)");
    v.push_back(x);
  }
  return v;
}

// Exponentially modified Gaussian density at t (Gaussian centred at 0).
double emg_density(double t, double sigma, double tau) {
  const double lambda = 1.0 / tau;
  const double arg = (lambda * sigma * sigma - t) / (std::sqrt(2.0) * sigma);
  // erfc(arg) * exp(...) computed in a form that does not overflow for large arg
  const double expo = 0.5 * lambda * (lambda * sigma * sigma - 2 * t);
  if (arg > 25) {  // asymptotic erfc(x) ~ exp(-x^2) / (x sqrt(pi))
    return 0.5 * lambda * std::exp(expo - arg * arg) / (arg * std::sqrt(M_PI));
  }
  return 0.5 * lambda * std::exp(expo) * std::erfc(arg);
}

Irf synthetic(const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::vector<double> p = parse_numbers(spec, spec.substr(colon + 1));
  Irf irf;
  irf.source = spec;
  double sigma_s = 0, tau_s = 0;
  if (kind == "gauss") {
    if (p.size() != 1) throw InputError("--irf " + spec + ": expected gauss:FWHM_PS");
    sigma_s = p[0] * 1e-12 * kFwhmToSigma;
  } else {
    if (p.size() != 2) throw InputError("--irf " + spec + ": expected emg:FWHM_PS,TAIL_PS");
    sigma_s = p[0] * 1e-12 * kFwhmToSigma;
    tau_s = p[1] * 1e-12;
  }
  // Sample finely (1/20 of sigma, at most 1 ps); preparation integrates into capture bins.
  const double step = std::min(1e-12, sigma_s / 20);
  const double t0 = -6 * sigma_s, t1 = 6 * sigma_s + 12 * tau_s;
  for (double t = t0; t <= t1; t += step) {
    irf.time_s.push_back(t);
    const double g = std::exp(-0.5 * (t / sigma_s) * (t / sigma_s));
    irf.counts.push_back(tau_s > 0 ? emg_density(t, sigma_s, tau_s) : g);
  }
  return irf;
}

// Robust floor: the median of the samples well before the rise if there are enough of them,
// else the smallest 9-sample moving average (the flattest, lowest stretch of the trace) when
// it is clearly a floor (below 5 % of the peak); otherwise the IRF shows no background.
double estimate_background(const Irf& irf) {
  const std::size_t peak = irf.peak_index();
  const double fwhm = irf.fwhm_samples();
  const std::size_t lead = peak > 3 * fwhm ? static_cast<std::size_t>(peak - 3 * fwhm) : 0;
  if (lead >= 8) {
    std::vector<double> pre(irf.counts.begin(), irf.counts.begin() + lead);
    std::nth_element(pre.begin(), pre.begin() + pre.size() / 2, pre.end());
    return std::max(0.0, pre[pre.size() / 2]);
  }
  const std::size_t w = std::min<std::size_t>(9, irf.counts.size());
  double best = irf.counts[peak], sum = 0;
  for (std::size_t i = 0; i < irf.counts.size(); ++i) {
    sum += irf.counts[i];
    if (i >= w) sum -= irf.counts[i - w];
    if (i + 1 >= w) best = std::min(best, sum / w);
  }
  return best < 0.05 * irf.counts[peak] ? std::max(0.0, best) : 0.0;
}

}  // namespace

bool is_synthetic_irf_spec(const std::string& spec) {
  return spec.rfind("gauss:", 0) == 0 || spec.rfind("emg:", 0) == 0;
}

IrfShape irf_shape(const Irf& irf, double bin_width_s) {
  const double background = estimate_background(irf);
  std::vector<double> above(irf.counts.size());
  for (std::size_t i = 0; i < above.size(); ++i) above[i] = std::max(0.0, irf.counts[i] - background);
  const HalfMaximumCrossings c = half_maximum_crossings(above.data(), above.size());
  // A fractional sample index as a time: between the sample times, or in capture bins.
  const auto time_at = [&](double index) {
    if (!irf.has_times()) return index * bin_width_s;
    const std::size_t i = std::min(static_cast<std::size_t>(index), irf.time_s.size() - 2);
    return irf.time_s[i] + (index - i) * (irf.time_s[i + 1] - irf.time_s[i]);
  };
  const double peak = time_at(static_cast<double>(c.peak));
  return IrfShape{time_at(c.after) - time_at(c.before), peak - time_at(c.before), time_at(c.after) - peak};
}

Irf load_irf(const std::string& spec) { return is_synthetic_irf_spec(spec) ? synthetic(spec) : read_irf(spec); }

PreparedIrf prepare_irf(const Irf& irf, double bin_s, const IrfPrepareSettings& s) {
  if (!(bin_s > 0)) throw InputError("IRF preparation needs a bin width > 0");
  PreparedIrf out;
  out.source = irf.source;
  out.bin_width_s = bin_s;
  const double background = estimate_background(irf);
  const double raw_peak = irf.counts[irf.peak_index()];
  out.background_fraction = raw_peak > 0 ? background / raw_peak : 0;

  std::vector<double> binned;
  int origin = 0;
  if (!irf.has_times()) {
    // Already at the capture's bin width; the peak is the reference point.
    for (double c : irf.counts) binned.push_back(std::max(0.0, c - background));
    origin = static_cast<int>(irf.peak_index());
  } else {
    const std::size_t n = irf.time_s.size();
    const double step = (irf.time_s.back() - irf.time_s.front()) / (n - 1);
    if (step > bin_s * (1 + 1e-9)) {
      std::ostringstream msg;
      msg << irf.source << ": IRF is sampled every " << step * 1e12 << " ps, coarser than the capture's "
          << bin_s * 1e12 << " ps bins (mismatched bin width)";
      throw InputError(msg.str());
    }
    // Each sample's mass spreads uniformly over its cell (midpoints to the neighbours); capture
    // bin j covers [(j - 1/2) bin, (j + 1/2) bin), so bin 0 is centred on t = 0.
    auto edge = [&](std::size_t k) {  // left edge of cell k, k in [0, n]
      if (k == 0) return irf.time_s[0] - 0.5 * (irf.time_s[1] - irf.time_s[0]);
      if (k == n) return irf.time_s[n - 1] + 0.5 * (irf.time_s[n - 1] - irf.time_s[n - 2]);
      return 0.5 * (irf.time_s[k - 1] + irf.time_s[k]);
    };
    const int first = static_cast<int>(std::floor(edge(0) / bin_s + 0.5));
    const int last = static_cast<int>(std::floor(edge(n) / bin_s + 0.5));
    binned.assign(last - first + 1, 0.0);
    origin = -first;
    for (std::size_t k = 0; k < n; ++k) {
      const double a = edge(k), b = edge(k + 1), mass = std::max(0.0, irf.counts[k] - background);
      if (!(b > a) || mass == 0) continue;
      for (int j = static_cast<int>(std::floor(a / bin_s + 0.5)); j <= static_cast<int>(std::floor(b / bin_s + 0.5)); ++j) {
        const double lo = std::max(a, (j - 0.5) * bin_s), hi = std::min(b, (j + 0.5) * bin_s);
        if (hi > lo) binned[j - first] += mass * (hi - lo) / (b - a);
      }
    }
  }
  const double peak = *std::max_element(binned.begin(), binned.end());
  if (!(peak > 0)) throw InputError(irf.source + ": nothing of the IRF is left above its background");
  int begin = 0, end = static_cast<int>(binned.size());
  while (begin < origin && binned[begin] < s.leading_threshold * peak) ++begin;
  while (end - 1 > std::max(begin, origin) && binned[end - 1] < s.tail_threshold * peak) --end;
  out.dropped_leading = begin;
  out.dropped_tail = static_cast<int>(binned.size()) - end;
  out.h.assign(binned.begin() + begin, binned.begin() + end);
  out.origin = origin - begin;
  double sum = 0;
  for (double v : out.h) sum += v;
  for (double& v : out.h) v /= sum;
  out.peak = static_cast<int>(std::max_element(out.h.begin(), out.h.end()) - out.h.begin());
  Irf as_bins;
  as_bins.counts = out.h;
  out.fwhm_bins = as_bins.fwhm_samples();
  out.shape = irf_shape(irf, bin_s);
  return out;
}

}  // namespace nlos
