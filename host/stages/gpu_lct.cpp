#include "stages/gpu_lct.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "commands.hpp"
#include "context.hpp"
#include "core/errors.hpp"
#include "push_constants.hpp"
#include "recon/lct_psf.hpp"
#include "recon/padded_volume.hpp"
#include "shader_library.hpp"
#include "stages/kernels.hpp"
#include "vk_error.hpp"

namespace nlos::gpu {
namespace {

using shaders::Shader;
constexpr int kChunks = SplitBuffer::kMaxChunks;
// --snr auto: the most Wiener candidates lct_gcv_sums.comp and lct_gcv_choose.comp hold, and
// the most groups of sums (lavapipe ends an invocation after 65535 loop iterations, and
// lct_gcv_choose.comp loops over the groups).
constexpr std::uint32_t kMaxCandidates = 64;
constexpr std::size_t kGcvMaxGroups = 16384;

template <typename... Lists>
std::vector<BufferRange> concat(Lists... lists) {
  std::vector<BufferRange> out;
  (out.insert(out.end(), lists.begin(), lists.end()), ...);
  return out;
}

FftShape lct_fft_shape(const ConfocalGeometry& g, bool real_to_complex = true) {
  return FftShape{2 * g.n, 2 * g.n, 2 * g.nt, real_to_complex};
}

// Real-to-complex halves the grid, but VkFFT 1.2.26 computed wrong real-to-complex transforms
// on multi-buffer grids here (measured: relative error ~3 against the CPU, while its complex
// transforms on the same split buffers are exact), so a grid that needs several bindings even
// at half size is transformed complex-to-complex.
FftShape choose_shape(const VulkanContext& ctx, const ConfocalGeometry& g) {
  const FftShape half = lct_fft_shape(g, true);
  return SplitBuffer::chunks_needed(ctx, half.buffer_bytes()) == 1 ? half : lct_fft_shape(g, false);
}

// Uploads a resampling operator's rows; values are multiplied by `column_weight` (may be empty).
void upload_operator(VulkanContext& ctx, const ResamplingOperator& op, const std::vector<double>& column_weight,
                     DeviceBuffer& row_start, DeviceBuffer& cols, DeviceBuffer& values, const std::string& what) {
  std::vector<std::uint32_t> rs(op.row_start().begin(), op.row_start().end());
  std::vector<std::uint32_t> cs(op.cols().begin(), op.cols().end());
  std::vector<float> vs(op.values().size());
  for (std::size_t k = 0; k < vs.size(); ++k)
    vs[k] = static_cast<float>(op.values()[k] * (column_weight.empty() ? 1.0 : column_weight[op.cols()[k]]));
  row_start = DeviceBuffer(ctx, rs.size() * 4, what + " rows");
  cols = DeviceBuffer(ctx, cs.size() * 4, what + " columns");
  values = DeviceBuffer(ctx, vs.size() * 4, what + " values");
  row_start.upload(rs.data(), rs.size() * 4);
  cols.upload(cs.data(), cs.size() * 4);
  values.upload(vs.data(), vs.size() * 4);
}

}  // namespace

GpuLightConeTransform::GpuLightConeTransform(VulkanContext& ctx)
    : ctx_(ctx),
      pad_(make_kernel(ctx, Shader::LctPad, 4 + kChunks, sizeof(shaders::LctGridPush))),
      wiener_(make_kernel(ctx, Shader::LctWiener, kChunks, sizeof(shaders::WienerPush))),
      filter_(make_kernel(ctx, Shader::LctFilter, 2 * kChunks + 1, sizeof(shaders::LctFilterPush))),
      // 64 invocations: lct_gcv_sums.comp stages 64 candidates x 64 invocations in 16 KiB.
      gcv_sums_(make_kernel(ctx, Shader::LctGcvSums, 2 * kChunks + 1, sizeof(shaders::GcvSumsPush), 64)),
      gcv_choose_(make_kernel(ctx, Shader::LctGcvChoose, 2, sizeof(shaders::GcvChoosePush))),
      unpad_(make_kernel(ctx, Shader::LctUnpad, kChunks + 4, sizeof(shaders::LctGridPush))) {}

std::size_t GpuLightConeTransform::device_bytes(const VulkanContext& ctx, const ConfocalGeometry& g) {
  const FftShape s = choose_shape(ctx, g);
  // Work grid, filter, operators, and the GCV group sums of --snr auto (two per candidate and group).
  return 2 * s.buffer_bytes() + 16 * static_cast<std::size_t>(g.nt) * 4 + kGcvMaxGroups * kMaxCandidates * 2 * 4;
}

std::size_t GpuLightConeTransform::largest_array(const VulkanContext& ctx, const ConfocalGeometry& g) {
  return choose_shape(ctx, g).buffer_bytes();
}

void GpuLightConeTransform::prepare(const ConfocalGeometry& g, const LctSettings& s) {
  if (!(s.snr > 0) && !s.backprojection && !s.snr_by_gcv) throw InputError("--snr must be > 0");
  if (s.snr_by_gcv && s.backprojection) throw InputError("--snr auto chooses a Wiener constant: not with --backprojection");
  geometry_ = g;
  snr_by_gcv_ = s.snr_by_gcv;
  snr_floor_ = s.snr_floor;
  shape_ = choose_shape(ctx_, g);
  work_ = SplitBuffer(ctx_, shape_.buffer_bytes(), "the LCT work grid");
  filter_spectrum_ = SplitBuffer(ctx_, shape_.buffer_bytes(), "the LCT filter spectrum");
  if (!plan_ || !plan_->fits(shape_, work_))
    plan_ = std::make_unique<FftPlan>(ctx_, shape_, work_.chunk_count(), work_.chunk_bytes());

  const int m = g.nt;
  const ResamplingOperator mtx(m);
  std::vector<double> weight(m);
  const int power = s.falloff == Falloff::Diffuse ? 4 : 2;
  for (int t = 0; t < m; ++t) weight[t] = std::pow(normalised_time(t, m), power);
  upload_operator(ctx_, mtx, weight, row_start_, cols_, values_, "the LCT resampling operator");
  upload_operator(ctx_, mtx.transposed(), {}, t_row_start_, t_cols_, t_values_, "the LCT inverse resampling operator");

  // The PSF in the grid's layout, transformed and turned into the filter on the device.
  const std::size_t line = shape_.floats_per_line(), nx = 2 * static_cast<std::size_t>(g.n);
  const std::size_t x_stride = shape_.real_to_complex ? 1 : 2;
  std::vector<float> psf(shape_.buffer_bytes() / sizeof(float), 0.0f);
  visit_lct_psf(g.n, m, g.wall_half_width_m / g.range_m(), [&](int z, int y, int x, double v) {
    psf[(static_cast<std::size_t>(z) * nx + y) * line + x * x_stride] = static_cast<float>(v);
  });
  filter_spectrum_.upload(psf.data(), shape_.buffer_bytes());
  prepare_gcv();
  filter_bindings_ = std::make_unique<KernelBindings>(
      ctx_, filter_, concat(work_.bindings(), filter_spectrum_.bindings(), std::vector<BufferRange>{{&gcv_choice_}}));
  KernelBindings wiener_bindings(ctx_, wiener_, filter_spectrum_.bindings());
  const auto chunk_floats = static_cast<std::uint32_t>(filter_spectrum_.chunk_bytes() / 4);
  CommandRecorder rec(ctx_);
  rec.barrier();
  plan_->record_forward(rec, filter_spectrum_);
  rec.barrier();
  if (snr_by_gcv_) {  // the cache keeps H: each run forms its filter with its own constant
    rec.submit_and_wait();
    return;
  }
  const std::size_t count = shape_.buffer_bytes() / 8;
  rec.dispatch_items(wiener_, wiener_bindings,
                     shaders::WienerPush{static_cast<std::uint32_t>(count),
                                         s.backprojection ? -1.0f : static_cast<float>(1.0 / s.snr), chunk_floats, 0},
                     count);
  rec.submit_and_wait();
}

shaders::LctGridPush GpuLightConeTransform::grid_push() const {
  return {static_cast<std::uint32_t>(geometry_.n), static_cast<std::uint32_t>(geometry_.nt),
          static_cast<std::uint32_t>(shape_.floats_per_line()), static_cast<std::uint32_t>(work_.chunk_bytes() / 4),
          shape_.real_to_complex ? 1u : 2u, 0, 0, 0};
}

void GpuLightConeTransform::prepare_gcv_source() {
  if (!plan_) throw DeviceError("GPU LCT: prepare_gcv_source() before prepare()");
  if (!source_plan_ || !source_plan_->fits(shape_, work_))
    source_plan_ = std::make_unique<FftPlan>(ctx_, shape_, work_.chunk_count(), work_.chunk_bytes());
}

void GpuLightConeTransform::record_spectrum(CommandRecorder& rec, const FftPlan& plan, const DeviceBuffer& cube,
                                            bool marks) {
  const ConfocalGeometry& g = geometry_;
  const std::size_t voxels = static_cast<std::size_t>(g.n) * g.n * g.nt;
  if (cube.bytes() < voxels * 4) throw DeviceError("GPU LCT: cube buffer smaller than the prepared geometry");
  const std::vector<BufferRange> ops{{&row_start_}, {&cols_}, {&values_}};
  const KernelBindings& pad = rec.hold(std::make_unique<KernelBindings>(
      ctx_, pad_, concat(std::vector<BufferRange>{{&cube}}, ops, work_.bindings())));
  work_.fill_zero(rec);
  rec.barrier();
  rec.dispatch_items(pad_, pad, grid_push(), voxels);
  rec.barrier();
  if (marks) rec.mark("lct.weight_resample_pad");
  plan.record_forward(rec, work_);
  rec.barrier();
  if (marks) rec.mark("lct.fft_forward");
}

void GpuLightConeTransform::record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& volume,
                                   const DeviceBuffer* gcv_source) {
  const ConfocalGeometry& g = geometry_;
  const std::size_t voxels = static_cast<std::size_t>(g.n) * g.n * g.nt;
  if (!plan_) throw DeviceError("GPU LCT recorded before prepare()");
  if (cube.bytes() < voxels * 4 || volume.bytes() < voxels * 4)
    throw DeviceError("GPU LCT: cube or volume buffer smaller than the prepared geometry");
  const auto chunk_floats = static_cast<std::uint32_t>(work_.chunk_bytes() / 4);
  const std::vector<BufferRange> t_ops{{&t_row_start_}, {&t_cols_}, {&t_values_}};
  const KernelBindings& unpad = rec.hold(std::make_unique<KernelBindings>(
      ctx_, unpad_, concat(work_.bindings(), t_ops, std::vector<BufferRange>{{&volume}})));

  rec.mark("");  // starts the clock of this stage
  const bool choose_from_source = snr_by_gcv_ && gcv_source;
  if (choose_from_source) {
    if (!source_plan_ || !source_plan_->fits(shape_, work_))
      throw DeviceError("GPU LCT: a GCV source recorded before prepare_gcv_source()");
    record_spectrum(rec, *source_plan_, *gcv_source, false);
    record_gcv(rec, chunk_floats);
    rec.mark("lct.choose_snr");
  }
  record_spectrum(rec, *plan_, cube, true);
  const std::size_t count = shape_.buffer_bytes() / 8;
  if (snr_by_gcv_ && !choose_from_source) {
    record_gcv(rec, chunk_floats);
    rec.mark("lct.choose_snr");
  }
  rec.dispatch_items(filter_, *filter_bindings_,
                     shaders::LctFilterPush{static_cast<std::uint32_t>(count), chunk_floats, snr_by_gcv_ ? 1u : 0u, 0},
                     count);
  rec.barrier();
  rec.mark("lct.filter");
  plan_->record_inverse(rec, work_);
  rec.barrier();
  rec.mark("lct.fft_inverse");
  rec.dispatch_items(unpad_, unpad, grid_push(), voxels);
  rec.barrier();
  rec.mark("lct.unpad_resample_clamp");
}

