#include "stages/gpu_restoration.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <complex>
#include <cstring>

#include "commands.hpp"
#include "context.hpp"
#include "deconv/convolution_model.hpp"
#include "deconv/residual_smoothing.hpp"
#include "deconv/step_atoms.hpp"
#include "push_constants.hpp"
#include "stages/kernels.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {
namespace {

using shaders::Shader;

// The Wiener filter conj(H) / (|H|^2 + lambda) of baselines.cpp as an impulse response of
// length n (the same zero-padded length), computed in double.
std::vector<float> tikhonov_response(const PreparedIrf& irf, int window_bins, double lambda, int* n_out) {
  const int l = irf.length();
  int n = 1;
  while (n < window_bins + l - 1) n *= 2;
  std::vector<std::complex<double>> kernel(n, 0.0), hk, response;
  for (int k = 0; k < l; ++k) kernel[((k - irf.origin) % n + n) % n] += irf.h[k];
  Eigen::FFT<double> fft;
  fft.fwd(hk, kernel);
  for (auto& h : hk) h = std::conj(h) / (std::norm(h) + lambda);
  fft.inv(response, hk);
  std::vector<float> out(n);
  for (int i = 0; i < n; ++i) out[i] = static_cast<float>(response[i].real());
  *n_out = n;
  return out;
}

constexpr std::size_t kSblScalars = 16;  // sbl_common.glsl: kScalars
// The scan points within r grid steps (|dx| + |dy| <= r) of an inner one: SBL's shared profile.
std::size_t profile_neighbours(int r) { return 2 * static_cast<std::size_t>(r) * (r + 1); }
// The radius of SBL's widest shared profile: a photon-starved window's, where there are any.
int widest_profile_radius(const SblSettings& s) {
  return s.starved_photons > 0 ? sbl_settings_for_starved_windows(s).neighbourhood : s.neighbourhood;
}

// sbl_finish's residual Gaussian and restoring beam in bins (0: not used), and the taps each
// side of both together, by engine/deconv/residual_smoothing's rules.
float sbl_residual_sigma(const RestorationSettings& s, const PreparedIrf& irf) {
  return s.sbl.keep_residual ? static_cast<float>(residual_smoothing_bins(irf.fwhm_bins)) : 0.0f;
}
float sbl_beam_sigma(const RestorationSettings& s, const PreparedIrf& irf) {
  return static_cast<float>(restoring_beam_bins(s.sbl.restoring_beam_bins, irf.fwhm_bins));
}
// With step atoms sbl_finish also sums the atom's taps (twice: their sum and the synthesis),
// counted here as that many taps each side.
std::size_t finish_half_widths(const RestorationSettings& s, const PreparedIrf& irf) {
  std::size_t taps = 0;
  for (float sigma : {sbl_residual_sigma(s, irf), sbl_beam_sigma(s, irf)})
    if (sigma > 0) taps += static_cast<std::size_t>(residual_smoothing_half_width(sigma));
  if (s.method == DeconvMethod::Sbl && s.sbl.step_atom_bins > 0)
    taps += causal_decay_taps(s.sbl.step_atom_bins).size();
  return taps;
}

// Upper bounds of the loop iterations one thread runs in sbl_init (with `neighbours` shared-
// profile transients), sbl_posterior, sbl_shared, sbl_update (its prior coupled over
// `coupling_range` bins on its longer side) and sbl_finish (its residual Gaussian and restoring beam
// `half_widths` taps each side together) for a window of t bins,
// band p and work groups of wg threads (every loop counted, as lavapipe's limiter counts them).
// `variance_half_width` > 0: per-bin (Poisson) noise, whose averages and K^T W K sbl_init adds.
std::size_t sbl_loop_budget(std::size_t t, std::size_t p, std::size_t wg, std::size_t neighbours,
                            std::size_t half_widths, std::size_t coupling_range, std::size_t variance_half_width) {
  const std::size_t per = (t + wg - 1) / wg, log_wg = 8;
  const std::size_t row_pairs = ((p + 1) / 2 + wg - 1) / wg, band = (p + wg - 1) / wg;
  const std::size_t triangle = row_pairs * (p + 3);
  const std::size_t copy = (shaders::kSblSharedBandFloats + wg - 1) / wg;  // a band into or out of shared memory
  const std::size_t posterior =
      per * (p + 1) + t * (triangle + band + 4) + 2 * t * (band + 2) + 4 * per + 4 * log_wg + copy;
  const std::size_t update = t * (band * p + band + log_wg + 3) + 8 * per + t + 6 * log_wg + per * (2 * p + 1) + copy +
                             per * coupling_range;
  const std::size_t weights = variance_half_width > 0 ? per * (2 * variance_half_width + 2) + per * (p + 1) * (p + 2) : 0;
  const std::size_t init =
      (1 + neighbours) * per * (p + 2) + 2 * per * (neighbours + 2) + t + 8 * log_wg + neighbours + weights;
  const std::size_t shared = 2 * t * (band + 2) + 2 * per;
  const std::size_t finish = per * (p + 2) + per * (2 * half_widths + 4) + 2 * log_wg;
  return std::max({init, posterior, shared, update, finish});
}
// restore_facts's loop iterations for a window of t bins with a background range of
// `background` bins: the pixel's background, its window and the running sums, and where SBL
// aligns its shared profile (`onsets`) the scan for the window's onset.
std::size_t facts_loop_budget(std::size_t t, std::size_t background, bool onsets) {
  return background + (onsets ? 5 : 4) * t;
}
// restore_facts and sbl_init: the aligned profile's largest shift (pc.neighbour), 0 = none.
std::uint32_t alignment_shift(const RestorationSettings& s) {
  return s.method == DeconvMethod::Sbl ? static_cast<std::uint32_t>(std::max(0, s.sbl.align_neighbours_bins)) : 0;
}
// restore_neighbourhood's: the walk over the (2r + 1)^2 box around the pixel and a read per
// neighbour.
std::size_t neighbourhood_loop_budget(int r) {
  const std::size_t side = 2 * static_cast<std::size_t>(r) + 1;
  return side * side + profile_neighbours(r);
}
constexpr std::size_t kLavapipeLoopLimit = 65535;
bool is_lavapipe(const DeviceInfo& d) { return d.name.find("llvmpipe") != std::string::npos; }

// Threads per pixel. Most of an SBL iteration is sequential over the active bins with the
// band's p rows in parallel, and every step ends in a work-group barrier. On a GPU: the
// smallest power of two in [32, 128] that covers the band (32 for measured SPAD IRFs of a few
// bins). On a CPU device (lavapipe) a work group is run as SIMD fibres of subgroup-size lanes
// and a barrier switches between all of them, so one fibre (8 lanes on AVX2) is fastest
// (1.7x against 32 on the 16 x 16 benchmark); it grows only where the loop budget needs it.
std::uint32_t sbl_workgroup(const DeviceInfo& d, int window, int band, std::size_t neighbours,
                            std::size_t half_widths, std::size_t coupling_range, std::size_t variance_half_width) {
  if (d.type == "cpu") {
    std::uint32_t wg = std::max<std::uint32_t>(d.subgroup_size, 4);
    while (wg < 128 && is_lavapipe(d) &&
           sbl_loop_budget(window, band, wg, neighbours, half_widths, coupling_range, variance_half_width) >
               kLavapipeLoopLimit)
      wg *= 2;
    return std::min(wg, d.max_workgroup_invocations);
  }
  std::uint32_t wg = 32;
  while (wg < 128 && wg < static_cast<std::uint32_t>(band + 1)) wg *= 2;
  return std::min(wg, d.max_workgroup_invocations);
}

}  // namespace

