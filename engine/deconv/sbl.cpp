#include "deconv/sbl.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "deconv/banded_posterior.hpp"
#include "deconv/photon_noise.hpp"
#include "deconv/residual_smoothing.hpp"
#include "deconv/step_atoms.hpp"
#include "deconv/triangular_inverse.hpp"

namespace nlos {

SblUpdate parse_sbl_update(const std::string& n) {
  if (n == "em") return SblUpdate::Em;
  if (n == "mackay") return SblUpdate::MacKay;
  if (n == "mm") return SblUpdate::Mm;
  throw InputError("unknown --sbl-update '" + n + "' (expected em, mackay or mm)");
}

NoiseModel parse_noise_model(const std::string& n) {
  if (n == "fixed") return NoiseModel::Fixed;
  if (n == "poisson") return NoiseModel::Poisson;
  if (n == "learned") return NoiseModel::Learned;
  throw InputError("unknown --sbl-noise '" + n + "' (expected fixed, poisson or learned)");
}

const char* sbl_update_name(SblUpdate u) {
  return u == SblUpdate::Em ? "em" : u == SblUpdate::MacKay ? "mackay" : "mm";
}
const char* noise_model_name(NoiseModel n) {
  return n == NoiseModel::Fixed ? "fixed" : n == NoiseModel::Poisson ? "poisson" : "learned";
}

namespace {

// Storage for the dense path's m x m matrices, kept per thread across iterations and pixels.
// Allocated afresh each iteration, matrices of a few MB (m = 400 columns with decay atoms)
// cost more in page faults than the factorisation itself: measured on a 300-bin window,
// 0.059 s per transient against 0.0129 s with the storage kept (outputs bitwise the same).
class SquareScratch {
 public:
  Eigen::Map<Eigen::MatrixXd> get(int m) {
    const std::size_t need = static_cast<std::size_t>(m) * static_cast<std::size_t>(m);
    if (storage_.size() < need) storage_.resize(need);
    return Eigen::Map<Eigen::MatrixXd>(storage_.data(), m, m);
  }

