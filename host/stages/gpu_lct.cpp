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

FftShape lct_fft_shape(const ConfocalGeometry& g) { return FftShape{2 * g.n, 2 * g.n, 2 * g.nt, true}; }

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
      pad_(make_kernel(ctx, Shader::LctPad, 5, sizeof(shaders::LctGridPush))),
      wiener_(make_kernel(ctx, Shader::LctWiener, 1, sizeof(shaders::WienerPush))),
      filter_(make_kernel(ctx, Shader::LctFilter, 2, sizeof(shaders::ElementCountPush))),
      unpad_(make_kernel(ctx, Shader::LctUnpad, 5, sizeof(shaders::LctGridPush))) {}

std::size_t GpuLightConeTransform::device_bytes(const ConfocalGeometry& g) {
  const FftShape s = lct_fft_shape(g);
  return 2 * s.buffer_bytes() + 16 * static_cast<std::size_t>(g.nt) * 4;
}

std::size_t GpuLightConeTransform::largest_binding(const ConfocalGeometry& g) { return lct_fft_shape(g).buffer_bytes(); }

void GpuLightConeTransform::prepare(const ConfocalGeometry& g, const LctSettings& s) {
  if (!(s.snr > 0) && !s.backprojection) throw InputError("--snr must be > 0");
  geometry_ = g;
  shape_ = lct_fft_shape(g);
  check_bindable(ctx_, shape_.buffer_bytes(), "the LCT work grid");
  work_ = DeviceBuffer(ctx_, shape_.buffer_bytes(), "the LCT work grid");
  filter_spectrum_ = DeviceBuffer(ctx_, shape_.buffer_bytes(), "the LCT filter spectrum");
  if (!plan_ || !(plan_->shape() == shape_)) plan_ = std::make_unique<FftPlan>(ctx_, shape_);

  const int m = g.nt;
  const ResamplingOperator mtx(m);
  std::vector<double> weight(m);
  const int power = s.falloff == Falloff::Diffuse ? 4 : 2;
  for (int t = 0; t < m; ++t) weight[t] = std::pow(normalised_time(t, m), power);
  upload_operator(ctx_, mtx, weight, row_start_, cols_, values_, "the LCT resampling operator");
  upload_operator(ctx_, mtx.transposed(), {}, t_row_start_, t_cols_, t_values_, "the LCT inverse resampling operator");

  // The PSF in the padded real layout, transformed and turned into the filter on the device.
  const std::size_t line = shape_.floats_per_line(), nx = 2 * static_cast<std::size_t>(g.n);
  std::vector<float> psf(shape_.buffer_bytes() / sizeof(float), 0.0f);
  visit_lct_psf(g.n, m, g.wall_half_width_m / g.range_m(), [&](int z, int y, int x, double v) {
    psf[(static_cast<std::size_t>(z) * nx + y) * line + x] = static_cast<float>(v);
  });
  filter_spectrum_.upload(psf.data(), shape_.buffer_bytes());
  filter_bindings_ = std::make_unique<KernelBindings>(ctx_, filter_, std::vector<BufferRange>{{&work_}, {&filter_spectrum_}});
  KernelBindings wiener_bindings(ctx_, wiener_, {{&filter_spectrum_}});
  CommandRecorder rec(ctx_);
  rec.barrier();
  plan_->record_forward(rec, filter_spectrum_);
  rec.barrier();
  const std::size_t count = shape_.buffer_bytes() / 8;
  rec.dispatch_items(wiener_, wiener_bindings,
                     shaders::WienerPush{static_cast<std::uint32_t>(count),
                                         s.backprojection ? -1.0f : static_cast<float>(1.0 / s.snr), 0, 0},
                     count);
  rec.submit_and_wait();
}

void GpuLightConeTransform::record(CommandRecorder& rec, const DeviceBuffer& cube, const DeviceBuffer& volume) {
  const ConfocalGeometry& g = geometry_;
  const std::size_t voxels = static_cast<std::size_t>(g.n) * g.n * g.nt;
  if (!plan_) throw DeviceError("GPU LCT recorded before prepare()");
  if (cube.bytes() < voxels * 4 || volume.bytes() < voxels * 4)
    throw DeviceError("GPU LCT: cube or volume buffer smaller than the prepared geometry");
  const shaders::LctGridPush grid{static_cast<std::uint32_t>(g.n), static_cast<std::uint32_t>(g.nt),
                                  static_cast<std::uint32_t>(shape_.floats_per_line()), 0};
  const KernelBindings& pad = rec.hold(std::make_unique<KernelBindings>(
      ctx_, pad_, std::vector<BufferRange>{{&cube}, {&row_start_}, {&cols_}, {&values_}, {&work_}}));
  const KernelBindings& unpad = rec.hold(std::make_unique<KernelBindings>(
      ctx_, unpad_, std::vector<BufferRange>{{&work_}, {&t_row_start_}, {&t_cols_}, {&t_values_}, {&volume}}));

  rec.mark("");  // starts the clock of this stage
  rec.fill_zero(work_.handle(), work_.bytes());
  rec.barrier();
  rec.dispatch_items(pad_, pad, grid, voxels);
  rec.barrier();
  rec.mark("lct.weight_resample_pad");
  plan_->record_forward(rec, work_);
  rec.barrier();
  rec.mark("lct.fft_forward");
  const std::size_t count = shape_.buffer_bytes() / 8;
  rec.dispatch_items(filter_, *filter_bindings_, shaders::ElementCountPush{static_cast<std::uint32_t>(count), 0, 0, 0},
                     count);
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
