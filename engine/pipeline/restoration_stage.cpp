#include "pipeline/restoration_stage.hpp"

#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/errors.hpp"
#include "deconv/residual_smoothing.hpp"
#include "deconv/restoration_fit.hpp"  // kFitMinCounts, for the report

namespace nlos {
namespace fs = std::filesystem;

std::string default_irf_path() {
  const char* kName = "spad_jitter_4ps_system.mat";
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("NLOS_ASSETS")) candidates.push_back(fs::path(env) / kName);
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    exe[n] = '\0';
    const fs::path bin = fs::path(exe).parent_path();  // build/bin
    candidates.push_back(bin / ".." / ".." / "assets" / kName);
    candidates.push_back(bin / ".." / "share" / "nlos" / kName);
  }
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::exists(c, ec)) return fs::canonical(c, ec).string();
  }
  throw InputError("no --irf given and the bundled measured IRF (assets/spad_jitter_4ps_system.mat) was not found; pass --irf FILE|gauss:FWHM_PS|emg:FWHM_PS,TAIL_PS");
}

namespace {

// A 500 ps IRF at 16 ps bins spans about 30 bins at half maximum. Far wider in bins, SBL's time
// grows with the IRF's length while the picture does not gain: an 8 ps capture behind 500 ps,
// binned to 16 ps, gave SBL-LCT the same SSIM in a sixth of the time (README: choosing a
// restoration). The bin width at which the IRF would still span that many bins, or the
// capture's own when it already does not span twice as many.
constexpr double kEnoughIrfFwhmBins = 30;
double suggested_bin_width_s(const PreparedIrf& irf, double bin_width_s) {
  double factor = 1;
  while (irf.fwhm_bins / (2 * factor) >= kEnoughIrfFwhmBins) factor *= 2;
  return bin_width_s * factor;
}

}  // namespace

PreparedIrf prepare_deconvolution_irf(const TransientCube& cube, const DeconvolutionOptions& o, const MessageFn& progress) {
  const std::string spec = o.irf.empty() ? default_irf_path() : o.irf;
  PreparedIrf irf = prepare_irf(load_irf(spec), cube.bin_width_s);
  if (irf.length() >= cube.nt)
    throw InputError("the IRF (" + std::to_string(irf.length()) + " bins) is as long as the whole capture");
  if (progress) {
    std::ostringstream msg;
    msg.precision(3);
    msg << deconv_method_name(o.settings.method) << ": IRF " << spec << " -> " << irf.length() << " bins of "
        << cube.bin_width_s * 1e12 << " ps, FWHM " << irf.fwhm_bins << " bins";
    progress(msg.str());
    if (o.settings.method == DeconvMethod::Sbl && narrow_peak_rule_applies(o.settings.sbl, irf.shape)) {
      std::ostringstream rule;
      rule.precision(3);
      rule << "sbl: the IRF rises in " << irf.shape.rise_s * 1e12 << " ps and falls in " << irf.shape.fall_s * 1e12
           << " (a narrow peak with a long tail):";
      const bool sets_coupling = narrow_peak_rule_sets_coupling(o.settings.sbl, irf.shape);
      if (sets_coupling)
        rule << " prior coupled over +-" << kSblNarrowPeakCouplingRange * kSblReferenceBinSeconds * 1e12 << " ps (not +-"
             << o.settings.sbl.coupling_range * kSblReferenceBinSeconds * 1e12 << ")";
      if (narrow_peak_rule_drops_beam(o.settings.sbl, irf.shape))
        rule << (sets_coupling ? "," : "") << " no restoring beam (not "
             << o.settings.sbl.restoring_beam_bins * kSblReferenceBinSeconds * 1e12 << " ps)";
      rule << "; --sbl-narrow-peak-rise 0 turns this off";
      progress(rule.str());
    }
    const double coarser_s = o.settings.method == DeconvMethod::Sbl ? suggested_bin_width_s(irf, cube.bin_width_s) : cube.bin_width_s;
    if (coarser_s > cube.bin_width_s) {
      std::ostringstream hint;
      hint.precision(3);
      hint << "sbl: hint: the IRF spans " << irf.fwhm_bins << " bins at half maximum; at " << coarser_s * 1e12
           << " ps bins (--binning) SBL would take far less time for about the same picture (README: choosing a restoration)";
      progress(hint.str());
    }
  }
  return irf;
}

