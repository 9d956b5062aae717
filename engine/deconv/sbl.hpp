// Sparse Bayesian learning deconvolution of one transient (algorithms.md §5; the method of
// ../shared/paper): tau = K y + n, prior y ~ N(0, diag gamma), noise variance sigma^2 (one
// per window, or per bin as sigma^2 / w_t: K^T K and K^T tau below become K^T W K and K^T W tau).
// Posterior Sigma = (Gamma^-1 + K^T K / sigma^2)^-1, mu = Sigma K^T tau / sigma^2; output mu,
// plus by default what mu leaves unexplained, smoothed (SblSettings::keep_residual), with mu
// itself rendered at about a bin's resolution (SblSettings::restoring_beam_bins).
//
// Computed in the scaled form B = I + G K^T K G / sigma^2 with G = Gamma^(1/2): B >= I, so its
// Cholesky cannot fail from the small-gamma side and 1/gamma never appears;
// Sigma = G B^-1 G and Sigma_ii = gamma_i (B^-1)_ii. Bins whose gamma falls below a relative
// threshold leave the active set, so the Cholesky is m x m with m the active bins (tens, once
// the model has found the returns), and banded (banded_posterior.hpp) where the active set is
// sparse next to the IRF's band. Every threshold is relative: counts range over 0..1e5.
// With a SharedProfile the prior is learned from several transients at once (the pixel's
// grid neighbours): one gamma, one factorisation, a posterior mean per transient, and gamma
// updated from their weighted mean of mu^2 (multiple-measurement-vector SBL).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "deconv/convolution_model.hpp"
#include "deconv/decay_dictionary.hpp"
#include "deconv/prior_coupling.hpp"

