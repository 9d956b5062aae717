// The paper's claim on a simulated letter behind a broad IRF: SBL-LCT beats plain LCT in
// both SSIM and PSNR against the ground-truth albedo.
#include "deconv/restoration.hpp"
#include "metrics/metrics.hpp"
#include "recon/light_cone_transform.hpp"
#include "render/projections.hpp"
#include "sim/capture_simulator.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

TEST(SblLct, BeatsLctOnALetterBehindABroadIrf) {
  SimulationSettings s = paper_letter_settings();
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
  const ImageMetrics plain = image_metrics(max_over_depth(lct.run(sim.noisy)), &truth, 32, 32);
  const ImageMetrics sbl = image_metrics(max_over_depth(lct.run(restored.cube)), &truth, 32, 32);
  // Margins of the paper's Table 3 (SSIM +0.04, PSNR +0.5 dB) as the bar.
  EXPECT_GT(*sbl.ssim, *plain.ssim + 0.04) << "SSIM " << *sbl.ssim << " vs " << *plain.ssim;
  EXPECT_GT(*sbl.psnr_db, *plain.psnr_db + 0.5) << "PSNR " << *sbl.psnr_db << " vs " << *plain.psnr_db;
}

}  // namespace
}  // namespace nlos