RestorationRequest make_restoration_request(int first_valid_bin, const PreparedIrf& irf, const DeconvolutionOptions& o,
                                            const MessageFn& progress) {
  RestorationRequest r;
  r.first_valid_bin = first_valid_bin;
  r.irf = &irf;
  r.settings = &o.settings;
  if (progress) {
    const std::string name = deconv_method_name(o.settings.method);
    // Volume EM restores every pixel at once and counts its iterations instead.
    const std::string unit = o.settings.method == DeconvMethod::VolumeEm ? " iterations" : " pixels";
    r.progress = [progress, name, unit](std::size_t done, std::size_t total) {
      progress(name + ": " + std::to_string(done) + "/" + std::to_string(total) + unit);
    };
  }
  return r;
}

RestorationOutcome run_restoration(const TransientCube& cube, int first_valid_bin, const DeconvolutionOptions& o,
                                   const MessageFn& progress, ReconstructionBackend& backend, StageTimes* times) {
  RestorationOutcome out;
  out.irf = prepare_deconvolution_irf(cube, o, progress);
  out.result = backend.restore(cube, make_restoration_request(first_valid_bin, out.irf, o, progress), times);
  return out;
}

Json restoration_report(const RestorationOutcome& outcome, const DeconvolutionOptions& o) {
  const RestorationResult& r = outcome.result;
  const PreparedIrf& irf = outcome.irf;
  Json j = Json::object();
  j["method"] = deconv_method_name(o.settings.method);
  Json ji = Json::object();
  ji["source"] = irf.source;
  ji["bins"] = irf.length();
  ji["bin_width_ps"] = irf.bin_width_s * 1e12;
  ji["origin_bin"] = irf.origin;
  ji["peak_bin"] = irf.peak;
  ji["fwhm_bins"] = irf.fwhm_bins;
  ji["fwhm_ps"] = irf.shape.fwhm_s * 1e12;  // the source's, before binning
  ji["rise_ps"] = irf.shape.rise_s * 1e12;  // half maximum to the peak
  ji["fall_ps"] = irf.shape.fall_s * 1e12;  // the peak to half maximum
  ji["dropped_leading_bins"] = irf.dropped_leading;
  ji["dropped_tail_bins"] = irf.dropped_tail;
  ji["background_removed_fraction_of_peak"] = irf.background_fraction;
  j["irf"] = ji;
  Json jws = Json::array();
  for (const TemporalWindow& w : r.windows) {
    Json jw = Json::object();
    jw["start_bin"] = w.start;
    jw["length_bins"] = w.length;
    jws.push_back(jw);
  }
  j["windows"] = jws;
  j["windows_chosen_by"] = r.window_chosen_by;
  Json settings = Json::object();
  RestorationSettings s = o.settings;  // as the restoration applied them: in the capture's bins
  s.sbl = sbl_settings_for_irf(o.settings.sbl, irf.shape, irf.bin_width_s);
  settings["empty_sigma"] = s.empty_sigma;
  settings["nonnegative"] = s.nonnegative;
  if (s.method == DeconvMethod::Sbl) {
    settings["update"] = sbl_update_name(s.sbl.update);
    settings["noise"] = noise_model_name(s.sbl.noise);
    if (s.sbl.noise == NoiseModel::Poisson) {
      settings["bin_variance_floor"] = s.sbl.bin_variance_floor;
      settings["variance_half_width_bins"] = variance_half_width(irf.fwhm_bins);
    }
    settings["coupling"] = s.sbl.coupling;
    settings["coupling_range"] = s.sbl.coupling_range;  // bins earlier than a bin sharing its prior
    settings["coupling_range_later"] = s.sbl.coupling_later();
    settings["narrow_peak_rise_ps"] = s.sbl.narrow_peak_rise_ps;  // 0: the rule off
    // Whether the IRF's narrow peak and long tail set the coupling range or left out the
    // restoring beam (SblSettings::narrow_peak_rise_ps); the values applied are beside it.
    settings["narrow_peak_rule_applied"] = narrow_peak_rule_applies(o.settings.sbl, irf.shape);
    settings["coupling_average"] = coupling_average_name(s.sbl.coupling_average);
    if (s.sbl.coupling_average == CouplingAverage::Certainty) settings["certainty_power"] = s.sbl.certainty_power;
    // Which bin counts were defaults given at 16 ps and rescaled to this capture's bin width.
    Json scaled = Json::array();
    if (o.settings.sbl.coupling_range_in_16ps_bins) scaled.push_back("coupling_range");
    if (o.settings.sbl.restoring_beam_in_16ps_bins) scaled.push_back("restoring_beam_bins");
    if (o.settings.sbl.step_atom_in_16ps_bins) scaled.push_back("step_atom_bins");
    settings["scaled_from_16ps_bins"] = scaled;
    settings["neighbourhood"] = s.sbl.neighbourhood;
    settings["starved_photons"] = s.sbl.starved_photons;  // 0: every window restored alike
    settings["keep_residual"] = s.sbl.keep_residual;
    // The beam asked for, and the one applied (at most the IRF's standard deviation).
    settings["restoring_beam_bins"] = s.sbl.restoring_beam_bins;
    settings["restoring_beam_applied_bins"] = restoring_beam_bins(s.sbl.restoring_beam_bins, irf.fwhm_bins);
    settings["max_iterations"] = s.sbl.max_iterations;
    settings["tolerance"] = s.sbl.tolerance;
    settings["prune_threshold"] = s.sbl.prune_threshold;
    settings["model_error"] = s.sbl.model_error;  // sigma >= this x the window's largest count
    settings["decay_atom_bins"] = s.sbl.decay_atom_bins;  // 0: spikes alone
    settings["align_neighbours_bins"] = s.sbl.align_neighbours_bins;  // 0: the profile pooled as it is
    settings["step_atom_bins"] = s.sbl.step_atom_bins;    // 0: spikes; as applied, in the capture's bins
  } else if (s.method == DeconvMethod::RichardsonLucy) {
    settings["iterations"] = s.rl.iterations;
  } else if (s.method == DeconvMethod::Tikhonov) {
    settings["lambda"] = s.tikhonov.lambda;
  } else if (s.method == DeconvMethod::VolumeEm) {
    settings["max_iterations"] = s.volume_em.max_iterations;
    settings["tolerance"] = s.volume_em.tolerance;
    settings["support_fraction"] = s.volume_em.support_fraction;
    settings["weighting"] = s.volume_em.falloff == Falloff::Diffuse ? "t4" : "t2";
  }
  j["settings"] = settings;
  Json px = Json::object();
  px["total"] = static_cast<long>(r.pixels.size());
  px["skipped_empty"] = r.empty;
  px["echo_from_neighbourhood"] = r.echo_from_neighbourhood;  // empty alone, restored on SBL's neighbourhood
  px["starved"] = r.starved;  // with a window restored as photon-starved (--sbl-starved-photons)
  px["converged"] = r.converged;
  px["not_converged"] = r.not_converged;
  px["fallback"] = r.fallback;
  px["restored_non_iterative"] = r.restored;
  px["mean_iterations"] = r.mean_iterations;
  px["mean_active_bins"] = r.mean_active_bins;
  px["mean_background_counts_per_bin"] = r.mean_background;
  // Each restored pixel's transient convolved back with the IRF against its counts: Pearson's
  // chi-square over its expectation (deconv/restoration_fit.hpp), about 1 where the
  // restoration explains the counts to the photon noise.
  Json fit = Json::object();
  fit["pixels_assessed"] = r.fit_assessed;
  fit["variance_floor_counts"] = kFitMinCounts;
  fit["p10"] = r.fit_reduced_chi2_p10;
  fit["median"] = r.fit_reduced_chi2_median;
  fit["p90"] = r.fit_reduced_chi2_p90;
  px["fit_reduced_chi2"] = fit;
  j["pixels"] = px;
  j["seconds"] = r.seconds;
  j["cpu_seconds_per_pixel"] = r.seconds_per_pixel;
  Json notes = Json::array();
  for (const auto& n : r.notes) notes.push_back(n);
  j["notes"] = notes;
  return j;
}

