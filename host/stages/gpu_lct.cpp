#include "stages/gpu_lct.hpp"

#include <cmath>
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
      filter_(make_kernel(ctx, Shader::LctFilter, 2 * kChunks, sizeof(shaders::ChunkedCountPush))),
      unpad_(make_kernel(ctx, Shader::LctUnpad, kChunks + 4, sizeof(shaders::LctGridPush))) {}

std::size_t GpuLightConeTransform::device_bytes(const VulkanContext& ctx, const ConfocalGeometry& g) {
  const FftShape s = choose_shape(ctx, g);
  return 2 * s.buffer_bytes() + 16 * static_cast<std::size_t>(g.nt) * 4;
}

std::size_t GpuLightConeTransform::largest_array(const VulkanContext& ctx, const ConfocalGeometry& g) {
  return choose_shape(ctx, g).buffer_bytes();
}

void GpuLightConeTransform::prepare(const ConfocalGeometry& g, const LctSettings& s) {
  if (!(s.snr > 0) && !s.backprojection) throw InputError("--snr must be > 0");
  geometry_ = g;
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
  filter_bindings_ = std::make_unique<KernelBindings>(ctx_, filter_, concat(work_.bindings(), filter_spectrum_.bindings()));
  KernelBindings wiener_bindings(ctx_, wiener_, filter_spectrum_.bindings());
  const auto chunk_floats = static_cast<std::uint32_t>(filter_spectrum_.chunk_bytes() / 4);
  CommandRecorder rec(ctx_);
  rec.barrier();
  plan_->record_forward(rec, filter_spectrum_);
  rec.barrier();
  const std::size_t count = shape_.buffer_bytes() / 8;
  rec.dispatch_items(wiener_, wiener_bindings,
                     shaders::WienerPush{static_cast<std::uint32_t>(count),
                                         s.backprojection ? -1.0f : static_cast<float>(1.0 / s.snr), chunk_floats, 0},
                     count);
  rec.submit_and_wait();
}

void GpuLightConeTransform::record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& volume) {
  const ConfocalGeometry& g = geometry_;
  const std::size_t voxels = static_cast<std::size_t>(g.n) * g.n * g.nt;
  if (!plan_) throw DeviceError("GPU LCT recorded before prepare()");
  if (cube.bytes() < voxels * 4 || volume.bytes() < voxels * 4)
    throw DeviceError("GPU LCT: cube or volume buffer smaller than the prepared geometry");
  const auto chunk_floats = static_cast<std::uint32_t>(work_.chunk_bytes() / 4);
  const shaders::LctGridPush grid{static_cast<std::uint32_t>(g.n), static_cast<std::uint32_t>(g.nt),
                                  static_cast<std::uint32_t>(shape_.floats_per_line()), chunk_floats,
                                  shape_.real_to_complex ? 1u : 2u, 0, 0, 0};
  const std::vector<BufferRange> ops{{&row_start_}, {&cols_}, {&values_}};
  const std::vector<BufferRange> t_ops{{&t_row_start_}, {&t_cols_}, {&t_values_}};
  const KernelBindings& pad = rec.hold(std::make_unique<KernelBindings>(
      ctx_, pad_, concat(std::vector<BufferRange>{{&cube}}, ops, work_.bindings())));
  const KernelBindings& unpad = rec.hold(std::make_unique<KernelBindings>(
      ctx_, unpad_, concat(work_.bindings(), t_ops, std::vector<BufferRange>{{&volume}})));

  rec.mark("");  // starts the clock of this stage
  work_.fill_zero(rec);
  rec.barrier();
  rec.dispatch_items(pad_, pad, grid, voxels);
  rec.barrier();
  rec.mark("lct.weight_resample_pad");
  plan_->record_forward(rec, work_);
  rec.barrier();
  rec.mark("lct.fft_forward");
  const std::size_t count = shape_.buffer_bytes() / 8;
  rec.dispatch_items(filter_, *filter_bindings_,
                     shaders::ChunkedCountPush{static_cast<std::uint32_t>(count), chunk_floats, 0, 0}, count);
  rec.barrier();
  rec.mark("lct.filter");
  plan_->record_inverse(rec, work_);
  rec.barrier();
  rec.mark("lct.fft_inverse");
  rec.dispatch_items(unpad_, unpad, grid, voxels);
  rec.barrier();
  rec.mark("lct.unpad_resample_clamp");
}

}  // namespace nlos::gpu
