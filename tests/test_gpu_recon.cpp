// GPU LCT and f-k against their CPU twins (the correctness oracle): seeded random cubes,
// FFT sizes with a prime factor above 13 (VkFFT's Bluestein path), both weightings and
// back-projection, and the measured data_s_u through the whole pipeline. Tolerance: relative
// L2 (||gpu - cpu|| / ||cpu||) <= 1e-5, float32 on the device against double on the host.
#include <map>
#include <memory>
#include <random>

#include "commands.hpp"
#include "core/errors.hpp"
#include "deconv/convolution_model.hpp"
#include "deconv/restoration.hpp"
#include "gpu_test_support.hpp"
#include "metrics/metrics.hpp"
#include "pipeline/reconstruction.hpp"
#include "sim/capture_simulator.hpp"
#include "sim/scene.hpp"
#include "stages/gpu_irf_convolution.hpp"
#include "split_buffer.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

constexpr double kVolumeTolerance = 1e-5;

TransientCube random_cube(int n, int m, unsigned seed) {
  TransientCube cube(n, n, m, 32e-12, 0.4);
  std::mt19937 rng(seed);
  std::poisson_distribution<int> background(0.5);
  std::uniform_int_distribution<int> where(m / 4, m - 1);
  for (float& c : cube.counts) c = static_cast<float>(background(rng));
  // A few bright returns so that the volume has structure, not only noise.
  for (int ix = 0; ix < n; ++ix)
    for (int iy = 0; iy < n; ++iy) {
      const int t = where(rng);
      cube.at(ix, iy, t) += 40.0f;
    }
  return cube;
}

std::vector<double> as_double(const Volume& v) { return {v.data.begin(), v.data.end()}; }

struct LctCase {
  int n, m;
  Falloff falloff;
  bool backprojection;
  const char* label;
};

class GpuLct : public test::GpuTest, public ::testing::WithParamInterface<LctCase> {};

TEST_P(GpuLct, MatchesTheCpuReference) {
  const LctCase& c = GetParam();
  const TransientCube cube = random_cube(c.n, c.m, 7u + c.n + c.m);
  LctSettings s;
  s.falloff = c.falloff;
  s.snr = c.falloff == Falloff::Diffuse ? 0.08 : 0.8;
  s.backprojection = c.backprojection;
  CpuBackend cpu;
  const Volume ref = cpu.lct(cube, s, nullptr);
  const Volume got = gpu().lct(cube, s, nullptr);
  ASSERT_EQ(got.data.size(), ref.data.size());
  EXPECT_EQ(got.nz, ref.nz);
  EXPECT_DOUBLE_EQ(got.voxel_z_m, ref.voxel_z_m);
  EXPECT_LE(relative_l2(got.data, as_double(ref)), kVolumeTolerance);
}

INSTANTIATE_TEST_SUITE_P(Cases, GpuLct,
                         ::testing::Values(LctCase{16, 64, Falloff::Retroreflective, false, "Pow2Retro"},
                                           LctCase{16, 64, Falloff::Diffuse, false, "Pow2Diffuse"},
                                           LctCase{12, 34, Falloff::Retroreflective, false, "Prime17Bluestein"},
                                           LctCase{10, 46, Falloff::Diffuse, false, "Prime23Bluestein"},
                                           LctCase{16, 48, Falloff::Retroreflective, true, "Backprojection"},
                                           LctCase{17, 37, Falloff::Retroreflective, false, "OddScanPrimes17And37"}),
                         [](const auto& info) { return std::string(info.param.label); });

// LCT choosing its Wiener constant by GCV on the device (lct_gcv_sums and lct_gcv_choose, then
// the filter formed from H with the choice) against the CPU twin: the same choice, every
// candidate's score within kScoreTolerance (float sums over the spectrum against double: the
// neighbouring candidates' scores differ by percents), and the volume within kVolumeTolerance.
constexpr double kScoreTolerance = 1e-3;

