#include "deconv/restoration.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "deconv/profile_alignment.hpp"

namespace nlos {
namespace {

// Visits the scan points within `radius` grid steps of pixel p (|dx| + |dy| <= radius, p
// itself left out: 4 neighbours at radius 1), SBL's shared-profile neighbourhood
// (SblSettings::neighbourhood). The diagonal ones were left out because they widened the
// shared support and scored lower (README).
template <class Visit>
void for_each_neighbour(const TransientCube& cube, int radius, std::size_t p, Visit&& visit) {
  const int px = static_cast<int>(p / cube.ny), py = static_cast<int>(p % cube.ny);
  for (int qx = std::max(0, px - radius); qx <= std::min(cube.nx - 1, px + radius); ++qx)
    for (int qy = std::max(0, py - radius); qy <= std::min(cube.ny - 1, py + radius); ++qy) {
      const int steps = std::abs(qx - px) + std::abs(qy - py);
      if (steps != 0 && steps <= radius) visit(static_cast<std::size_t>(qx) * cube.ny + qy);
    }
}

// Every pixel's background (counts per bin; 0 without background bins) and its counts in
// each window, measured once: a pixel's own windows, its neighbours' shared profiles and
// their empty tests all read them.
struct PixelFacts {
  std::vector<double> background;
  std::vector<double> window_counts;  // pixel-major: pixel p's window k at p * windows + k
  std::size_t windows = 0;
  double counts(std::size_t p, std::size_t k) const { return window_counts[p * windows + k]; }
};

PixelFacts measure_pixels(const TransientCube& cube, const std::vector<TemporalWindow>& windows, const BackgroundBins& bg) {
  PixelFacts f;
  f.windows = windows.size();
  f.background.assign(cube.pixel_count(), 0.0);
  f.window_counts.assign(cube.pixel_count() * windows.size(), 0.0);
  parallel_for(cube.pixel_count(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t p = begin; p < end; ++p) {
      const float* in = cube.counts.data() + p * cube.nt;
      if (bg.valid) {
        double sum = 0;
        for (int t = bg.begin; t < bg.end; ++t) sum += in[t];
        f.background[p] = sum / (bg.end - bg.begin);
      }
      for (std::size_t k = 0; k < windows.size(); ++k) {
        double c = 0;
        for (int t = 0; t < windows[k].length; ++t) c += in[windows[k].start + t];
        f.window_counts[p * windows.size() + k] = c;
      }
    }
  });
  return f;
}

// Volume EM over the span of r's windows, every pixel's counts at once; its transients replace
// the windows marked restored (the others stay as the gating left them), and every restored
// pixel takes the volume's iterations and convergence as its own.
void restore_windows_from_volume(const TransientCube& cube, const PreparedIrf& irf, const VolumeEmSettings& settings,
                                 const std::vector<double>& background, const PixelProgressFn& progress,
                                 RestorationResult& r) {
  if (std::none_of(r.window_restored.begin(), r.window_restored.end(), [](std::uint8_t x) { return x != 0; }))
    return;  // no echo anywhere: nothing to fit
  // Progress at every tenth of the iteration cap, and at the last iteration run.
  const IterationProgressFn iterations = progress ? IterationProgressFn([&](int i, int n) {
    if (i % std::max(1, n / 10) == 0 || i == n) progress(i, n);
  }) : nullptr;
  const VolumeEmResult em = volume_em(cube, background, r.span(), irf, settings, iterations);
  const std::size_t total = cube.pixel_count();
  for (std::size_t p = 0; p < total; ++p) {
    PixelRestoration& st = r.pixels[p];
    bool restored = false;
    for (std::size_t k = 0; k < r.windows.size(); ++k) {
      if (!r.window_restored[k * total + p]) continue;
      restored = true;
      const TemporalWindow& w = r.windows[k];
      for (int t = w.start; t < w.start + w.length; ++t)
        r.cube.counts[p * cube.nt + t] = static_cast<float>(em.transients[p * cube.nt + t]);
    }
    if (!restored) continue;
    st.state = em.converged ? PixelState::Converged : PixelState::NotConverged;
    st.iterations = em.iterations;
  }
  r.notes.push_back("volume EM: " + std::to_string(em.iterations) + " iterations over bins " +
                    std::to_string(r.span().start) + "-" + std::to_string(r.span().start + r.span().length - 1) +
                    (em.converged ? ", converged" : ", stopped at the cap"));
}

}  // namespace

