#include "deconv/restoration.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "preprocess/echo_window.hpp"

namespace nlos {
namespace {

constexpr int kMarginBins = 8;
constexpr int kMinBackgroundBins = 16;

}  // namespace

DeconvMethod parse_deconv_method(const std::string& n) {
  if (n == "none") return DeconvMethod::None;
  if (n == "sbl") return DeconvMethod::Sbl;
  if (n == "rl") return DeconvMethod::RichardsonLucy;
  if (n == "tikhonov") return DeconvMethod::Tikhonov;
  throw InputError("unknown --deconv '" + n + "' (expected none, sbl, rl or tikhonov)");
}

const char* deconv_method_name(DeconvMethod m) {
  switch (m) {
    case DeconvMethod::None: return "none";
    case DeconvMethod::Sbl: return "sbl";
    case DeconvMethod::RichardsonLucy: return "rl";
    case DeconvMethod::Tikhonov: return "tikhonov";
  }
  return "none";
}

TemporalWindow parse_window(const std::string& text) {
  const auto colon = text.find(':');
  TemporalWindow w;
  try {
    std::size_t a = 0, b = 0;
    if (colon == std::string::npos) throw 0;
    w.start = std::stoi(text.substr(0, colon), &a);
    w.length = std::stoi(text.substr(colon + 1), &b);
    if (a != colon || b != text.size() - colon - 1) throw 0;
  } catch (...) {
    throw InputError("--window expects START:LEN in bins, got '" + text + "'");
  }
  if (w.start < 0 || w.length < 1) throw InputError("--window " + text + ": START must be >= 0 and LEN >= 1");
  return w;
}

TemporalWindow choose_window(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                             const RestorationSettings& s, std::string* chosen_by) {
  const int nt = cube.nt;
  if (s.window) {
    const TemporalWindow w = *s.window;
    if (w.start + w.length > nt) {
      std::ostringstream msg;
      msg << "--window " << w.start << ":" << w.length << " ends past the " << nt << " time bins of the (binned) cube";
      throw InputError(msg.str());
    }
    if (chosen_by) *chosen_by = "--window";
    return w;
  }
  const EchoWindow echo = find_echo_window(cube.temporal_profile(), first_valid_bin);
  TemporalWindow w;
  if (!echo.found) {
    w.start = first_valid_bin;
    w.length = nt - first_valid_bin;
    if (chosen_by) *chosen_by = "no echo found: all bins after the direct return";
    return w;
  }
  w.start = std::max(first_valid_bin, echo.begin - irf.origin - kMarginBins);
  const int tail = irf.length() - irf.origin;
  w.length = std::max(s.default_window_bins, echo.end - w.start + tail + kMarginBins);
  if (w.start + w.length > nt) {
    w.start = std::max(first_valid_bin, nt - w.length);
    w.length = nt - w.start;
  }
  if (chosen_by) *chosen_by = "echo window";
  return w;
}

RestorationResult restore_cube(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                               const RestorationSettings& s, const PixelProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  RestorationResult r;
  r.window = choose_window(cube, first_valid_bin, irf, s, &r.window_chosen_by);
  const TemporalWindow w = r.window;
  if (w.length < irf.length())
    r.notes.push_back("window is shorter than the IRF (" + std::to_string(irf.length()) + " bins)");

  // Where the background is measured.
  int bg_begin = first_valid_bin, bg_end = w.start;
  if (bg_end - bg_begin < kMinBackgroundBins) {
    bg_begin = w.start + w.length;
    bg_end = cube.nt;
  }
  const bool have_background = bg_end - bg_begin >= kMinBackgroundBins;
  if (!have_background) r.notes.push_back("no room outside the window to measure background: taken as 0");

  r.cube = TransientCube(cube.nx, cube.ny, cube.nt, cube.bin_width_s, cube.wall_half_width_m);
  r.cube.confocal = cube.confocal;
  r.pixels.assign(cube.pixel_count(), {});
  const ConvolutionModel model(irf, w.length);
  const SblDeconvolver sbl(model, s.sbl);

  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  const std::size_t total = cube.pixel_count();
  parallel_for(total, [&](std::size_t begin, std::size_t end) {
    std::vector<double> tau(w.length), raw(w.length), y(w.length);
    for (std::size_t p = begin; p < end; ++p) {
      const float* in = cube.counts.data() + p * cube.nt;
      float* out = r.cube.counts.data() + p * cube.nt;
      PixelRestoration& st = r.pixels[p];
      double bg = 0;
      if (have_background) {
        for (int t = bg_begin; t < bg_end; ++t) bg += in[t];
        bg /= (bg_end - bg_begin);
      }
      st.background = static_cast<float>(bg);
      double counts = 0;
      for (int t = 0; t < w.length; ++t) {
        raw[t] = in[w.start + t];
        tau[t] = raw[t] - bg;
        counts += raw[t];
      }
      const double expected = bg * w.length;
      const bool empty = !(counts - expected > s.empty_sigma * std::sqrt(expected + 1.0));
      if (empty || s.method == DeconvMethod::None) {
        st.state = empty ? PixelState::Empty : PixelState::Restored;
        for (int t = 0; t < w.length; ++t) out[w.start + t] = static_cast<float>(std::max(0.0, tau[t]));
      } else {
        switch (s.method) {
          case DeconvMethod::Sbl: {
            // Poisson counts: a bin's variance is its mean. One sigma^2 for the window is the
            // count-weighted mean variance sum(c^2) / sum(c), the level where the photons
            // are; the plain window mean would be dominated by empty bins and make SBL fit
            // the noise of the returns as spikes.
            double sum_c2 = 0;
            for (int t = 0; t < w.length; ++t) sum_c2 += raw[t] * raw[t];
            const double variance = counts > 0 ? sum_c2 / counts : 1.0;
            const SblStatus status = sbl.run(tau.data(), std::max(variance, 1e-12), y.data());
            st.iterations = status.iterations;
            st.active_bins = status.active_bins;
            st.sigma2 = static_cast<float>(status.sigma2);
            st.state = status.fallback ? PixelState::Fallback
                       : status.converged ? PixelState::Converged
                                          : PixelState::NotConverged;
            if (status.fallback)
              for (int t = 0; t < w.length; ++t) y[t] = std::max(0.0, tau[t]);
            break;
          }
          case DeconvMethod::RichardsonLucy:
            richardson_lucy(model, raw.data(), bg, s.rl, y.data());
            st.iterations = s.rl.iterations;
            st.state = PixelState::Restored;
            break;
          case DeconvMethod::Tikhonov:
            tikhonov(model, tau.data(), s.tikhonov, s.nonnegative, y.data());
            st.state = PixelState::Restored;
            break;
          case DeconvMethod::None: break;
        }
        for (int t = 0; t < w.length; ++t) out[w.start + t] = static_cast<float>(y[t]);
      }
      const std::size_t n = ++done;
      if (progress && (n % std::max<std::size_t>(1, total / 10) == 0 || n == total)) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(n, total);
      }
    }
  });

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
    iters += st.iterations;
    active += st.active_bins;
  }
  r.mean_iterations = deconvolved ? iters / deconvolved : 0;
  r.mean_active_bins = deconvolved ? active / deconvolved : 0;
  r.mean_background = total ? bg_sum / total : 0;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.seconds_per_pixel = deconvolved ? r.seconds * worker_threads() / deconvolved : 0;
  return r;
}

}  // namespace nlos