void expect_same_wiener_choice(ReconstructionBackend& device, const TransientCube& cube, Falloff falloff,
                               const std::string& label, double snr_floor = 0) {
  LctSettings s;
  s.falloff = falloff;
  s.snr_by_gcv = true;
  s.snr_floor = snr_floor;
  const ReconstructionOutputs ref = CpuBackend().reconstruct(cube, nullptr, nullptr, true, s, OutputRequest{}, nullptr);
  const ReconstructionOutputs got = device.reconstruct(cube, nullptr, nullptr, true, s, OutputRequest{}, nullptr);
  ASSERT_TRUE(ref.wiener_gcv && got.wiener_gcv) << label;
  EXPECT_EQ(got.wiener_gcv->best, ref.wiener_gcv->best) << label;
  ASSERT_EQ(got.wiener_gcv->score.size(), ref.wiener_gcv->score.size()) << label;
  for (std::size_t k = 0; k < ref.wiener_gcv->score.size(); ++k)
    EXPECT_NEAR(got.wiener_gcv->score[k] / ref.wiener_gcv->score[k], 1.0, kScoreTolerance) << label << " candidate " << k;
  EXPECT_EQ(got.wiener_gcv->raised_to_floor(), ref.wiener_gcv->raised_to_floor()) << label;
  EXPECT_EQ(got.wiener_gcv->chosen_snr(), ref.wiener_gcv->chosen_snr()) << label;
  EXPECT_LE(relative_l2(got.volume.data, as_double(ref.volume)), kVolumeTolerance) << label;
}

class GpuLctWienerChoice : public test::GpuTest {};

// A real-to-complex half spectrum (each mirrored column counted twice) and a Bluestein size.
TEST_F(GpuLctWienerChoice, MatchesTheCpuChoiceScoresAndVolume) {
  expect_same_wiener_choice(gpu(), random_cube(16, 64, 29u), Falloff::Retroreflective, "16x64 retro");
  expect_same_wiener_choice(gpu(), random_cube(12, 34, 31u), Falloff::Diffuse, "12x34 diffuse (Bluestein)");
}

// LctSettings::snr_floor (the default behind a restoration): lct_gcv_choose raises a choice
// below the floor to it on the device as WienerGcv::chosen_snr does on the CPU, and leaves one
// above it alone; the floors are set from the CPU's own choice, a factor of 8 either side.
TEST_F(GpuLctWienerChoice, AChoiceBelowTheFloorIsRaisedToItAsOnTheCpu) {
  const TransientCube cube = random_cube(16, 64, 29u);
  LctSettings s;
  s.falloff = Falloff::Retroreflective;
  s.snr_by_gcv = true;
  const double free_choice =
      CpuBackend().reconstruct(cube, nullptr, nullptr, true, s, OutputRequest{}, nullptr).wiener_gcv->chosen_snr();
  for (const double floor : {8 * free_choice, free_choice / 8}) {
    expect_same_wiener_choice(gpu(), cube, Falloff::Retroreflective, "floor " + std::to_string(floor), floor);
    s.snr_floor = floor;
    const auto got = gpu().reconstruct(cube, nullptr, nullptr, true, s, OutputRequest{}, nullptr);
    EXPECT_EQ(got.wiener_gcv->raised_to_floor(), floor > free_choice) << floor;
  }
}

// irf_convolve.comp against convolve_cube_with_irf: every bin within 1e-6 of the cube's
// largest count (float32 sums of up to a few hundred taps against double).
TEST_F(GpuLctWienerChoice, TheIrfConvolutionMatchesTheCpu) {
  const TransientCube cube = random_cube(8, 96, 37u);
  for (const char* spec : {"gauss:500", "emg:100,400"}) {
    const PreparedIrf irf = prepare_irf(load_irf(spec), cube.bin_width_s);
    const TransientCube ref = convolve_cube_with_irf(cube, irf);
    gpu::VulkanContext& ctx = gpu().context();
    const std::size_t bytes = cube.counts.size() * sizeof(float);
    gpu::DeviceBuffer in(ctx, bytes, "test cube"), out(ctx, bytes, "test convolved cube");
    in.upload(cube.counts.data(), bytes);
    gpu::GpuIrfConvolution stage(ctx);
    stage.prepare(irf);
    gpu::CommandRecorder rec(ctx);
    stage.record(rec, in, out, cube.pixel_count(), cube.nt);
    rec.submit_and_wait();
    std::vector<float> got(cube.counts.size());
    out.download(got.data(), bytes);
    const float largest = *std::max_element(ref.counts.begin(), ref.counts.end());
    double worst = 0;
    for (std::size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::abs(double(got[i]) - ref.counts[i]) / largest);
    EXPECT_LE(worst, 1e-6) << spec;
  }
}