namespace nlos {

enum class SblUpdate {
  Em,      // the paper's: gamma = mu^2 + Sigma_ii (slow, never prunes exactly)
  MacKay,  // gamma = mu^2 / (1 - Sigma_ii / gamma)
  Mm,      // majorise-minimise: gamma = sqrt(gamma_old * gamma_MacKay), never lowers the evidence
};

enum class NoiseModel {
  Fixed,    // one sigma^2 for the window, given by the caller from the counts (photon_noise_variance)
  Poisson,  // a sigma^2 per bin from the counts around it (photon_bin_variance): weighted least squares
  Learned,  // one sigma^2 <- |tau - K mu|^2 / (T - sum(1 - Sigma_ii/gamma_i)), floored
};

SblUpdate parse_sbl_update(const std::string& name);
NoiseModel parse_noise_model(const std::string& name);
const char* sbl_update_name(SblUpdate u);
const char* noise_model_name(NoiseModel n);
// "on" / "off" of --sbl-residual (SblSettings::keep_residual).
bool parse_residual_switch(const std::string& text);

struct SblSettings {
  SblUpdate update = SblUpdate::Mm;
  // Poisson weighs every bin by its own counts, so the photons of a faint far object beside a
  // bright near one are not taken for the near one's noise (README: the near and far letters).
  NoiseModel noise = NoiseModel::Poisson;
  // NoiseModel::Poisson's floor on a bin's variance, as a fraction of the window's one
  // variance (photon_bin_variance, which also floors it at one photon in the bins averaged).
  // Chosen on objects at several depths (README): 0.3 left them below RL-LCT, 0.03 lifts them
  // by about 0.02 SSIM; without the one-photon floor 0.03 collapsed the photon-starved letters.
  double bin_variance_floor = 0.03;
  int max_iterations = 100;
  double tolerance = 1e-3;          // stop when max |d mu| / max |mu| < tolerance
  // Prior variances are averaged with their two neighbours' (weight `coupling` each), a
  // pattern-coupled prior for returns that span runs of bins; 0 gives independent bins, the
  // paper's model. The default was chosen on simulated letters (see README).
  double coupling = 8.0;
  // How many bins earlier than a bin share its prior variance (each with weight `coupling`),
  // and as many later unless coupling_range_later says otherwise.
  // Over +-1 the sparse prior still gathers a long, weak run (a far or tilted surface) into a
  // few spikes a few IRF widths apart, at the same bins in neighbouring pixels, and LCT
  // focuses those into a bright spot where there is no object (README: the third hold-out's
  // 3 and 8). The default was chosen there and checked on every scene set (README).
  int coupling_range = 2;
  // Behind an IRF with a narrow peak and a long tail (IrfShape: rising from half maximum to
  // its peak in at most narrow_peak_rise_ps, and falling from it at least
  // kSblLongTailFallToRise times as slowly, as a SPAD's exponentially modified Gaussian with a
  // narrow core does), coupling_range is kSblNarrowPeakCouplingRange bins of 16 ps instead,
  // wherever the user gave no range (coupling_range_in_16ps_bins). Such an IRF is as wide at
  // half maximum as a broad Gaussian, but its rise places a return's onset to about its
  // core's width; coupled over +-2 bins, SBL's returns were then wider than RL's on most such
  // scenes, over +-1 narrower (README: the nineteenth hold-out set). 150 ps was made the
  // default after the twentieth set, written for the rule, was run blind with it and without
  // (README: item 16 of Transient restoration). The broad IRFs and the measured one (rising
  // in 13 ps and falling in 24) keep +-2, where it was chosen; behind the measured IRF +-1
  // changed no verdict of 59 draws either. Behind such an IRF the rule also leaves out the
  // restoring beam (restoring_beam_bins = 0) wherever the user gave none: the beam was
  // chosen behind the measured IRF, 2.3 bins wide, where which bin takes a return is the
  // restoration's largest error; behind a narrow peak coupled over +-1 it only widened the
  // returns, by 0.5-1.7 bins, and left the pictures within 0.0025 SSIM but for the four
  // points (+0.007), while behind broad IRFs leaving it out won no verdict (README: item 16
  // of Transient restoration). 0 turns the rule off.
  double narrow_peak_rise_ps = 150;
  // Bins later than a bin that share its prior variance, where they differ from the bins
  // earlier (coupling_range); -1 keeps them equal. Fewer bins later than earlier (2 earlier,
  // 1 later) let a return's prior reach further into the time after it than before it: the
  // light of an extended or tilted surface keeps arriving after its nearest point's, never
  // before, and a prior reaching as far ahead as behind gathers that tail into lumps of its
  // own, the tallest often well after the onset (README: item 11 of Transient restoration).
  // At least 1: a prior that reaches one way only drifts further each iteration. Even 2,1
  // settles slowly (most pixels of a broad-IRF scene at the iteration cap), so it is an
  // option, not the default.
  int coupling_range_later = -1;
  int coupling_later() const { return coupling_range_later >= 0 ? coupling_range_later : coupling_range; }
  // What the coupled bins average (prior_coupling.hpp): their prior variances, or their
  // precisions (a harmonic mean of the variances, the pattern-coupled prior's EM update), or
  // each bin the two weighted by how well the posterior determines it (certainty).
  CouplingAverage coupling_average = CouplingAverage::Variances;
  // With CouplingAverage::Certainty, each bin's weight on the harmonic mean is its certainty
  // over the window's largest raised to this power: above 1 only the best-determined bins
  // (a bright onset) keep the harmonic mean, and a weak dense run (a far filled object, a
  // retroreflective filled area) takes the arithmetic one that keeps its light; 1 is item 13's
  // weight. Measured on every draw in docs/restoration_evaluation.md.
  double certainty_power = 1;
  // Each pixel's prior variances are learned together with the transients of the scan points
  // within this many grid steps, |dx| + |dy| <= r (restore_cube passes them as a
  // SharedProfile): one sparsity profile for the neighbourhood (at r = 1 the pixel and its 4
  // neighbours), each pixel keeping its own posterior mean. A
  // surface seen from neighbouring wall points returns at nearly the same times, so their
  // photons vote together on where the returns are; 0 learns every pixel alone, the paper's
  // model. The default was chosen on simulated letters (see README).
  int neighbourhood = 1;
  // Photon-starved windows (--sbl-starved-photons N): where a pixel and its `neighbourhood`
  // profile neighbours together hold fewer than N signal photons in a window (counts above
  // their backgrounds), that window's prior is learned over one grid step more and coupled
  // over half the range (sbl_settings_for_starved_windows). Few photons need more scan points
  // voting on where the returns are; the wider neighbourhood then spreads the shared support
  // over its points' arrival times, which the shorter coupling gives back, so the transients
  // keep their width. 200 was measured on the photon-starved scenes of the evaluation and
  // made the default after every scene set was run again with it (README item 15); 0
  // restores every window alike.
  double starved_photons = 200;
  // The shared profile aligned in time (--sbl-align-neighbours BINS, an option; on the device too):
  // each profile neighbour's window is shifted, by at most this many of the capture's bins,
  // so that its onset falls on the pixel's before its evidence is pooled
  // (profile_alignment.hpp). 0 pools the windows as they are (the default).
  int align_neighbours_bins = 0;
  // The restored window is the posterior mean plus what it leaves unexplained, smoothed at
  // the IRF's width (residual_smoothing.hpp): the low, dense returns of extended surfaces that
  // the sparse prior prunes. false outputs the posterior mean alone (with restoring_beam_bins
  // = 0 as well: the paper's output).
  bool keep_residual = true;
  // The posterior mean is convolved with a Gaussian of this many bins, at most the IRF's own
  // standard deviation, before the residual is added (residual_smoothing.hpp: the restoring
  // beam); 0 outputs it as it is. 1 bin was chosen on the measured-IRF scenes of the
  // evaluation (README): 0.7 bins scored lower there, 1.5 alike with wider transients, and
  // behind broad IRFs it moves the images by at most 0.007 SSIM.
  double restoring_beam_bins = 1.0;
  // Bins whose gamma falls below threshold * max gamma leave the active set. Keeping the bins
  // whose prior standard deviation is under 1 % of the strongest bin's (1e-6) changed the
  // restored E behind gauss:500 by 0.13 % (relative L2) and no evaluated scene's SSIM by more
  // than 0.0003, for 15 % more bins in every Cholesky and 1.2-1.5x the time
  // (nlos_bench_deconvolution prints both).
  double prune_threshold = 1e-4;
  // sigma >= model_error x the window's largest count under every noise model: a model
  // error of 5 % of the strongest bin (--sbl-model-error). Neither the
  // measured IRF nor the convolution model is exact to better than that at high counts, and
  // the floor bounds the conditioning of B = I + G K^T K G / sigma^2: float32 on the device
  // lost the posterior behind a 500 ps IRF once sigma^2 fell below about 1e-3 of the largest
  // count squared (a peak bin of ~1000 counts), falling back or stopping at the iteration cap
  // where the CPU converged (test_gpu_deconv: SblMatchesTheCpuAcrossNineDecadesOfCounts).
  // At the photon levels of the evaluated scenes and of the Stanford captures (tens of counts
  // a bin) it binds nowhere or almost nowhere (README, item 4 of Transient restoration).
  double model_error = 0.05;
  double noise_floor() const { return model_error * model_error; }  // sigma^2's, in (largest count)^2
  bool nonnegative = true;          // clip mu >= 0 after the last iteration
  // Decay atoms beside the spikes (decay_dictionary.hpp): each bin may also start a causal
  // exponential of this e-folding length in bins, the step-and-decay return of an extended
  // surface; 0 keeps spikes alone, the paper's dictionary. CPU only (the device's SBL has
  // spikes alone; a GPU run with it restores on the CPU and says so). Measured on the tilted
  // surfaces and the other scene sets (README: item 9 of Transient restoration). They sit
  // beside spikes, so they need step_atom_bins = 0 (--sbl-decay-atoms sets it unless
  // --sbl-step-atoms is given too, which is refused).
  double decay_atom_bins = 0;
  // Step atoms in place of the spikes (step_atoms.hpp): every atom is a causal exponential of
  // this e-folding length in bins, so SBL fits with the IRF convolved with it and synthesises
  // the restored window from such steps; 0 keeps spikes, the paper's. On the device as on the
  // CPU, at about the spikes' cost. Not combined with decay_atom_bins. The default, 32 ps (2
  // bins of 16 ps, rescaled with the bin width as the coupling range is), was chosen on every
  // scene set against spikes and 64 ps (README: item 14 of Transient restoration): behind a
  // broad IRF a return's decay is below the resolution, so the prior decides where its light
  // sits, and steps put it at the onset, where a surface's first light arrives; spikes put it
  // at the centre of the blur, late. 32 ps keeps most of 64 ps's gain in timing and pictures
  // at little of its cost in width.
  double step_atom_bins = 2.0;
  // coupling_range, restoring_beam_bins and step_atom_bins count bins, and their defaults were
  // chosen on captures of 16 ps bins (every evaluated scene set). While these are set, the
  // value counts bins of 16 ps and the restoration rescales it to the capture's bin width
  // (sbl_settings_for_bin_width: +-32 ps of coupling, a 16 ps beam, 32 ps steps); a value the
  // user gives in bins (--sbl-coupling-range, --sbl-beam, --sbl-step-atoms 4) clears them and
  // counts the capture's own bins (--sbl-step-atoms 64ps keeps it set). Kept in
  // bins, an 8 ps capture coupled over +-16 ps and lost to LCT behind the measured IRF, and
  // 196 of a 1024-pixel scan stopped at the iteration cap (README: the eighth hold-out set).
  bool coupling_range_in_16ps_bins = true;
  bool restoring_beam_in_16ps_bins = true;
  bool step_atom_in_16ps_bins = true;  // cleared by a length the user gives in the capture's bins
};

// The bin width coupling_range, restoring_beam_bins and step_atom_bins were chosen at (see SblSettings).
inline constexpr double kSblReferenceBinSeconds = 16e-12;
// SblSettings::certainty_power's largest: at 16 a bin at half the largest certainty already
// weighs 1.5e-5, the arithmetic mean all but everywhere.
inline constexpr double kMaxCertaintyPower = 16;
// SblSettings::narrow_peak_rise_ps's test of a long tail, and the range it couples over (in
// bins of 16 ps). Every narrow-peak EMG of the sets before the twentieth falls 2.6-6.5 times
// as slowly as it rises, every other IRF there (broad EMGs and Gaussians, the measured IRF)
// at most 1.9 times.
inline constexpr double kSblLongTailFallToRise = 2.25;
inline constexpr int kSblNarrowPeakCouplingRange = 1;

// Whether SblSettings::narrow_peak_rise_ps's test holds for an IRF of this shape; whether the
// rule then sets the coupling range and leaves out the restoring beam (each only where the
// user gave none); and whether it does either.
bool irf_has_narrow_peak_and_long_tail(const SblSettings& s, const IrfShape& shape);
bool narrow_peak_rule_sets_coupling(const SblSettings& s, const IrfShape& shape);
bool narrow_peak_rule_drops_beam(const SblSettings& s, const IrfShape& shape);
bool narrow_peak_rule_applies(const SblSettings& s, const IrfShape& shape);

// What both backends restore with behind an IRF of this shape: the narrow-peak rule applied
// (to the coupling range and the restoring beam, each where it is still the default, counted
// in 16 ps bins), then sbl_settings_for_bin_width.
SblSettings sbl_settings_for_irf(SblSettings s, const IrfShape& shape, double bin_width_s);

// `s` with coupling_range, restoring_beam_bins and step_atom_bins in bins of `bin_width_s` wherever they were
// given in 16 ps bins (the coupling range rounded, at least 1 bin); the flags are cleared, so
// applying it twice changes nothing. At 16 ps it returns `s` unchanged but for the flags.
SblSettings sbl_settings_for_bin_width(SblSettings s, double bin_width_s);

// The settings restore_cube gives a photon-starved window (SblSettings::starved_photons), from
// the settings already in the capture's bins: the neighbourhood one grid step wider, the
// coupling range halved on both sides (rounded, at least 1 bin).
SblSettings sbl_settings_for_starved_windows(SblSettings s);

struct SblStatus {
  int iterations = 0;
  bool converged = false;
  int active_bins = 0;      // active columns: bins, or with decay atoms spikes and decays
  double sigma2 = 0;       // final noise variance, in counts^2
  // The window was left as its input (clipped at zero by restore_cube): its posterior failed
  // (non-finite), or its restoration ran away (restoration_ran_away).
  bool fallback = false;
};

// A restoration holds the light of its window: the IRF has unit sum, so the restored window
// sums to about what the window counts above background (measured 0.9-1.5 times on the pixels
// of simulated letters and tilted surfaces, the residual added back). Where the shared profile
// gives a bin a large prior variance that the pixel's own data cannot pin down, the posterior
// mean can instead swing between large positive and negative amplitudes that the IRF's blur
// almost cancels (seen behind emg:50,150 on a pixel beside a letter's edge: +-1400 counts in a
// window of 240), and clipping at zero keeps the positive half, twelve times the window's
// light. Such a window is a fallback: restore_cube leaves it as its input. The test: the
// restored window's absolute sum above kRunawayLightRatio times its light above background
// (tau's sum) plus kRunawaySlackSigmas Poisson deviations of the counts it recorded (tau's sum
// plus `background` per bin): a photon-starved window of a dozen counts, nearly all background,
// may be restored with a few counts its neighbours' profile places, and is not caught.
// sbl_finish.comp applies the same test.
constexpr double kRunawayLightRatio = 2.0;
constexpr double kRunawaySlackSigmas = 5.0;
bool restoration_ran_away(const double* tau, const double* restored, int bins, double background);

// The posterior for fixed gamma and sigma^2 over all T bins, in the scaled form. Exposed for
// tests against the textbook formula.
struct SblPosterior {
  Eigen::VectorXd mu;
  Eigen::VectorXd sigma_diag;
};
SblPosterior sbl_posterior(const Eigen::MatrixXd& gram, const Eigen::VectorXd& kt_tau,
                           const Eigen::VectorXd& gamma, double sigma2);

// Transients that share one pixel's sparsity profile: its neighbours on the scan grid, each
// over the same window with its background removed, with a weight (the pixel's own is 1).
// SBL then learns one gamma from all of them (multiple-measurement-vector SBL) and returns
// the pixel's own posterior mean.
struct SharedProfile {
  std::vector<const double*> transients;
  std::vector<double> weights;
  bool empty() const { return transients.empty(); }
};

class SblDeconvolver {
 public:
  SblDeconvolver(const ConvolutionModel& model, const SblSettings& settings);

