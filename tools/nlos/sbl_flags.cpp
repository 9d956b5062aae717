#include "sbl_flags.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "core/number_text.hpp"

namespace nlos::cli {

std::vector<FlagSpec> sbl_flag_specs() {
  return {
      {"sbl-update", "mm|mackay|em", "SBL hyperparameter update (default mm; em is the paper's)"},
      {"sbl-noise", "poisson|fixed|learned", "SBL noise variance: per bin from the counts around it (default), one per window from the counts, or one learned with a floor"},
      {"sbl-bin-variance-floor", "F", "with --sbl-noise poisson, no bin's variance below F times the window's one variance, nor below one photon in the bins it averages (default 0.03)"},
      {"sbl-coupling", "B", "SBL prior coupling of neighbouring bins (default 8; 0 = independent bins, the paper's model)"},
      {"sbl-coupling-average", "variances|precisions|certainty", "what the coupled bins of the SBL prior average (default variances; precisions, their harmonic mean, keeps returns narrower and the onset of a tilted surface the tallest part of its run; certainty, the harmonic mean where the posterior determines a bin well and the arithmetic where it does not)"},
      {"sbl-certainty-power", "P", "with --sbl-coupling-average certainty, each bin's weight on the harmonic mean is its certainty over the window's largest raised to P, 0 < P <= 16: above 1 only the best-determined bins keep the harmonic mean, and a weak, dense run (a far filled object) the arithmetic one; on the device too (default 1)"},
      {"sbl-coupling-range", "R[,L]", "bins earlier (R) and later (L, default R) than a bin that share its SBL prior variance (default: the bins within 32 ps, 2 at 16 ps, on both sides; 2,1 lets a return's prior reach further after it than before it, for extended and tilted surfaces)"},
      {"sbl-neighbours", "R", "SBL learns each pixel's prior with the scan points within R grid steps |dx| + |dy| <= R (default 1: the 4 neighbours; 0 = every pixel alone, the paper's model, with --sbl-starved-photons 0, or a photon-starved window still learns over one grid step); a window empty alone is tested again on that neighbourhood"},
      {"sbl-narrow-peak-rise", "PS", "behind an IRF that rises from half maximum to its peak within PS picoseconds and falls at least 2.25 times as slowly (a narrow peak with a long tail, see nlos info IRF), the SBL prior is coupled over +-16 ps instead of +-32 unless --sbl-coupling-range is given, and the restoring beam is left out unless --sbl-beam is given; on the device too (default 150; 0 = off)"},
      {"sbl-starved-photons", "N", "SBL restores a window whose shared profile (the pixel and its --sbl-neighbours) holds fewer than N signal photons over one grid step more, with the coupling range halved: for photon-starved captures; on the device too (default 200; 0 restores every window alike)"},
      {"sbl-align-neighbours", "BINS", "SBL shifts each profile neighbour's window, by at most BINS of the capture's bins, so that its onset (where the first fifth of its counts has arrived) falls on the pixel's before pooling their evidence: for points and other small objects, whose returns arrive at different bins at neighbouring scan points; on the device too (default 0: pooled as they are)"},
      {"sbl-residual", "on|off", "SBL adds back what its sparse prior left unexplained, smoothed at the IRF's width (default on; off = the posterior mean alone, the paper's output)"},
      {"sbl-beam", "BINS", "SBL renders its posterior mean with a Gaussian of BINS bins (standard deviation), at most the IRF's own (default: 16 ps, 1 bin at 16 ps, none behind a narrow peak with a long tail, see --sbl-narrow-peak-rise; 0 = as it is, the paper's output with --sbl-residual off)"},
      {"sbl-decay-atoms", "BINS", "SBL's dictionary also holds, at every bin, a causal exponential decay of BINS bins (e-folding): the step-and-decay return of an extended or tilted surface; CPU only, and beside spikes in place of the default step atoms (default 0: none)"},
      {"sbl-step-atoms", "BINS|PSps", "every atom of SBL's sparse prior is a step that decays over BINS of the capture's bins, or PS picoseconds (e.g. 64ps), e-folding, instead of a spike: the return of an extended or tilted surface rises at once and then decays, below a broad IRF's resolution; on the device too, at about the spikes' cost (default 32ps, 2 bins at 16 ps; 0 = spikes, the paper's)"},
      {"sbl-iterations", "N", "SBL iteration cap (default 100)"},
      {"sbl-tolerance", "T", "SBL stops when the restored transient changes by less than T relative (default 1e-3)"},
      {"sbl-prune", "P", "SBL drops bins whose prior variance falls below P times the largest, 0 < P < 1 (default 1e-4)"},
      {"sbl-model-error", "E", "SBL's noise standard deviation never below E times the window's largest count, 0 < E < 1: the model's own error, and what float32 on the device resolves (default 0.05)"},
  };
}

std::pair<int, int> parse_coupling_range(const std::string& text) {
  const auto bins = [&](const std::string& part) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(part, &used);
    } catch (...) {
      used = 0;
    }
    if (part.empty() || used != part.size() || v < 1 || v > 1024)
      throw InputError("--sbl-coupling-range expects R or R,L, whole numbers of bins from 1 to 1024, got '" + text + "'");
    return v;
  };
  const auto comma = text.find(',');
  if (comma == std::string::npos) return {bins(text), -1};
  return {bins(text.substr(0, comma)), bins(text.substr(comma + 1))};
}

