// The paper's claim on a simulated letter behind a broad IRF: SBL-LCT beats plain LCT in
// both SSIM and PSNR against the ground-truth albedo.
#include "deconv/restoration.hpp"
#include "metrics/metrics.hpp"
#include "recon/light_cone_transform.hpp"
#include "sim/capture_simulator.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

std::vector<double> front_of(const Volume& v) {
  std::vector<double> f(static_cast<std::size_t>(v.ny) * v.nx, 0.0);
  for (int z = 0; z < v.nz; ++z)
    for (int y = 0; y < v.ny; ++y)
      for (int x = 0; x < v.nx; ++x) f[y * v.nx + x] = std::max<double>(f[y * v.nx + x], v.at(z, y, x));
  return f;
}

TEST(SblLct, BeatsLctOnALetterBehindABroadIrf) {
  SimulationSettings s;
  s.scan.n = 32;
  s.scan.nt = 512;
  s.scan.bin_width_s = 16e-12;
  s.scan.wall_half_width_m = 0.5;
  s.irf = "gauss:500";
  s.photons = 2e5;
  s.background_per_bin = 0.01;
  s.seed = 7;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:K,depth=0.65,size=0.5"), s);
  const std::vector<double> truth(sim.truth.albedo.begin(), sim.truth.albedo.end());
  LightConeTransform lct;
  LctSettings ls;
  ls.falloff = Falloff::Diffuse;
  ls.snr = 0.08;
  lct.prepare(ConfocalGeometry::of(sim.noisy, "LCT"), ls);
  RestorationSettings rs;
  rs.method = DeconvMethod::Sbl;
  const RestorationResult restored = restore_cube(sim.noisy, 0, sim.irf, rs);
  const ImageMetrics plain = image_metrics(front_of(lct.run(sim.noisy)), &truth, 32, 32);
  const ImageMetrics sbl = image_metrics(front_of(lct.run(restored.cube)), &truth, 32, 32);
  // Margins of the paper's Table 3 (SSIM +0.04, PSNR +0.5 dB) as the bar.
  EXPECT_GT(*sbl.ssim, *plain.ssim + 0.04) << "SSIM " << *sbl.ssim << " vs " << *plain.ssim;
  EXPECT_GT(*sbl.psnr_db, *plain.psnr_db + 0.5) << "PSNR " << *sbl.psnr_db << " vs " << *plain.psnr_db;
}

}  // namespace
}  // namespace nlos