std::string restoration_summary(const RestorationResult& r) {
  std::ostringstream s;
  s << (r.windows.size() > 1 ? "windows, bins" : "window, bins");
  for (const TemporalWindow& w : r.windows) s << " " << w.start << "-" << w.start + w.length - 1;
  s << "; " << r.pixels.size() - r.empty << " pixels restored";
  if (r.converged + r.not_converged + r.fallback > 0) {  // an iterative method with a stopping rule (SBL)
    s << " (" << r.converged << " converged, " << r.not_converged << " at the iteration cap, " << r.fallback << " fallbacks";
    if (r.echo_from_neighbourhood > 0)
      s << "; " << r.echo_from_neighbourhood << " of them too dim alone, restored on their neighbourhood's echo";
    if (r.starved > 0) s << "; " << r.starved << " photon-starved, restored on a wider neighbourhood";
    s << ")";
  }
  s << ", " << r.empty << " empty; " << r.seconds << " s";
  if (r.fit_assessed > 0) {
    std::ostringstream fit;
    fit.precision(3);
    fit << "; fit reduced chi2 median " << r.fit_reduced_chi2_median << " (10-90 %: " << r.fit_reduced_chi2_p10 << "-" << r.fit_reduced_chi2_p90
        << "; 1 = explained to the photon noise)";
    s << fit.str();
  }
  return s.str();
}

}  // namespace nlos