namespace {

// The candidates as the shaders generate them: 2^(first + k * step).
struct CandidateLadder {
  float first_log2, step_log2;
  std::uint32_t count;
};
CandidateLadder candidate_ladder() {
  const std::vector<double>& c = gcv_snr_candidates();
  return {static_cast<float>(std::log2(c.front())), static_cast<float>(std::log2(c[1] / c[0])),
          static_cast<std::uint32_t>(c.size())};
}
}  // namespace

void GpuLightConeTransform::prepare_gcv() {
  const CandidateLadder ladder = candidate_ladder();
  if (ladder.count > kMaxCandidates || ladder.count > gcv_choose_.workgroup_size())
    throw DeviceError("GCV: more Wiener candidates than lct_gcv_choose.comp holds");
  gcv_choice_ = DeviceBuffer(ctx_, (2 + ladder.count) * sizeof(float), "the LCT Wiener choice");
  gcv_sums_bindings_.reset();
  gcv_choose_bindings_.reset();
  if (!snr_by_gcv_) return;
  // Groups of at least 64 values per invocation, and at most kGcvMaxGroups of them; within
  // lavapipe's loop budget, lct_gcv_sums.comp loops over its values times the candidates.
  constexpr std::size_t kLoopBudget = 60000;
  const std::size_t count = shape_.buffer_bytes() / 8, size = gcv_sums_.workgroup_size();
  const std::size_t per_group = std::max<std::size_t>(64 * size, (count + kGcvMaxGroups - 1) / kGcvMaxGroups);
  gcv_items_per_group_ = static_cast<std::uint32_t>((per_group + size - 1) / size * size);
  gcv_groups_ = static_cast<std::uint32_t>((count + gcv_items_per_group_ - 1) / gcv_items_per_group_);
  if (gcv_items_per_group_ / size * ladder.count + 4 * ladder.count + 2 * size > kLoopBudget)
    throw DeviceLimitError("--snr auto: the LCT spectrum of " + std::to_string(count) +
                           " values is too large for the device's GCV kernels; give --snr");
  gcv_partials_ = DeviceBuffer(ctx_, std::size_t{2} * ladder.count * gcv_groups_ * sizeof(float), "the GCV group sums");
  gcv_sums_bindings_ = std::make_unique<KernelBindings>(
      ctx_, gcv_sums_, concat(work_.bindings(), filter_spectrum_.bindings(), std::vector<BufferRange>{{&gcv_partials_}}));
  gcv_choose_bindings_ =
      std::make_unique<KernelBindings>(ctx_, gcv_choose_, std::vector<BufferRange>{{&gcv_partials_}, {&gcv_choice_}});
}