 private:
  std::vector<double> storage_;
};

// Posterior on an active set: the columns (and rows) `active` of gram, and kt_tau restricted to
// them. Each column of kt_tau_a is one transient's right-hand side; mu gets
// one column per transient. B = I + G^1/2 gram_a G^1/2 / sigma^2 is gathered straight from the
// window's gram, its lower triangle only (all the Cholesky reads): one pass over m^2 / 2
// entries instead of a gathered copy and a scaled one (the gather was 8 % of SBL's time on a
// 453-bin window behind an EMG IRF, README).
bool posterior_scaled(const Eigen::MatrixXd& gram, const std::vector<int>& active, const Eigen::MatrixXd& kt_tau_a,
                      const Eigen::VectorXd& gamma_a, double sigma2, Eigen::MatrixXd& mu, Eigen::VectorXd& sigma_diag) {
  thread_local SquareScratch scratch;
  const int m = static_cast<int>(gamma_a.size());
  const Eigen::VectorXd g = gamma_a.cwiseSqrt();
  Eigen::Map<Eigen::MatrixXd> b = scratch.get(m);
  for (int c = 0; c < m; ++c) {  // column by column: both matrices are column-major
    const double* gram_column = gram.col(active[c]).data();
    for (int a = c; a < m; ++a) b(a, c) = (g[a] * gram_column[active[a]] * g[c]) / sigma2;
    b(c, c) += 1.0;
  }
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(b);  // in place: b's lower triangle becomes L
  if (llt.info() != Eigen::Success) return false;
  // mu = G B^-1 G K^T tau / sigma^2
  mu = g.asDiagonal() * llt.solve(g.asDiagonal() * kt_tau_a / sigma2);
  // diag(B^-1) = column norms^2 of L^-1
  b.triangularView<Eigen::StrictlyUpper>().setZero();
  invert_lower_triangular(b);
  sigma_diag = gamma_a.cwiseProduct(b.colwise().squaredNorm().transpose());
  return mu.allFinite() && sigma_diag.allFinite();
}

// mu^T gram_a mu, gram_a the active columns and rows of gram.
double active_quadratic(const Eigen::MatrixXd& gram, const std::vector<int>& active, const Eigen::VectorXd& mu) {
  double sum = 0;
  for (std::size_t c = 0; c < active.size(); ++c) {
    const double* gram_column = gram.col(active[c]).data();
    double column = 0;
    for (std::size_t a = 0; a < active.size(); ++a) column += gram_column[active[a]] * mu[a];
    sum += column * mu[c];
  }
  return sum;
}

}  // namespace

SblPosterior sbl_posterior(const Eigen::MatrixXd& gram, const Eigen::VectorXd& kt_tau, const Eigen::VectorXd& gamma,
                           double sigma2) {
  SblPosterior p;
  Eigen::MatrixXd mu;
  std::vector<int> every_column(gram.cols());
  for (int i = 0; i < static_cast<int>(every_column.size()); ++i) every_column[i] = i;
  if (!posterior_scaled(gram, every_column, kt_tau, gamma, sigma2, mu, p.sigma_diag))
    throw InputError("SBL posterior is not finite");
  p.mu = mu.col(0);
  return p;
}

namespace {
// Both backends' restorations pass their settings through sbl_settings_for_bin_width, and the
// CPU's deconvolver is also built alone (tests, benchmarks): both check here.
void check_coupling_sides(const SblSettings& s) {
  if (s.coupling_range_later == 0 || s.coupling_range_later < -1)
    throw InputError("SBL coupling: a prior shared with no bin later than it drifts later each iteration; give at least 1 bin later");
  if (s.step_atom_bins > 0 && s.decay_atom_bins > 0)
    throw InputError("SBL's step atoms (--sbl-step-atoms) replace the spikes that the decay atoms (--sbl-decay-atoms) sit beside; give one of them");
  if (!(s.step_atom_bins >= 0) || !std::isfinite(s.step_atom_bins))
    throw InputError("SBL's step atoms need a decay length of 0 bins (spikes) or more");
  if (!(s.certainty_power > 0 && s.certainty_power <= kMaxCertaintyPower))
    throw InputError("SBL's certainty weight needs a power above 0 and at most 16 (--sbl-certainty-power)");
  if (s.certainty_power != 1 && s.coupling_average != CouplingAverage::Certainty)
    throw InputError("--sbl-certainty-power weighs the certainty average: give it with --sbl-coupling-average certainty");
}
}  // namespace

SblSettings sbl_settings_for_bin_width(SblSettings s, double bin_width_s) {
  if (!(bin_width_s > 0) || !std::isfinite(bin_width_s)) throw InputError("SBL settings: the bin width must be positive");
  check_coupling_sides(s);
  const double per_reference_bin = kSblReferenceBinSeconds / bin_width_s;
  if (s.coupling_range_in_16ps_bins) {
    s.coupling_range = std::max(1, static_cast<int>(std::lround(s.coupling_range * per_reference_bin)));
    if (s.coupling_range_later >= 0)
      s.coupling_range_later = std::max(1, static_cast<int>(std::lround(s.coupling_range_later * per_reference_bin)));
  }
  if (s.restoring_beam_in_16ps_bins) s.restoring_beam_bins *= per_reference_bin;
  if (s.step_atom_in_16ps_bins) s.step_atom_bins *= per_reference_bin;
  s.coupling_range_in_16ps_bins = s.restoring_beam_in_16ps_bins = s.step_atom_in_16ps_bins = false;
  return s;
}

bool irf_has_narrow_peak_and_long_tail(const SblSettings& s, const IrfShape& shape) {
  return s.narrow_peak_rise_ps > 0 && shape.rise_s > 0 && shape.rise_s <= s.narrow_peak_rise_ps * 1e-12 &&
         shape.fall_s >= kSblLongTailFallToRise * shape.rise_s;
}

bool narrow_peak_rule_sets_coupling(const SblSettings& s, const IrfShape& shape) {
  return s.coupling_range_in_16ps_bins && s.coupling_range_later < 0 && irf_has_narrow_peak_and_long_tail(s, shape);
}

bool narrow_peak_rule_drops_beam(const SblSettings& s, const IrfShape& shape) {
  return s.restoring_beam_in_16ps_bins && irf_has_narrow_peak_and_long_tail(s, shape);
}

bool narrow_peak_rule_applies(const SblSettings& s, const IrfShape& shape) {
  return narrow_peak_rule_sets_coupling(s, shape) || narrow_peak_rule_drops_beam(s, shape);
}

SblSettings sbl_settings_for_irf(SblSettings s, const IrfShape& shape, double bin_width_s) {
  if (!(s.narrow_peak_rise_ps >= 0) || !std::isfinite(s.narrow_peak_rise_ps))
    throw InputError("SBL's narrow-peak rule needs a rise of 0 ps (off) or more");
  if (narrow_peak_rule_sets_coupling(s, shape)) s.coupling_range = kSblNarrowPeakCouplingRange;
  if (narrow_peak_rule_drops_beam(s, shape)) s.restoring_beam_bins = 0;
  return sbl_settings_for_bin_width(s, bin_width_s);
}

SblSettings sbl_settings_for_starved_windows(SblSettings s) {
  // Half the bins, rounded half up: lround(bins / 2) for bins >= 1, and 0 stays 0 (no
  // coupling is not widened). sbl_update.comp halves a starved window's range by the same rule.
  const auto half = [](int bins) { return (bins + 1) / 2; };
  s.neighbourhood += 1;
  if (s.coupling_range_later >= 0) s.coupling_range_later = half(s.coupling_range_later);
  s.coupling_range = half(s.coupling_range);
  s.starved_photons = 0;
  return s;
}

bool parse_residual_switch(const std::string& text) {
  if (text == "on") return true;
  if (text == "off") return false;
  throw InputError("--sbl-residual expects on or off, got '" + text + "'");
}

SblDeconvolver::SblDeconvolver(const ConvolutionModel& model, const SblSettings& settings)
    : model_(model), s_(settings) {
  check_coupling_sides(s_);
  if (s_.keep_residual) residual_taps_ = residual_smoothing_taps(residual_smoothing_bins(model_.irf_fwhm_bins()));
  beam_taps_ = residual_smoothing_taps(restoring_beam_bins(s_.restoring_beam_bins, model_.irf_fwhm_bins()));
  if (s_.step_atom_bins > 0) {
    step_atom_ = causal_decay_taps(s_.step_atom_bins);
    PreparedIrf irf;
    irf.h = model_.kernel();
    irf.origin = model_.origin();
    irf.fwhm_bins = model_.irf_fwhm_bins();
    step_model_ = std::make_unique<ConvolutionModel>(irf_convolved_with_atom(irf, step_atom_), model_.bins());
  }
  if (s_.decay_atom_bins > 0) {
    decays_ = DecayDictionary(model_.bins(), s_.decay_atom_bins, spike_gram_half_bandwidth());
    if (s_.noise != NoiseModel::Poisson) decay_gram_ = decays_.gram(model_.gram());
  }
}

SblStatus SblDeconvolver::run(const double* tau, double noise_variance, double* y,
                              const SharedProfile& neighbours, double background) const {
  std::vector<double> bin_variance;
  if (s_.noise == NoiseModel::Poisson) {
    bin_variance.resize(model_.bins());
    photon_bin_variance(tau, model_.bins(), variance_half_width(model_.irf_fwhm_bins()), background, noise_variance,
                        s_.bin_variance_floor, bin_variance.data());
  }
  SblStatus st =
      posterior_mean(tau, noise_variance, y, neighbours, bin_variance.empty() ? nullptr : bin_variance.data());
  if (!st.fallback && !(beam_taps_.empty() && residual_taps_.empty()))
    render_restored_window(model_, tau, beam_taps_, residual_taps_, s_.nonnegative, y);
  if (!st.fallback && restoration_ran_away(tau, y, model_.bins(), background)) {
    st.fallback = true;
    st.active_bins = 0;
    std::copy(tau, tau + model_.bins(), y);
  }
  return st;
}

bool restoration_ran_away(const double* tau, const double* restored, int bins, double background) {
  double light = 0, restored_light = 0;
  for (int i = 0; i < bins; ++i) {
    light += tau[i];
    restored_light += std::abs(restored[i]);
  }
  const double counts = std::max(light + background * bins, 0.0);  // what the window recorded
  return restored_light > kRunawayLightRatio * std::max(light, 0.0) + kRunawaySlackSigmas * std::sqrt(counts + 1);
}

void SblDeconvolver::restore_empty(const double* tau, double* y) const {
  const int t = model_.bins();
  if (residual_taps_.empty()) {
    for (int i = 0; i < t; ++i) y[i] = std::max(0.0, tau[i]);  // as every method leaves an empty window
    return;
  }
  std::fill(y, y + t, 0.0);
  render_restored_window(model_, tau, {}, residual_taps_, s_.nonnegative, y);
}

SblStatus SblDeconvolver::posterior_mean(const double* tau_in, double noise_variance, double* y,
                                         const SharedProfile& neighbours, const double* bin_variance) const {
  const int t = fit_model().bins();
  // The model's columns: a spike per bin, or with decay atoms a spike and a decay per bin,
  // interleaved (decay_dictionary.hpp). Everything below works on columns; y is synthesised
  // from them at the end.
  const bool with_decays = !decays_.empty();
  const int n = with_decays ? decays_.columns() : t;
  const int stride = with_decays ? 2 : 1;  // from a column to the same kind of column at the next bin
  SblStatus st;
  std::fill(y, y + t, 0.0);
  // Work in units of the window's largest count so that thresholds mean the same at 10 and
  // at 1e5 counts.
  double scale = 0;
  for (int i = 0; i < t; ++i) scale = std::max(scale, std::abs(tau_in[i]));
  if (!(scale > 0) || !std::isfinite(scale)) {
    st.converged = true;
    st.sigma2 = noise_variance;
    return st;
  }
  Eigen::VectorXd tau(t);
  for (int i = 0; i < t; ++i) tau[i] = tau_in[i] / scale;
  // Column 0: this pixel's K^T tau; then one column per neighbour sharing its profile, in
  // the same units.
  const int shared = static_cast<int>(neighbours.transients.size());
  Eigen::MatrixXd kt_all(n, 1 + shared);
  Eigen::VectorXd weight = Eigen::VectorXd::Ones(1 + shared);
  // Per-bin variances enter as weights w = sigma^2 / variance on the data: K^T W K in place of
  // K^T K and K^T W tau in place of K^T tau, sigma^2 staying the scale (w = 1: one variance).
  // The neighbours sharing the profile are weighed by this pixel's counts: they see the same
  // surfaces, and one K^T W K keeps one factorisation for all of them.
  Eigen::VectorXd bin_weight;
  Eigen::MatrixXd weighted_gram;
  if (bin_variance) {
    bin_weight.resize(t);
    for (int i = 0; i < t; ++i) bin_weight[i] = noise_variance / bin_variance[i];
    weighted_gram = fit_model().weighted_gram(bin_weight.data());
    if (with_decays) weighted_gram = decays_.gram(weighted_gram);
  }
  const Eigen::MatrixXd& gram = bin_variance ? weighted_gram : with_decays ? decay_gram_ : fit_model().gram();
  std::vector<double> kt_bins(with_decays ? t : 0);
  auto adjoint = [&](Eigen::VectorXd v, double* out) {
    if (bin_variance) v.array() *= bin_weight.array();
    if (!with_decays) return fit_model().adjoint(v.data(), out);
    fit_model().adjoint(v.data(), kt_bins.data());
    decays_.adjoint(kt_bins.data(), out);
  };
  adjoint(tau, kt_all.col(0).data());
  for (int l = 0; l < shared; ++l) {
    Eigen::VectorXd other(t);
    for (int i = 0; i < t; ++i) other[i] = neighbours.transients[l][i] / scale;
    adjoint(other, kt_all.col(1 + l).data());
    weight[1 + l] = neighbours.weights[l];
  }
  weight /= weight.sum();
  const Eigen::VectorXd kt_shared = kt_all * weight;
  const double tau_norm2 = tau.squaredNorm();
  // The model-error floor (SblSettings::model_error), in the units of tau: its largest count is 1.
  const double floor = s_.noise_floor();
  double sigma2 = std::max(noise_variance / (scale * scale), floor);

  // Start from the matched filter: bins that correlate positively with the IRF (on the
  // profile's weighted mean), with the weighted mean squared least-squares amplitude of a lone
  // return there as their prior variance.
  const Eigen::VectorXd diag = gram.diagonal();
  std::vector<int> active;
  std::vector<double> gamma_all(n, 0.0);
  for (int i = 0; i < n; ++i)
    if (kt_shared[i] > 0 && diag[i] > 0) {
      gamma_all[i] = kt_all.row(i).array().square().matrix().dot(weight) / (diag[i] * diag[i]);
      active.push_back(i);
    }
  if (active.empty()) {
    st.converged = true;
    st.sigma2 = sigma2 * scale * scale;
    return st;
  }

  // The gram's half-bandwidth: K^T K's, or the interleaved dictionary's.
  const int band = with_decays ? decays_.half_bandwidth() : spike_gram_half_bandwidth();
  Eigen::MatrixXd mu_all;  // posterior means, one column per transient
  Eigen::VectorXd mu, sdiag;
  std::vector<int> mu_bins;  // the columns mu refers to (the active set it was computed on)
  std::vector<double> mu_full(n, 0.0), mu_prev(n, 0.0);
  // The coupled prior's (prior_coupling.hpp), reused each iteration; `certainty` each bin's
  // 1 - Sigma_ii / gamma_i, read by CouplingAverage::Certainty.
  std::vector<double> fresh(n), coupling_work(n), certainty(n);
  for (st.iterations = 1; st.iterations <= s_.max_iterations; ++st.iterations) {
    const int m = static_cast<int>(active.size());
    Eigen::MatrixXd kt_a(m, 1 + shared);
    Eigen::VectorXd gamma_a(m);
    for (int a = 0; a < m; ++a) {
      kt_a.row(a) = kt_all.row(active[a]);
      gamma_a[a] = gamma_all[active[a]];
    }
    // Banded work while the active set is sparse next to the IRF's band (m q^2 instead of m^3).
    const int q = active_bandwidth(active, band);
    const bool banded = 2 * (q + 1) <= m;
    const bool ok = banded ? banded_posterior(gram, band, active, q, kt_a, gamma_a, sigma2, mu_all, sdiag)
                           : posterior_scaled(gram, active, kt_a, gamma_a, sigma2, mu_all, sdiag);
    if (!ok) {
      st.fallback = true;
      break;
    }
    mu = mu_all.col(0);
    // The evidence of every transient sharing the profile: their weighted mean of mu^2.
    const Eigen::VectorXd mu2 = mu_all.array().square().matrix() * weight;
    mu_bins = active;
    std::fill(mu_full.begin(), mu_full.end(), 0.0);
    for (int a = 0; a < m; ++a) mu_full[active[a]] = mu[a];
    double mu_max = 0, mu_change = 0;
    for (int i = 0; i < n; ++i) {
      mu_max = std::max(mu_max, std::abs(mu_full[i]));
      mu_change = std::max(mu_change, std::abs(mu_full[i] - mu_prev[i]));
    }
    mu_prev.swap(mu_full);
    // Converged when the restored transient stops changing (gamma at the edge of the active
    // set can keep flickering in and out without moving mu). With decay atoms the test is on
    // the coefficients; on their synthesis instead the E behind gauss:500 took 58 iterations
    // instead of 66 in the same time (nearly every iteration is dense: the coupled prior keeps
    // whole runs of spikes and decays active, about 260 of the E's 680 columns, README).
    if (st.iterations > 1 && mu_max > 0 && mu_change / mu_max < s_.tolerance) {
      st.converged = true;
      break;
    }
    // gamma update
    double gmax = 0, dmax = 0, sum_g = 0;
    Eigen::VectorXd next(m);
    const bool by_certainty = s_.coupling > 0 && s_.coupling_average == CouplingAverage::Certainty;
    if (by_certainty) std::fill(certainty.begin(), certainty.end(), 0.0);
    for (int a = 0; a < m; ++a) {
      const double g_old = gamma_a[a];
      const double well_determined = std::clamp(1.0 - sdiag[a] / g_old, 1e-12, 1.0);
      sum_g += well_determined;
      const double mackay = mu2[a] / well_determined;
      double g_new = 0;
      switch (s_.update) {
        case SblUpdate::Em: g_new = mu2[a] + sdiag[a]; break;
        case SblUpdate::MacKay: g_new = mackay; break;
        case SblUpdate::Mm: g_new = std::sqrt(g_old * mackay); break;
      }
      next[a] = g_new;
      if (by_certainty) certainty[active[a]] = well_determined;
      gmax = std::max(gmax, g_new);
      dmax = std::max(dmax, std::abs(g_new - g_old));
    }
    if (s_.noise == NoiseModel::Learned) {
      // |tau - K mu|^2 = |tau|^2 - 2 mu^T K^T tau + mu^T K^T K mu
      const double quad = banded ? banded_quadratic(gram, band, active, mu) : active_quadratic(gram, active, mu);
      const double resid = std::max(0.0, tau_norm2 - 2 * mu.dot(kt_a.col(0)) + quad);
      sigma2 = std::max(resid / std::max(1.0, t - sum_g), floor);
    }
    // prune and store
    std::vector<int> kept;
    const double beta = s_.coupling;
    if (beta > 0) {
      // A bin shares prior variance with the coupling_range bins earlier than it and the
      // coupling_later() bins later (prior_coupling.hpp); with decay atoms a spike shares
      // with the spikes beside it, a decay with the decays.
      std::fill(fresh.begin(), fresh.end(), 0.0);
      for (int a = 0; a < m; ++a) fresh[active[a]] = next[a];
      couple_prior(fresh.data(), n, CouplingShape{beta, s_.coupling_range, s_.coupling_later(), stride},
                   s_.coupling_average, coupling_work.data(), gamma_all.data(), certainty.data(), s_.certainty_power);
      gmax = *std::max_element(gamma_all.begin(), gamma_all.end());
      for (int i = 0; i < n; ++i) {
        if (gamma_all[i] >= s_.prune_threshold * gmax && gamma_all[i] > 0) kept.push_back(i);
        else gamma_all[i] = 0;
      }
    } else
    for (int a = 0; a < m; ++a) {
      if (next[a] >= s_.prune_threshold * gmax && next[a] > 0) {
        gamma_all[active[a]] = next[a];
        kept.push_back(active[a]);
      } else {
        gamma_all[active[a]] = 0;
      }
    }
    (void)dmax;
    if (kept.empty()) {  // nothing explains the data better than noise
      active.clear();
      mu_bins.clear();
      st.converged = true;
      break;
    }
    active.swap(kept);
  }
  st.iterations = std::min(st.iterations, s_.max_iterations);
  st.sigma2 = sigma2 * scale * scale;
  if (st.fallback) {
    for (int i = 0; i < t; ++i) y[i] = tau_in[i];
    st.active_bins = 0;
    return st;
  }
  st.active_bins = static_cast<int>(active.size());
  // The window is synthesised from the atoms' coefficients and clipped after, whatever the
  // atoms: a point return behind a narrow IRF is a step minus a later one (a negative
  // coefficient just after a positive one), and clipping the coefficients first would leave
  // the whole step, 1.3 times the point's light (test_deconv:
  // Sbl.StaysFiniteAndPlacesReturnsAcrossNineDecadesOfCounts). For spikes the two are the same.
  if (with_decays) {
    decays_.synthesise(mu_bins, mu, scale, y);
  } else {
    for (std::size_t a = 0; a < mu_bins.size(); ++a) y[mu_bins[a]] = mu[a] * scale;
    if (!step_atom_.empty()) synthesise_steps(step_atom_, y, t);
  }
  if (s_.nonnegative)
    for (int i = 0; i < t; ++i) y[i] = std::max(0.0, y[i]);
  return st;
}

}  // namespace nlos