// --snr auto behind a restoration on the device: GCV scores the restored cube convolved with
// the IRF (irf_convolve.comp, then the LCT scoring that spectrum with a second FFT plan and
// filtering the restored cube's) against CpuBackend's, Tikhonov restoring on the device (SBL
// restored on the CPU and reconstructed here is test_gpu_cli's). The same choice, the scores
// within kScoreTolerance, the volume within kVolumeTolerance, the convolution timed on the device.
TEST_F(GpuLctWienerChoice, BehindARestorationScoresItConvolvedWithTheIrfAsTheCpuDoes) {
  SimulationSettings sim_settings = paper_letter_settings();  // gauss:500
  sim_settings.scan.n = 16;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:K,depth=0.6,size=0.5"), sim_settings);
  LctSettings s;
  s.falloff = Falloff::Diffuse;
  s.snr_by_gcv = true;
  RestorationSettings rs;
  rs.method = DeconvMethod::Tikhonov;
  RestorationRequest request;
  request.irf = &sim.irf;
  request.settings = &rs;
  const ReconstructionOutputs ref = CpuBackend().reconstruct(sim.noisy, &request, nullptr, true, s, OutputRequest{}, nullptr);
  const ReconstructionOutputs got = gpu().reconstruct(sim.noisy, &request, nullptr, true, s, OutputRequest{}, nullptr);
  ASSERT_TRUE(ref.wiener_gcv && got.wiener_gcv);
  EXPECT_EQ(got.wiener_gcv->best, ref.wiener_gcv->best);
  for (std::size_t k = 0; k < ref.wiener_gcv->score.size(); ++k)
    EXPECT_NEAR(got.wiener_gcv->score[k] / ref.wiener_gcv->score[k], 1.0, kScoreTolerance) << "candidate " << k;
  EXPECT_LE(relative_l2(got.volume.data, as_double(ref.volume)), kVolumeTolerance);
  bool timed = false;
  for (const auto& [stage, seconds] : gpu().device_stage_seconds()) timed |= stage == "lct.reblur_for_gcv";
  EXPECT_TRUE(timed) << "the convolution ran on the device";
  EXPECT_EQ(gpu().report().dump().find("deconvolution_on_cpu"), std::string::npos) << "Tikhonov ran on the device";
}

struct FkCase {
  int n, m;
  const char* label;
};

class GpuFk : public test::GpuTest, public ::testing::WithParamInterface<FkCase> {};

TEST_P(GpuFk, MatchesTheCpuReference) {
  const FkCase& c = GetParam();
  const TransientCube cube = random_cube(c.n, c.m, 11u + c.n + c.m);
  CpuBackend cpu;
  const Volume ref = cpu.fk(cube, nullptr);
  const Volume got = gpu().fk(cube, nullptr);
  ASSERT_EQ(got.data.size(), ref.data.size());
  EXPECT_LE(relative_l2(got.data, as_double(ref)), kVolumeTolerance);
}

INSTANTIATE_TEST_SUITE_P(Cases, GpuFk,
                         ::testing::Values(FkCase{16, 64, "Pow2"}, FkCase{12, 34, "Prime17Bluestein"},
                                           FkCase{10, 38, "Prime19Bluestein"},
                                           FkCase{19, 29, "OddScanPrimes19And29"}),
                         [](const auto& info) { return std::string(info.param.label); });