void GpuLightConeTransform::record_gcv(CommandRecorder& rec, std::uint32_t chunk_floats) const {
  const CandidateLadder ladder = candidate_ladder();
  const auto count = static_cast<std::uint32_t>(shape_.buffer_bytes() / 8);
  rec.dispatch(gcv_sums_, *gcv_sums_bindings_,
               shaders::GcvSumsPush{count, chunk_floats, gcv_items_per_group_,
                                    static_cast<std::uint32_t>(shape_.complex_per_line()),
                                    shape_.real_to_complex ? static_cast<std::uint32_t>(shape_.nx) : 0u,
                                    ladder.first_log2, ladder.step_log2, ladder.count},
               gcv_groups_);
  rec.barrier();
  const double full_spectrum = static_cast<double>(shape_.nx) * shape_.ny * shape_.nz;
  rec.dispatch(gcv_choose_, *gcv_choose_bindings_,
               shaders::GcvChoosePush{ladder.count, gcv_groups_, static_cast<float>(full_spectrum), ladder.first_log2,
                                      ladder.step_log2,
                                      snr_floor_ > 0 ? static_cast<float>(1.0 / snr_floor_)
                                                     : std::numeric_limits<float>::infinity(),
                                      0, 0},
               1);
  rec.barrier();
}

WienerGcv GpuLightConeTransform::wiener_choice() const {
  if (!snr_by_gcv_) throw DeviceError("GPU LCT: no Wiener constant was chosen (prepared with a fixed one)");
  const std::vector<double>& candidates = gcv_snr_candidates();
  std::vector<float> choice(2 + candidates.size());
  gcv_choice_.download(choice.data(), choice.size() * sizeof(float));
  WienerGcv out;
  out.snr = candidates;
  out.score.assign(choice.begin() + 2, choice.end());
  out.best = static_cast<std::size_t>(choice[1]);
  out.floor_snr = snr_floor_;
  if (out.best >= candidates.size()) throw DeviceError("GPU LCT: the Wiener choice came back out of range");
  return out;
}

}  // namespace nlos::gpu
