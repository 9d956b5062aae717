#include "stages/gpu_restoration.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <complex>
#include <cstring>

#include "commands.hpp"
#include "context.hpp"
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

}  // namespace

struct GpuRestoration::WindowTables {
  DeviceBuffer tau;     // pixels x T: background-subtracted window
  DeviceBuffer work;    // Richardson-Lucy: y and ratio, pixels x 2T
  DeviceBuffer filter;  // Tikhonov: the filter's impulse response
  int filter_length = 0;
};

bool GpuRestoration::supports(DeconvMethod m) { return m == DeconvMethod::RichardsonLucy || m == DeconvMethod::Tikhonov; }

GpuRestoration::GpuRestoration(VulkanContext& ctx)
    : ctx_(ctx),
      facts_(make_kernel(ctx, Shader::RestoreFacts, 4, sizeof(shaders::RestorationPush))),
      rl_(make_kernel(ctx, Shader::RlDeconvolve, 5, sizeof(shaders::RestorationPush))),
      tikhonov_(make_kernel(ctx, Shader::TikhonovDeconvolve, 4, sizeof(shaders::RestorationPush))) {}

GpuRestoration::~GpuRestoration() = default;

void GpuRestoration::prepare(const TransientCube& cube, int first_valid_bin, const PreparedIrf& irf,
                             const RestorationSettings& s) {
  if (!supports(s.method)) throw DeviceError(std::string("no GPU restoration for ") + deconv_method_name(s.method));
  settings_ = s;
  irf_ = irf;
  nt_ = cube.nt;
  pixels_ = cube.pixel_count();
  windows_ = choose_windows(cube, first_valid_bin, irf, s, &chosen_by_);
  notes_.clear();
  for (const TemporalWindow& w : windows_)
    if (w.length < irf.length())
      notes_.push_back("window " + std::to_string(w.start) + ":" + std::to_string(w.length) +
                       " is shorter than the IRF (" + std::to_string(irf.length()) + " bins)");
  background_ = background_bins(windows_, first_valid_bin, cube.nt);
  if (!background_.valid) notes_.push_back("no room outside the windows to measure background: taken as 0");

  std::vector<float> h(irf.h.begin(), irf.h.end());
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
    t->filter = DeviceBuffer(ctx_, filter.size() * 4, "the Tikhonov filter");
    t->filter.upload(filter.data(), filter.size() * 4);
    tables_.push_back(std::move(t));
  }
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
    p.irf_length = static_cast<std::uint32_t>(irf_.length());
    p.irf_origin = static_cast<std::uint32_t>(irf_.origin);
    p.pixel_count = static_cast<std::uint32_t>(pixels_);
    p.nonnegative = settings_.nonnegative ? 1 : 0;
    p.status_offset = static_cast<std::uint32_t>(k * pixels_ * shaders::kRestorationStatusWords);
    p.empty_sigma = static_cast<float>(settings_.empty_sigma);
    p.param = static_cast<float>(t.filter_length);
    const KernelBindings& facts = rec.hold(std::make_unique<KernelBindings>(
        ctx_, facts_, std::vector<BufferRange>{{&cube}, {&restored}, {&t.tau}, {&status_}}));
    rec.dispatch_items(facts_, facts, p, pixels_);
    rec.barrier();
    const std::size_t bins = pixels_ * static_cast<std::size_t>(w.length);
    if (settings_.method == DeconvMethod::Tikhonov) {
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
  std::vector<std::uint32_t> words(status_.bytes() / 4);
  status_.download(words.data(), status_.bytes());
  auto as_float = [](std::uint32_t bits) {
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  };
  const int iterations = settings_.method == DeconvMethod::RichardsonLucy ? settings_.rl.iterations : 0;
  for (std::size_t p = 0; p < pixels_; ++p) {
    PixelRestoration& st = r.pixels[p];
    double strongest = -1;
    for (std::size_t k = 0; k < windows_.size(); ++k) {
      const std::uint32_t* w = words.data() + (k * pixels_ + p) * shaders::kRestorationStatusWords;
      st.background = as_float(w[4]);
      const auto state = static_cast<PixelState>(w[0]);
      add_window_status(st, state, state == PixelState::Empty ? 0 : iterations, 0, 0.0f, as_float(w[5]), strongest);
    }
  }
  summarise_restoration(r, seconds, 1.0);
  return r;
}

}  // namespace nlos::gpu