// Work grids split over several storage bindings (and VkFFT buffers): a second backend whose
// per-binding limit is lowered to 96 KiB, so that small volumes take 3 to 8 chunks.
class GpuSplitBindings : public test::GpuTest {
 protected:
  static gpu::GpuBackend& backend_with_binding_limit(std::size_t bytes) {
    static std::map<std::size_t, std::unique_ptr<gpu::GpuBackend>> backends;
    auto& b = backends[bytes];
    if (!b) {
      gpu::ContextOptions o;
      o.validation = true;
      o.max_binding_bytes = bytes;
      b = std::make_unique<gpu::GpuBackend>(o);
    }
    return *b;
  }
  static gpu::GpuBackend& split_backend() { return backend_with_binding_limit(96 * 1024); }
  void TearDown() override {
    EXPECT_EQ(split_backend().context().validation_errors(), 0) << "Vulkan validation reported errors";
    test::GpuTest::TearDown();
  }
};

// f-k's forward transform is real-to-complex where its half spectrum fits one binding, while
// the complex grid Stolt writes may still be split: a 256 KiB limit puts the 12 x 40 case
// there (half spectrum 195 KiB, complex grid 360 KiB in 2 chunks).
TEST_F(GpuSplitBindings, FkWithAHalfSpectrumInOneBindingAndASplitComplexGrid) {
  gpu::GpuBackend& backend = backend_with_binding_limit(256 * 1024);
  const TransientCube cube = random_cube(12, 40, 43u);
  const Volume ref = CpuBackend().fk(cube, nullptr);
  const Volume got = backend.fk(cube, nullptr);
  EXPECT_LE(relative_l2(got.data, as_double(ref)), kVolumeTolerance);
  EXPECT_EQ(gpu::SplitBuffer::chunks_needed(backend.context(), 2 * 13 * 24 * 80 * 4), 1);
  EXPECT_EQ(gpu::SplitBuffer::chunks_needed(backend.context(), 8 * 24 * 24 * 80), 2);
  EXPECT_EQ(backend.context().validation_errors(), 0) << "Vulkan validation reported errors";
}

TEST_F(GpuSplitBindings, LctAndFkOnSplitGridsMatchTheCpu) {
  if (!split_backend().context().validation_enabled()) GTEST_SKIP();
  struct Case {
    int n, m;
  };
  for (Case c : {Case{12, 40}, Case{10, 34}}) {  // 2m = 80 (pow-2 x 5) and 68 (17: Bluestein)
    const TransientCube cube = random_cube(c.n, c.m, 3u + c.m);
    const ConfocalGeometry g = ConfocalGeometry::of(cube, "LCT");
    CpuBackend cpu;
    LctSettings s;
    const Volume lct_ref = cpu.lct(cube, s, nullptr);
    const Volume lct = split_backend().lct(cube, s, nullptr);
    EXPECT_LE(relative_l2(lct.data, as_double(lct_ref)), kVolumeTolerance) << c.n << "x" << c.m;
    const Volume fk_ref = cpu.fk(cube, nullptr);
    const Volume fk = split_backend().fk(cube, nullptr);
    EXPECT_LE(relative_l2(fk.data, as_double(fk_ref)), kVolumeTolerance) << c.n << "x" << c.m;
    // The grids really were split: the f-k grid is 2m x 2n x 2n complex floats.
    const std::size_t fk_grid = static_cast<std::size_t>(8) * 2 * g.nt * 2 * g.n * 2 * g.n;
    EXPECT_GE(gpu::SplitBuffer::chunks_needed(split_backend().context(), fk_grid), 3);
  }
}

// A full (complex-to-complex) spectrum split over several bindings: every value counted once.
TEST_F(GpuSplitBindings, LctChoosingItsWienerConstantOnASplitGridMatchesTheCpu) {
  expect_same_wiener_choice(split_backend(), random_cube(12, 40, 37u), Falloff::Diffuse, "12x40 split");
  const ConfocalGeometry g = ConfocalGeometry::of(random_cube(12, 40, 37u), "LCT");
  EXPECT_GE(gpu::SplitBuffer::chunks_needed(split_backend().context(), 8 * 2 * g.nt * 2 * g.n * 2 * g.n), 3);
}

