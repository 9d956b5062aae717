// GPU restoration (Richardson-Lucy, Tikhonov) against the CPU path, and restoration + LCT
// through both backends. Tolerances (float32 on the device, double on the host):
//   restored cubes within relative L2 1e-4, the same per-pixel state and background;
//   restored-LCT front views of the two backends: SSIM >= 0.999.
#include <algorithm>

#include "deconv/irf_model.hpp"
#include "gpu_test_support.hpp"
#include "metrics/metrics.hpp"
#include "pipeline/reconstruction.hpp"
#include "pipeline/restoration_stage.hpp"
#include "render/projections.hpp"
#include "sim/capture_simulator.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

SimulatedCapture letter_capture(const std::string& irf, int grid, std::uint64_t seed) {
  SimulationSettings s = paper_letter_settings();
  s.irf = irf;
  s.seed = seed;
  s.scan.n = grid;
  return simulate_capture(parse_scene("letter:K,depth=0.65,size=0.5"), s);
}

class GpuRestore : public test::GpuTest {
 protected:
  RestorationResult on_gpu(const TransientCube& cube, const PreparedIrf& irf, const RestorationSettings& s) {
    RestorationRequest r;
    r.irf = &irf;
    r.settings = &s;
    return gpu().restore(cube, r, nullptr);
  }
};

TEST_F(GpuRestore, RichardsonLucyAndTikhonovMatchTheCpu) {
  const SimulatedCapture sim = letter_capture("gauss:500", 12, 5);
  for (DeconvMethod m : {DeconvMethod::RichardsonLucy, DeconvMethod::Tikhonov}) {
    RestorationSettings s;
    s.method = m;
    const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, s);
    const RestorationResult g = on_gpu(sim.noisy, sim.irf, s);
    const std::vector<double> ref(cpu.cube.counts.begin(), cpu.cube.counts.end());
    EXPECT_LE(relative_l2(g.cube.counts, ref), 1e-4) << deconv_method_name(m);
    EXPECT_EQ(g.empty, cpu.empty) << deconv_method_name(m);
  }
}

TEST_F(GpuRestore, SeveralWindowsAndABackgroundAreHandledLikeTheCpu) {
  SimulationSettings s = paper_letter_settings();
  s.scan.n = 12;
  s.scan.nt = 1024;
  s.irf = "gauss:300";
  s.background_per_bin = 0.05;
  const SimulatedCapture sim =
      simulate_capture(parse_scene("letter:S,depth=0.4,x=0.12+letter:U,depth=1.4,x=-0.12"), s);
  RestorationSettings rs;
  rs.method = DeconvMethod::Tikhonov;
  const RestorationResult cpu = restore_cube(sim.noisy, 0, sim.irf, rs);
  ASSERT_EQ(cpu.windows.size(), 2u) << "the scene has two echo groups";
  const RestorationResult g = on_gpu(sim.noisy, sim.irf, rs);
  ASSERT_EQ(g.windows.size(), 2u);
  const std::vector<double> ref(cpu.cube.counts.begin(), cpu.cube.counts.end());
  EXPECT_LE(relative_l2(g.cube.counts, ref), 1e-4);
  EXPECT_EQ(g.empty, cpu.empty);
  for (std::size_t p = 0; p < cpu.pixels.size(); ++p) {
    EXPECT_NEAR(g.pixels[p].background, cpu.pixels[p].background, 1e-5 + 1e-5 * cpu.pixels[p].background);
    EXPECT_EQ(g.pixels[p].state, cpu.pixels[p].state);
  }
}

// Tikhonov-LCT of the measured data_s_u through both backends, and SBL (no device twin yet)
// named in the report as restored on the CPU.
class GpuRestoredLct : public test::GpuTest {};

TEST_F(GpuRestoredLct, FrontViewsOfBothBackendsAgreeOnMeasuredData) {
  REQUIRE_SHARED_DATA();
  ReconstructionJob job;
  job.input = test::shared_file("data_s_u.mat");
  job.deconv.settings.method = DeconvMethod::Tikhonov;
  Json cpu_report, gpu_report;
  const Volume cpu = reconstruct_volume(job, nullptr, &cpu_report, nullptr);
  job.backend = &gpu();
  const Volume g = reconstruct_volume(job, nullptr, &gpu_report, nullptr);
  const std::vector<double> a = max_over_depth(cpu), b = max_over_depth(g);
  const ImageMetrics m = image_metrics(b, &a, cpu.nx, cpu.ny);
  EXPECT_GE(*m.ssim, 0.999);
  EXPECT_LE(relative_l2(g.data, std::vector<double>(cpu.data.begin(), cpu.data.end())), 1e-4);
  EXPECT_NE(gpu_report.dump().find("deconvolution.tikhonov"), std::string::npos) << "device time of the restoration";

  job.deconv.settings.method = DeconvMethod::Sbl;
  job.deconv.settings.sbl.max_iterations = 5;
  reconstruct_volume(job, nullptr, &gpu_report, nullptr);
  EXPECT_NE(gpu_report.dump().find("deconvolution_on_cpu"), std::string::npos);
}

}  // namespace
}  // namespace nlos