void parse_step_atoms(const std::string& text, SblSettings& s) {
  const bool in_ps = text.size() > 2 && text.compare(text.size() - 2, 2, "ps") == 0;
  const std::string number = in_ps ? text.substr(0, text.size() - 2) : text;
  const double v = finite_number(number).value_or(-1);
  if (!(v >= 0))
    throw InputError("--sbl-step-atoms expects a decay length of 0 or more, in the capture's bins (4) or in picoseconds (64ps), got '" + text + "'");
  s.step_atom_bins = in_ps ? v / (kSblReferenceBinSeconds * 1e12) : v;  // in ps: counted in bins of 16 ps, rescaled
  s.step_atom_in_16ps_bins = in_ps;
}

void apply_sbl_flags(const Arguments& a, SblSettings& s) {
  if (auto u = a.text("sbl-update")) s.update = parse_sbl_update(*u);
  if (auto n = a.text("sbl-noise")) s.noise = parse_noise_model(*n);
  if (auto f = a.number_above("sbl-bin-variance-floor", 0)) s.bin_variance_floor = *f;
  if (auto c = a.number_at_least("sbl-coupling", 0)) s.coupling = *c;
  if (auto v = a.text("sbl-coupling-average")) s.coupling_average = parse_coupling_average(*v);
  if (auto p = a.number_above("sbl-certainty-power", 0)) s.certainty_power = *p;  // above 16: refused with the settings
  if (auto r = a.text("sbl-coupling-range")) {
    const auto [earlier, later] = parse_coupling_range(*r);
    s.coupling_range = earlier;
    s.coupling_range_later = later;
    s.coupling_range_in_16ps_bins = false;  // the user's bins, not rescaled
  }
  if (auto r = a.integer("sbl-neighbours")) {
    if (*r < 0) throw InputError("--sbl-neighbours expects a radius of 0 or more, got '" + *a.text("sbl-neighbours") + "'");
    s.neighbourhood = *r;
  }
  if (auto n = a.number_at_least("sbl-starved-photons", 0)) s.starved_photons = *n;
  if (auto b = a.integer_between("sbl-align-neighbours", 0, 1024)) s.align_neighbours_bins = *b;
  if (auto r = a.number_at_least("sbl-narrow-peak-rise", 0)) s.narrow_peak_rise_ps = *r;
  if (auto r = a.text("sbl-residual")) s.keep_residual = parse_residual_switch(*r);
  if (auto b = a.number_at_least("sbl-beam", 0)) {
    s.restoring_beam_bins = *b;
    s.restoring_beam_in_16ps_bins = false;
  }
  if (auto d = a.number_at_least("sbl-decay-atoms", 0)) {
    s.decay_atom_bins = *d;
    if (*d > 0) s.step_atom_bins = 0;  // the decay atoms sit beside spikes, not the default steps
  }
  if (auto d = a.text("sbl-step-atoms")) parse_step_atoms(*d, s);  // given with decay atoms: refused later
  if (auto i = a.integer_at_least("sbl-iterations", 1)) s.max_iterations = *i;
  if (auto t = a.number_above("sbl-tolerance", 0)) s.tolerance = *t;
  if (auto p = a.number("sbl-prune")) {
    if (!(*p > 0 && *p < 1))
      throw InputError("--sbl-prune expects a fraction of the largest prior variance between 0 and 1, got '" + *a.text("sbl-prune") + "'");
    s.prune_threshold = *p;
  }
  if (auto e = a.number("sbl-model-error")) {
    if (!(*e > 0 && *e < 1))
      throw InputError("--sbl-model-error expects a fraction of the window's largest count between 0 and 1, got '" +
                       *a.text("sbl-model-error") + "'");
    s.model_error = *e;
  }
}

}  // namespace nlos::cli