// The pictures' inputs computed on the device: exactly the host's projections of the same
// volume (maxima are exact in float), with or without the volume coming back, and within the
// volume tolerance of the CPU backend's.
class GpuProjections : public test::GpuTest {};

void expect_same_images(const Image2d& a, const Image2d& b, const char* what) {
  EXPECT_EQ(a.width, b.width) << what;
  EXPECT_EQ(a.height, b.height) << what;
  EXPECT_EQ(a.values, b.values) << what;
}

TEST_F(GpuProjections, MatchTheHostProjectionsOfTheSameVolume) {
  const TransientCube cube = random_cube(12, 64, 5u);
  const LctSettings s;
  for (bool lct : {true, false}) {
    for (SliceRange slices : {SliceRange{0, 63}, SliceRange{17, 40}}) {
      OutputRequest both;
      both.projections = slices;
      const ReconstructionOutputs got = gpu().reconstruct(cube, nullptr, nullptr, lct, s, both, nullptr);
      ASSERT_TRUE(got.projections);
      const VolumeProjections host = project_volume(got.volume, slices);
      expect_same_images(got.projections->front, host.front, "front");
      expect_same_images(got.projections->top, host.top, "top");
      expect_same_images(got.projections->side, host.side, "side");
      EXPECT_EQ(got.projections->peak_slice, host.peak_slice);
      EXPECT_EQ(got.projections->slices, slices);

      OutputRequest pictures_only = both;
      pictures_only.volume = false;
      const ReconstructionOutputs small = gpu().reconstruct(cube, nullptr, nullptr, lct, s, pictures_only, nullptr);
      EXPECT_TRUE(small.volume.data.empty()) << "the volume stays on the device";
      EXPECT_EQ(small.volume.nz, got.volume.nz);
      EXPECT_EQ(small.projections->front.values, host.front.values);
      bool timed = false;
      for (const auto& [name, seconds] : gpu().device_stage_seconds()) timed |= name == "projections";
      EXPECT_TRUE(timed || !gpu().context().info().timestamps) << "projections get a device stage time";

      CpuBackend cpu;
      const ReconstructionOutputs ref = cpu.reconstruct(cube, nullptr, nullptr, lct, s, both, nullptr);
      const std::vector<double> front_ref(ref.projections->front.values.begin(), ref.projections->front.values.end());
      EXPECT_LE(relative_l2(got.projections->front.values, front_ref), kVolumeTolerance) << (lct ? "LCT" : "f-k");
    }
  }
}

// Every measured capture through the pipeline, once per backend (data_outdoor_s has 1024 bins:
// the largest Stolt positions, where float32 rounding shows most).
class GpuOnMeasuredData : public test::GpuTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(GpuOnMeasuredData, LctAndFkMatchTheCpu) {
  REQUIRE_SHARED_DATA();
  for (Method method : {Method::Lct, Method::Fk}) {
    ReconstructionJob job;
    job.input = test::shared_file(std::string(GetParam()) + ".mat");
    job.method = method;
    job.diffuse = std::string(GetParam()).find("diffuse") != std::string::npos;
    const Volume ref = reconstruct_volume(job, nullptr, nullptr, nullptr);
    job.backend = &gpu();
    Json report;
    const Volume got = reconstruct_volume(job, nullptr, &report, nullptr);
    ASSERT_EQ(got.data.size(), ref.data.size());
    EXPECT_LE(relative_l2(got.data, as_double(ref)), kVolumeTolerance) << method_name(method);
    const std::string text = report.dump();
    EXPECT_NE(text.find("\"device\""), std::string::npos);
    EXPECT_NE(text.find("fft_forward"), std::string::npos) << "per-stage device times in the report";
  }
}

INSTANTIATE_TEST_SUITE_P(Captures, GpuOnMeasuredData,
                         ::testing::Values("data_s_u", "data_exit_sign", "data_diffuse_s", "data_outdoor_s"));

}  // namespace
}  // namespace nlos