DeconvMethod parse_deconv_method(const std::string& n) {
  if (n == "none") return DeconvMethod::None;
  if (n == "sbl") return DeconvMethod::Sbl;
  if (n == "rl") return DeconvMethod::RichardsonLucy;
  if (n == "tikhonov") return DeconvMethod::Tikhonov;
  if (n == "volume-em") return DeconvMethod::VolumeEm;
  throw InputError("unknown --deconv '" + n + "' (expected none, sbl, rl, tikhonov or volume-em)");
}

const char* deconv_method_name(DeconvMethod m) {
  switch (m) {
    case DeconvMethod::None: return "none";
    case DeconvMethod::Sbl: return "sbl";
    case DeconvMethod::RichardsonLucy: return "rl";
    case DeconvMethod::Tikhonov: return "tikhonov";
    case DeconvMethod::VolumeEm: return "volume-em";
  }
  return "none";
}

TemporalWindow RestorationResult::span() const {
  if (windows.empty()) return {};
  return {windows.front().start, windows.back().start + windows.back().length - windows.front().start};
}

void add_window_status(PixelRestoration& st, PixelState state, int iterations, int active_bins, float sigma2,
                       double counts, double& strongest_counts) {
  if (state == PixelState::Empty) return;
  st.iterations += iterations;
  st.active_bins += active_bins;
  if (counts > strongest_counts) {
    st.sigma2 = sigma2;
    strongest_counts = counts;
  }
  // Worst state wins: Fallback, then NotConverged, then Converged / Restored.
  auto rank = [](PixelState x) {
    return x == PixelState::Fallback ? 3 : x == PixelState::NotConverged ? 2 : x == PixelState::Empty ? 0 : 1;
  };
  if (rank(state) > rank(st.state)) st.state = state;
}

bool holds_echo(double counts, double expected, double sigmas) {
  return counts - expected > sigmas * std::sqrt(expected + 1.0);
}

void summarise_restoration(RestorationResult& r, double seconds, double workers) {
  r.empty = r.converged = r.not_converged = r.fallback = r.restored = r.echo_from_neighbourhood = r.starved = 0;
  double iters = 0, active = 0, bg_sum = 0;
  int deconvolved = 0;
  for (const PixelRestoration& st : r.pixels) {
    bg_sum += st.background;
    switch (st.state) {
      case PixelState::Empty: ++r.empty; continue;
      case PixelState::Converged: ++r.converged; break;
      case PixelState::NotConverged: ++r.not_converged; break;
      case PixelState::Fallback: ++r.fallback; break;
      case PixelState::Restored: ++r.restored; break;
    }
    ++deconvolved;
    r.echo_from_neighbourhood += st.echo_from_neighbourhood ? 1 : 0;
    r.starved += st.starved ? 1 : 0;
    iters += st.iterations;
    active += st.active_bins;
  }
  const std::size_t total = r.pixels.size();
  r.mean_iterations = deconvolved ? iters / deconvolved : 0;
  r.mean_active_bins = deconvolved ? active / deconvolved : 0;
  r.mean_background = total ? bg_sum / total : 0;
  r.seconds = seconds;
  r.seconds_per_pixel = deconvolved ? r.seconds * workers / deconvolved : 0;
}

