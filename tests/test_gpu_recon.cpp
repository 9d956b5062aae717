// GPU LCT and f-k against their CPU twins (the correctness oracle): seeded random cubes,
// FFT sizes with a prime factor above 13 (VkFFT's Bluestein path), both weightings and
// back-projection, and the measured data_s_u through the whole pipeline. Tolerance: relative
// L2 (||gpu - cpu|| / ||cpu||) <= 1e-5, float32 on the device against double on the host.
#include <random>

#include "core/errors.hpp"
#include "gpu_test_support.hpp"
#include "metrics/metrics.hpp"
#include "pipeline/reconstruction.hpp"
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
                                           LctCase{16, 48, Falloff::Retroreflective, true, "Backprojection"}),
                         [](const auto& info) { return std::string(info.param.label); });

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
                                           FkCase{10, 38, "Prime19Bluestein"}),
                         [](const auto& info) { return std::string(info.param.label); });

// The measured capture through the pipeline, once per backend.
class GpuOnMeasuredData : public test::GpuTest {};

TEST_F(GpuOnMeasuredData, LctAndFkOfDataSUMatchTheCpu) {
  REQUIRE_SHARED_DATA();
  for (Method method : {Method::Lct, Method::Fk}) {
    ReconstructionJob job;
    job.input = test::shared_file("data_s_u.mat");
    job.method = method;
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

}  // namespace
}  // namespace nlos