struct GpuRestoration::WindowTables {
  DeviceBuffer tau;     // pixels x T: background-subtracted window
  DeviceBuffer work;    // Richardson-Lucy: y and ratio, pixels x 2T; SBL: per-pixel scratch of a batch
  DeviceBuffer filter;  // Tikhonov: the filter's impulse response; SBL: the K^T K band
  int filter_length = 0;
  int band = 0;                 // SBL: half-bandwidth p
  std::uint32_t workgroup = 32; // SBL: threads per pixel
  std::size_t sbl_stride = 0;   // SBL: scratch floats per pixel
  std::size_t sbl_batch = 0;    // SBL: pixels per dispatch sequence
};

struct GpuRestoration::SblKernels {
  std::uint32_t workgroup;
  ComputeKernel init, posterior, shared, update, finish;
  SblKernels(VulkanContext& ctx, std::uint32_t wg)
      : workgroup(wg),
        init(make_kernel(ctx, Shader::SblInit, 6, sizeof(shaders::RestorationPush), wg)),
        posterior(make_kernel(ctx, Shader::SblPosterior, 6, sizeof(shaders::RestorationPush), wg)),
        shared(make_kernel(ctx, Shader::SblShared, 6, sizeof(shaders::RestorationPush), wg)),
        update(make_kernel(ctx, Shader::SblUpdate, 6, sizeof(shaders::RestorationPush), wg)),
        finish(make_kernel(ctx, Shader::SblFinish, 6, sizeof(shaders::RestorationPush), wg)) {}
};