RestorationResult restore_cube(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                               const RestorationSettings& requested, const PixelProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  RestorationSettings s = requested;
  s.sbl = sbl_settings_for_irf(requested.sbl, irf.shape, cube.bin_width_s);
  RestorationResult r;
  r.windows = choose_windows(cube, first_valid_bin, irf, s.windows, s.default_window_bins, &r.window_chosen_by);
  for (const TemporalWindow& w : r.windows)
    if (w.length < irf.length())
      r.notes.push_back("window " + std::to_string(w.start) + ":" + std::to_string(w.length) +
                        " is shorter than the IRF (" + std::to_string(irf.length()) + " bins)");

  const BackgroundBins bgb = background_bins(r.windows, first_valid_bin, cube.nt);
  if (!bgb.valid) r.notes.push_back("no room outside the windows to measure background: taken as 0");

  r.cube = TransientCube(cube.nx, cube.ny, cube.nt, cube.bin_width_s, cube.wall_half_width_m);
  r.cube.confocal = cube.confocal;
  r.pixels.assign(cube.pixel_count(), {});
  r.window_restored.assign(r.windows.size() * cube.pixel_count(), 0);
  std::vector<ConvolutionModel> models;
  std::vector<SblDeconvolver> deconvolvers;
  models.reserve(r.windows.size());  // the deconvolvers keep references to the models
  deconvolvers.reserve(r.windows.size());
  for (const TemporalWindow& w : r.windows) {
    models.emplace_back(irf, w.length);
    deconvolvers.emplace_back(models.back(), s.sbl);
  }
  // SBL's photon-starved windows (SblSettings::starved_photons) get deconvolvers of their own.
  const bool adapt_to_photons = s.method == DeconvMethod::Sbl && s.sbl.starved_photons > 0;
  const SblSettings starved_settings = sbl_settings_for_starved_windows(s.sbl);
  std::vector<SblDeconvolver> starved_deconvolvers;
  starved_deconvolvers.reserve(r.windows.size());
  if (adapt_to_photons)
    for (const ConvolutionModel& m : models) starved_deconvolvers.emplace_back(m, starved_settings);

  const PixelFacts facts = measure_pixels(cube, r.windows, bgb);
  const int radius = s.method == DeconvMethod::Sbl ? s.sbl.neighbourhood : 0;
  // Window k of pixel p is empty alone; does its neighbourhood hold an echo?
  auto neighbourhood_holds_echo = [&](std::size_t p, std::size_t k) {
    const double length = r.windows[k].length;
    double counts = facts.counts(p, k), expected = facts.background[p] * length;
    for_each_neighbour(cube, radius, p, [&](std::size_t q) {
      counts += facts.counts(q, k);
      expected += facts.background[q] * length;
    });
    return holds_echo(counts, expected, s.empty_sigma);
  };
  // Does window k of pixel p hold too few signal photons, with its profile neighbours', for
  // the neighbourhood alone to place its returns?
  auto starved = [&](std::size_t p, std::size_t k) {
    if (!adapt_to_photons) return false;
    const double length = r.windows[k].length;
    double signal = facts.counts(p, k) - facts.background[p] * length;
    for_each_neighbour(cube, radius, p, [&](std::size_t q) { signal += facts.counts(q, k) - facts.background[q] * length; });
    return signal < s.sbl.starved_photons;
  };
  // The background-free windows of pixel p's neighbours within `within` grid steps, stored
  // in `store`; with SblSettings::align_neighbours_bins each shifted onto `own`, pixel p's.
  auto neighbour_windows = [&](std::size_t p, int within, const TemporalWindow& w, const std::vector<double>& own,
                               std::vector<std::vector<double>>& store) {
    SharedProfile shared;
    store.clear();
    const int max_lag = s.sbl.align_neighbours_bins;  // only SBL pools a profile
    const int own_onset = max_lag > 0 ? window_onset_bin(own.data(), w.length) : 0;
    for_each_neighbour(cube, within, p, [&](std::size_t q) {
      const float* in = cube.counts.data() + q * cube.nt;
      std::vector<double>& v = store.emplace_back(w.length);
      for (int t = 0; t < w.length; ++t) v[t] = in[w.start + t] - facts.background[q];
      if (max_lag > 0) shift_window(v, onset_lag(own_onset, v.data(), w.length, max_lag));
    });
    for (const std::vector<double>& v : store) {
      shared.transients.push_back(v.data());
      shared.weights.push_back(1.0);
    }
    return shared;
  };

  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  const std::size_t total = cube.pixel_count();
  parallel_for(total, [&](std::size_t begin, std::size_t end) {
    std::vector<double> tau, raw, y;
    std::vector<std::vector<double>> neighbour_taus;
    for (std::size_t p = begin; p < end; ++p) {
      const float* in = cube.counts.data() + p * cube.nt;
      float* out = r.cube.counts.data() + p * cube.nt;
      PixelRestoration& st = r.pixels[p];
      const double bg = facts.background[p];
      st.background = static_cast<float>(bg);
      double strongest_counts = -1;
      for (std::size_t k = 0; k < r.windows.size(); ++k) {
        const TemporalWindow& w = r.windows[k];
        tau.resize(w.length);
        raw.resize(w.length);
        y.resize(w.length);
        for (int t = 0; t < w.length; ++t) {
          raw[t] = in[w.start + t];
          tau[t] = raw[t] - bg;
        }
        const double counts = facts.counts(p, k);
        bool empty = !holds_echo(counts, bg * w.length, s.empty_sigma);
        if (empty && radius > 0 && neighbourhood_holds_echo(p, k)) {
          empty = false;
          st.echo_from_neighbourhood = true;
        }
        // Volume EM restores every window at once after this loop; here it is only gated.
        if (empty || s.method == DeconvMethod::None || s.method == DeconvMethod::VolumeEm) {
          if (!empty && st.state == PixelState::Empty) st.state = PixelState::Restored;
          if (!empty && s.method == DeconvMethod::VolumeEm) r.window_restored[k * total + p] = 1;
          if (s.method == DeconvMethod::Sbl) {
            deconvolvers[k].restore_empty(tau.data(), y.data());
            for (int t = 0; t < w.length; ++t) out[w.start + t] = static_cast<float>(y[t]);
          } else {
            for (int t = 0; t < w.length; ++t) out[w.start + t] = static_cast<float>(std::max(0.0, tau[t]));
          }
          continue;
        }
        r.window_restored[k * total + p] = 1;
        PixelState state = PixelState::Restored;
        int iterations = 0, active_bins = 0;
        float sigma2 = 0;
        switch (s.method) {
          case DeconvMethod::Sbl: {
            const double variance = photon_noise_variance(raw.data(), w.length, smoothing_half_width(irf.fwhm_bins), bg);
            const bool few_photons = starved(p, k);
            const SblDeconvolver& sbl = few_photons ? starved_deconvolvers[k] : deconvolvers[k];
            const SharedProfile shared =
                neighbour_windows(p, few_photons ? starved_settings.neighbourhood : radius, w, tau, neighbour_taus);
            const SblStatus status = sbl.run(tau.data(), variance, y.data(), shared, bg);
            if (few_photons) st.starved = true;
            iterations = status.iterations;
            active_bins = status.active_bins;
            sigma2 = static_cast<float>(status.sigma2);
            state = status.fallback ? PixelState::Fallback
                    : status.converged ? PixelState::Converged
                                       : PixelState::NotConverged;
            if (status.fallback)
              for (int t = 0; t < w.length; ++t) y[t] = std::max(0.0, tau[t]);
            break;
          }
          case DeconvMethod::RichardsonLucy:
            richardson_lucy(models[k], raw.data(), bg, s.rl, y.data());
            iterations = s.rl.iterations;
            break;
          case DeconvMethod::Tikhonov:
            tikhonov(models[k], tau.data(), s.tikhonov, s.nonnegative, y.data());
            break;
          case DeconvMethod::None:
          case DeconvMethod::VolumeEm: break;
        }
        add_window_status(st, state, iterations, active_bins, sigma2, counts, strongest_counts);
        for (int t = 0; t < w.length; ++t) out[w.start + t] = static_cast<float>(y[t]);
      }
      const std::size_t n = ++done;
      // Volume EM counts its iterations instead (restore_windows_from_volume); gating is quick.
      if (progress && s.method != DeconvMethod::VolumeEm && (n % std::max<std::size_t>(1, total / 10) == 0 || n == total)) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(n, total);
      }
    }
  });

  if (s.method == DeconvMethod::VolumeEm) restore_windows_from_volume(cube, irf, s.volume_em, facts.background, progress, r);
  summarise_restoration(r, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), worker_threads());
  return r;
}

}  // namespace nlos