  // tau: background-subtracted window; noise_variance: the window's sigma^2
  // (photon_noise_variance; for NoiseModel::Poisson the scale of the per-bin variances, and the
  // starting value for Learned); background: the counts per bin taken off tau (Poisson's
  // per-bin variance counts them). Writes the restored window into y.
  SblStatus run(const double* tau, double noise_variance, double* y, const SharedProfile& neighbours = {},
                double background = 0) const;

  // The restoration of a window without a detectable echo (restore_cube's empty test): its
  // posterior mean is zero, so with the residual kept it is the smoothed tau (clipped at zero
  // when the output is non-negative), else tau clipped at zero, as every method leaves one.
  void restore_empty(const double* tau, double* y) const;

 private:
  // run() before the rendering (beam and residual): y = the (clipped) posterior mean, or tau
  // on a fallback.
  // bin_variance: a variance per bin (NoiseModel::Poisson), or null for noise_variance on all.
  SblStatus posterior_mean(const double* tau, double noise_variance, double* y, const SharedProfile& neighbours,
                           const double* bin_variance) const;
  // K^T K's half-bandwidth: the IRF's length - 1, at most the window's T - 1.
  int spike_gram_half_bandwidth() const {
    return std::min(static_cast<int>(fit_model().kernel().size()) - 1, fit_model().bins() - 1);
  }
  // The model SBL fits with: the IRF's, or with step atoms the IRF convolved with the atom.
  const ConvolutionModel& fit_model() const { return step_model_ ? *step_model_ : model_; }

  const ConvolutionModel& model_;
  SblSettings s_;
  std::vector<double> residual_taps_;  // the residual's Gaussian (empty unless keep_residual)
  std::vector<double> beam_taps_;      // the restoring beam (empty when its width is 0)
  DecayDictionary decays_;             // empty unless decay_atom_bins > 0
  Eigen::MatrixXd decay_gram_;         // its gram from K^T K, for the noise models without per-bin weights
  std::vector<double> step_atom_;      // empty unless step_atom_bins > 0
  std::unique_ptr<ConvolutionModel> step_model_;  // K A: the IRF convolved with step_atom_
};

}  // namespace nlos