GpuRestoration::SblKernels& GpuRestoration::sbl_kernels(std::uint32_t wg) {
  for (auto& k : sbl_)
    if (k->workgroup == wg) return *k;
  sbl_.push_back(std::make_unique<SblKernels>(ctx_, wg));
  return *sbl_.back();
}

GpuRestoration::GpuRestoration(VulkanContext& ctx)
    : ctx_(ctx),
      facts_(make_kernel(ctx, Shader::RestoreFacts, 4, sizeof(shaders::RestorationPush))),
      neighbourhood_(make_kernel(ctx, Shader::RestoreNeighbourhood, 1, sizeof(shaders::RestorationPush))),

      rl_(make_kernel(ctx, Shader::RlDeconvolve, 5, sizeof(shaders::RestorationPush))),
      tikhonov_(make_kernel(ctx, Shader::TikhonovDeconvolve, 4, sizeof(shaders::RestorationPush))) {}

GpuRestoration::~GpuRestoration() = default;

bool GpuRestoration::prepare(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                             const RestorationSettings& requested, std::string* why_not) {
  RestorationSettings s = requested;  // as restore_cube: bin counts given at 16 ps, in the cube's bins
  s.sbl = sbl_settings_for_irf(requested.sbl, irf.shape, cube.bin_width_s);
  if (s.method == DeconvMethod::None) throw DeviceError("GPU restoration prepared without a method");
  if (s.method == DeconvMethod::Sbl && s.sbl.decay_atom_bins > 0) {
    if (why_not) *why_not = "SBL's decay atoms (--sbl-decay-atoms) have no device kernel";
    return false;
  }
  if (s.method == DeconvMethod::VolumeEm) {
    if (why_not) *why_not = "volume EM (--deconv volume-em) has no device kernel";
    return false;
  }
  settings_ = s;
  irf_ = irf;
  kernel_irf_ = irf;
  const bool step_atoms = s.method == DeconvMethod::Sbl && s.sbl.step_atom_bins > 0;
  if (step_atoms) kernel_irf_ = irf_convolved_with_atom(irf, causal_decay_taps(s.sbl.step_atom_bins));
  nt_ = cube.nt;
  pixels_ = cube.pixel_count();
  windows_ = choose_windows(cube, first_valid_bin, irf, s.windows, s.default_window_bins, &chosen_by_);
  notes_.clear();
  for (const TemporalWindow& w : windows_)
    if (w.length < irf.length())
      notes_.push_back("window " + std::to_string(w.start) + ":" + std::to_string(w.length) +
                       " is shorter than the IRF (" + std::to_string(irf.length()) + " bins)");
  background_ = background_bins(windows_, first_valid_bin, cube.nt);
  if (!background_.valid) notes_.push_back("no room outside the windows to measure background: taken as 0");
  grid_nx_ = cube.nx;
  grid_ny_ = cube.ny;
  // The scratch and the loop budgets hold the widest profile: a photon-starved window's
  // (SblSettings::starved_photons) is one grid step wider than the others'.
  const std::size_t neighbours = profile_neighbours(widest_profile_radius(s.sbl));
  const std::size_t half_width = finish_half_widths(s, irf);
  // sbl_update's coupling loop runs over the larger of the two sides, twice when it averages
  // precisions (C^T, then C); weighted by certainty, the second pass sums both sides' variances
  // as well, and the certainties take two passes over the bins and a reduction (at most
  // 2 + 8 per-thread passes: counted as 10 more bins of range).
  const CouplingAverage average = s.sbl.coupling_average;
  const std::size_t coupling_passes = average == CouplingAverage::Variances ? 1 : average == CouplingAverage::Precisions ? 2 : 3;
  const std::size_t coupling_range =
      s.sbl.coupling > 0
          ? coupling_passes * static_cast<std::size_t>(std::max(s.sbl.coupling_range, s.sbl.coupling_later())) +
                (average == CouplingAverage::Certainty ? 10 : 0)
          : 0;
  const bool per_bin_noise = s.sbl.noise == NoiseModel::Poisson;
  const std::size_t variance_half = per_bin_noise ? static_cast<std::size_t>(variance_half_width(irf.fwhm_bins)) : 0;
  if (is_lavapipe(ctx_.info()))
    for (const TemporalWindow& w : windows_) {
      const std::size_t background = background_.valid ? background_.end - background_.begin : 0;
      if (facts_loop_budget(w.length, background, alignment_shift(s) > 0) > kLavapipeLoopLimit) {
        if (why_not)
          *why_not = "the empty test of a " + std::to_string(w.length) + "-bin window with a " +
                     std::to_string(background) + "-bin background range exceeds lavapipe's 65535 loop iterations per invocation";
        return false;
      }
      if (s.method != DeconvMethod::Sbl) continue;
      if (neighbourhood_loop_budget(s.sbl.neighbourhood) > kLavapipeLoopLimit) {
        if (why_not)
          *why_not = "SBL's empty test over " + std::to_string(profile_neighbours(s.sbl.neighbourhood)) +
                     " neighbours exceeds lavapipe's 65535 loop iterations per invocation";
        return false;
      }
      const int p = std::min(kernel_irf_.length() - 1, w.length - 1);
      const std::uint32_t wg = sbl_workgroup(ctx_.info(), w.length, p, neighbours, half_width, coupling_range, variance_half);
      if (sbl_loop_budget(w.length, p, wg, neighbours, half_width, coupling_range, variance_half) > kLavapipeLoopLimit) {
        if (why_not)
          *why_not = "SBL on a " + std::to_string(w.length) + "-bin window with a " + std::to_string(kernel_irf_.length()) +
                     "-bin IRF exceeds lavapipe's 65535 loop iterations per invocation";
        return false;
      }
    }

  // With step atoms the instrument's own IRF follows the convolved one: sbl_finish takes the
  // residual of the synthesised, clipped window through it, as the CPU does.
  std::vector<float> h(kernel_irf_.h.begin(), kernel_irf_.h.end());
  if (step_atoms) h.insert(h.end(), irf.h.begin(), irf.h.end());
  irf_buffer_ = DeviceBuffer(ctx_, h.size() * 4, "the IRF");
  irf_buffer_.upload(h.data(), h.size() * 4);
  status_ = DeviceBuffer(ctx_, windows_.size() * pixels_ * shaders::kRestorationStatusWords * 4, "the restoration status");
  check_bindable(ctx_, status_.bytes(), "the restoration status");
  tables_.clear();
  for (const TemporalWindow& w : windows_) {
    auto t = std::make_unique<WindowTables>();
    const std::size_t window_floats = pixels_ * static_cast<std::size_t>(w.length);
    check_bindable(ctx_, window_floats * 4 * 2, "the deconvolution work of one window");
    t->tau = DeviceBuffer(ctx_, window_floats * 4, "the gated window");
    t->work = DeviceBuffer(ctx_, s.method == DeconvMethod::RichardsonLucy ? window_floats * 8 : 4, "the deconvolution work");
    std::vector<float> filter(1, 0.0f);
    if (s.method == DeconvMethod::Tikhonov) filter = tikhonov_response(irf, w.length, s.tikhonov.lambda, &t->filter_length);
    if (s.method == DeconvMethod::Sbl) {
      const ConvolutionModel model(kernel_irf_, w.length);
      t->band = std::min(kernel_irf_.length() - 1, w.length - 1);
      t->workgroup =
          sbl_workgroup(ctx_.info(), w.length, t->band, neighbours, half_width, coupling_range, variance_half);
      sbl_kernels(t->workgroup);  // built here, not while recording
      filter.assign(static_cast<std::size_t>(w.length) * (t->band + 1), 0.0f);
      for (int i = 0; i < w.length; ++i)
        for (int d = 0; d <= t->band && i + d < w.length; ++d)
          filter[static_cast<std::size_t>(i) * (t->band + 1) + d] = static_cast<float>(model.gram()(i, i + d));
      // sbl_common.glsl's layout: the arrays, the two bands, MU2, NB_X and the neighbours' K^T tau,
      // then with per-bin noise the weights and K^T W K's band.
      const std::size_t bins = static_cast<std::size_t>(w.length), band_floats = bins * (t->band + 1);
      t->sbl_stride = kSblScalars + (9 + neighbours) * bins + 2 * band_floats + (per_bin_noise ? bins + band_floats : 0);
      t->sbl_batch = std::min(pixels_, std::max<std::size_t>(1, ctx_.binding_limit() / (t->sbl_stride * 4)));
      t->work = DeviceBuffer(ctx_, t->sbl_batch * t->sbl_stride * 4, "the SBL scratch");
    }
    check_bindable(ctx_, filter.size() * 4, "the deconvolution table");
    t->filter = DeviceBuffer(ctx_, filter.size() * 4, "a deconvolution table");
    t->filter.upload(filter.data(), filter.size() * 4);
    tables_.push_back(std::move(t));
  }
  return true;
}

void GpuRestoration::record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& restored) {
  rec.mark("");
  rec.fill_zero(restored.handle(), restored.bytes());
  rec.barrier();
  for (std::size_t k = 0; k < windows_.size(); ++k) {
    const TemporalWindow& w = windows_[k];
    WindowTables& t = *tables_[k];
    shaders::RestorationPush p{};
    p.nt = static_cast<std::uint32_t>(nt_);
    p.window_start = static_cast<std::uint32_t>(w.start);
    p.window_bins = static_cast<std::uint32_t>(w.length);
    p.bg_begin = background_.valid ? static_cast<std::uint32_t>(background_.begin) : 0;
    p.bg_end = background_.valid ? static_cast<std::uint32_t>(background_.end) : 0;
    p.irf_length = static_cast<std::uint32_t>(kernel_irf_.length());
    p.irf_origin = static_cast<std::uint32_t>(kernel_irf_.origin);
    p.pixel_count = static_cast<std::uint32_t>(pixels_);
    p.nonnegative = settings_.nonnegative ? 1 : 0;
    p.status_offset = static_cast<std::uint32_t>(k * pixels_ * shaders::kRestorationStatusWords);
    p.empty_sigma = static_cast<float>(settings_.empty_sigma);
    p.param = static_cast<float>(t.filter_length);
    p.noise_half_width = static_cast<std::uint32_t>(smoothing_half_width(irf_.fwhm_bins));
    p.band_in_shared = shared_band_ ? 1 : 0;
    // restore_neighbourhood tests a window empty alone again on SBL's profile neighbourhood.
    p.grid_nx = static_cast<std::uint32_t>(grid_nx_);
    p.grid_ny = static_cast<std::uint32_t>(grid_ny_);
    p.neighbourhood =
        settings_.method == DeconvMethod::Sbl ? static_cast<std::uint32_t>(settings_.sbl.neighbourhood) : 0;
    p.neighbour = alignment_shift(settings_);  // restore_facts finds the onsets where SBL aligns
    const KernelBindings& facts = rec.hold(std::make_unique<KernelBindings>(
        ctx_, facts_, std::vector<BufferRange>{{&cube}, {&restored}, {&t.tau}, {&status_}}));
    rec.dispatch_items(facts_, facts, p, pixels_);
    rec.barrier();
    // Every pixel's counts and background are measured: test the empty windows again on the
    // neighbourhood, and the others for too few photons (p.param: the threshold, 0 = none).
    const bool test_starved = settings_.method == DeconvMethod::Sbl && settings_.sbl.starved_photons > 0;
    if (p.neighbourhood > 0 || test_starved) {
      const KernelBindings& b =
          rec.hold(std::make_unique<KernelBindings>(ctx_, neighbourhood_, std::vector<BufferRange>{{&status_}}));
      p.param = test_starved ? static_cast<float>(settings_.sbl.starved_photons) : 0.0f;
      rec.dispatch_items(neighbourhood_, b, p, pixels_);
      rec.barrier();
      p.param = static_cast<float>(t.filter_length);
    }
    const std::size_t bins = pixels_ * static_cast<std::size_t>(w.length);
    if (settings_.method == DeconvMethod::Sbl) {
      SblKernels& kernels = sbl_kernels(t.workgroup);
      const KernelBindings& b = rec.hold(std::make_unique<KernelBindings>(
          ctx_, kernels.init,
          std::vector<BufferRange>{{&t.tau}, {&restored}, {&irf_buffer_}, {&t.filter}, {&t.work}, {&status_}}));
      p.band = static_cast<std::uint32_t>(t.band);
      p.stride = static_cast<std::uint32_t>(t.sbl_stride);
      // The scratch's layout holds the widest profile; each window's own radius is its status
      // word 8 (restore_facts, restore_neighbourhood).
      p.neighbourhood = static_cast<std::uint32_t>(widest_profile_radius(settings_.sbl));
      p.update = settings_.sbl.update == SblUpdate::Mm ? 0 : settings_.sbl.update == SblUpdate::MacKay ? 1 : 2;
      p.learned_noise = settings_.sbl.noise == NoiseModel::Learned ? 1 : 0;
      p.max_iterations = static_cast<std::uint32_t>(settings_.sbl.max_iterations);
      p.tolerance = static_cast<float>(settings_.sbl.tolerance);
      p.prune_threshold = static_cast<float>(settings_.sbl.prune_threshold);
      p.coupling = static_cast<float>(settings_.sbl.coupling);
      const auto fifteen_bits = [](int bins) { return static_cast<std::uint32_t>(std::clamp(bins, 0, 0x7fff)); };
      // What the coupled bins average: bit 31 precisions, with bit 15 weighted by certainty.
      const CouplingAverage average = settings_.sbl.coupling_average;
      p.coupling_range = fifteen_bits(settings_.sbl.coupling_range) | fifteen_bits(settings_.sbl.coupling_later()) << 16 |
                         (average != CouplingAverage::Variances ? 1u << 31 : 0u) |
                         (average == CouplingAverage::Certainty ? 1u << 15 : 0u);
      p.bin_variance_floor =
          settings_.sbl.noise == NoiseModel::Poisson ? static_cast<float>(settings_.sbl.bin_variance_floor) : 0.0f;
      p.noise_floor = static_cast<float>(settings_.sbl.noise_floor());
      p.residual_sigma = sbl_residual_sigma(settings_, irf_);
      p.beam_sigma = sbl_beam_sigma(settings_, irf_);
      const std::size_t neighbours = profile_neighbours(widest_profile_radius(settings_.sbl));
      for (std::size_t first = 0; first < pixels_; first += t.sbl_batch) {
        p.pixel_offset = static_cast<std::uint32_t>(first);
        p.pixel_count = static_cast<std::uint32_t>(std::min(t.sbl_batch, pixels_ - first));
        p.neighbour = alignment_shift(settings_);  // sbl_init: the aligned profile's largest shift
        rec.dispatch_groups(kernels.init, b, p, p.pixel_count);
        rec.barrier();
        for (int it = 1; it <= settings_.sbl.max_iterations; ++it) {
          p.param = static_cast<float>(it);
          rec.dispatch_groups(kernels.posterior, b, p, p.pixel_count);
          rec.barrier();
          for (std::size_t l = 0; l < neighbours; ++l) {
            p.neighbour = static_cast<std::uint32_t>(l);
            rec.dispatch_groups(kernels.shared, b, p, p.pixel_count);
            rec.barrier();
          }
          p.param = static_cast<float>(settings_.sbl.certainty_power);  // sbl_update: the certainty weight's power
          rec.dispatch_groups(kernels.update, b, p, p.pixel_count);
          rec.barrier();
        }
        p.param = static_cast<float>(settings_.sbl.step_atom_bins);  // sbl_finish: the step atoms' length, 0 = spikes
        rec.dispatch_groups(kernels.finish, b, p, p.pixel_count);
        rec.barrier();  // the next batch reuses the scratch
      }
    } else if (settings_.method == DeconvMethod::Tikhonov) {
      const KernelBindings& b = rec.hold(std::make_unique<KernelBindings>(
          ctx_, tikhonov_, std::vector<BufferRange>{{&t.tau}, {&restored}, {&t.filter}, {&status_}}));
      rec.dispatch_items(tikhonov_, b, p, bins);
    } else {
      const KernelBindings& b = rec.hold(std::make_unique<KernelBindings>(
          ctx_, rl_, std::vector<BufferRange>{{&cube}, {&restored}, {&irf_buffer_}, {&t.work}, {&status_}}));
      p.update = 0;  // flat start
      rec.dispatch_items(rl_, b, p, bins);
      rec.barrier();
      for (int it = 0; it < settings_.rl.iterations; ++it) {
        p.update = 1;
        rec.dispatch_items(rl_, b, p, bins);
        rec.barrier();
        p.update = 2;
        p.learned_noise = it + 1 == settings_.rl.iterations ? 1 : 0;  // last: write the result
        rec.dispatch_items(rl_, b, p, bins);
        rec.barrier();
      }
    }
    rec.barrier();
  }
  rec.mark(std::string("deconvolution.") + deconv_method_name(settings_.method));
}

RestorationResult GpuRestoration::collect(double seconds) const {
  RestorationResult r;
  r.windows = windows_;
  r.window_chosen_by = chosen_by_;
  r.notes = notes_;
  r.pixels.assign(pixels_, {});
  r.window_restored.assign(windows_.size() * pixels_, 0);
  std::vector<std::uint32_t> words(status_.bytes() / 4);
  status_.download(words.data(), status_.bytes());
  auto as_float = [](std::uint32_t bits) {
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  };
  const bool sbl = settings_.method == DeconvMethod::Sbl;
  const int rl_iterations = settings_.method == DeconvMethod::RichardsonLucy ? settings_.rl.iterations : 0;
  for (std::size_t p = 0; p < pixels_; ++p) {
    PixelRestoration& st = r.pixels[p];
    double strongest = -1;
    for (std::size_t k = 0; k < windows_.size(); ++k) {
      const std::uint32_t* w = words.data() + (k * pixels_ + p) * shaders::kRestorationStatusWords;
      st.background = as_float(w[4]);
      const auto state = static_cast<PixelState>(w[0]);
      const int iterations = sbl ? static_cast<int>(w[1]) : state == PixelState::Empty ? 0 : rl_iterations;
      add_window_status(st, state, iterations, sbl ? static_cast<int>(w[2]) : 0, sbl ? as_float(w[3]) : 0.0f,
                        as_float(w[5]), strongest);
      if (state != PixelState::Empty) r.window_restored[k * pixels_ + p] = 1;
      if (w[7] != 0) st.echo_from_neighbourhood = true;
      if (sbl && state != PixelState::Empty && (w[8] & shaders::kStarvedWindow) != 0) st.starved = true;
    }
  }
  summarise_restoration(r, seconds, 1.0);
  return r;
}

}  // namespace nlos::gpu
