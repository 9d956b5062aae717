// The paper's claim on a simulated letter behind a broad IRF: SBL-LCT beats plain LCT in
// both SSIM and PSNR against the ground-truth albedo, with a good photon budget and with a
// starved one (about 20 photons a pixel).
#include "deconv/restoration.hpp"
#include "metrics/metrics.hpp"
#include "recon/light_cone_transform.hpp"
#include "render/projections.hpp"
#include "sim/capture_simulator.hpp"
#include "test_support.hpp"

#include <string>

namespace nlos {
namespace {

struct Scores {
  ImageMetrics lct, sbl_lct;
};

Scores score(const std::string& scene, double photons, std::uint64_t seed, const std::string& irf = "",
             double background = 0.01, double beam = SblSettings{}.restoring_beam_bins,
             double step_atom_bins = SblSettings{}.step_atom_bins, int align_neighbours_bins = 0) {
  SimulationSettings s = paper_letter_settings();
  s.seed = seed;
  s.photons = photons;
  s.background_per_bin = background;
  if (!irf.empty()) s.irf = irf;
  const SimulatedCapture sim = simulate_capture(parse_scene(scene), s);
  const std::vector<double> truth(sim.truth.albedo.begin(), sim.truth.albedo.end());
  LightConeTransform lct;
  LctSettings ls;
  ls.falloff = Falloff::Diffuse;
  ls.snr = 0.08;
  lct.prepare(ConfocalGeometry::of(sim.noisy, "LCT"), ls);
  RestorationSettings rs;
  rs.method = DeconvMethod::Sbl;
  rs.sbl.restoring_beam_bins = beam;
  rs.sbl.step_atom_bins = step_atom_bins;
  rs.sbl.align_neighbours_bins = align_neighbours_bins;
  const RestorationResult restored = restore_cube(sim.noisy, 0, sim.irf, rs);
  return {image_metrics(max_over_depth(lct.run(sim.noisy)), &truth, 32, 32),
          image_metrics(max_over_depth(lct.run(restored.cube)), &truth, 32, 32)};
}

TEST(SblLct, BeatsLctOnALetterBehindABroadIrf) {
  const Scores r = score("letter:K,depth=0.65,size=0.5", 2e5, 7);
  // Margins of the paper's Table 3 (SSIM +0.04, PSNR +0.5 dB) as the bar.
  EXPECT_GT(*r.sbl_lct.ssim, *r.lct.ssim + 0.04) << "SSIM " << *r.sbl_lct.ssim << " vs " << *r.lct.ssim;
  EXPECT_GT(*r.sbl_lct.psnr_db, *r.lct.psnr_db + 0.5) << "PSNR " << *r.sbl_lct.psnr_db << " vs " << *r.lct.psnr_db;
}

// 2e4 photons over 32 x 32 pixels: most bins hold 0 or 1 count. SBL's noise variance must be
// the expected count where the photons are (photon_noise_variance); sum c^2 / sum c gave 1 +
// that, five times too much, and SBL-LCT lost to LCT here (SSIM 0.153 against 0.181 on an H).
TEST(SblLct, BeatsLctOnAPhotonStarvedLetter) {
  const Scores r = score("letter:H,depth=0.6,size=0.5", 2e4, 1);
  EXPECT_GT(*r.sbl_lct.ssim, *r.lct.ssim) << "SSIM " << *r.sbl_lct.ssim << " vs " << *r.lct.ssim;
  EXPECT_GT(*r.sbl_lct.psnr_db, *r.lct.psnr_db + 0.5) << "PSNR " << *r.sbl_lct.psnr_db << " vs " << *r.lct.psnr_db;
}

// Behind the measured 36 ps SPAD IRF (2.5 bins at 16 ps) at 0.1 background counts per bin
// LCT of the capture is within 0.001 SSIM of LCT of the noise-free transients, so there is
// almost no blur to undo; here the restoration must not cost the image. With spikes (the
// paper's atoms) and the posterior mean on whole bins (no restoring beam) SBL-LCT lost in SSIM
// (0.337 against 0.340); the beam is what made the difference. The default step atoms
// spread each atom's light over the bins after it themselves (measured: 0.3442 with the
// beam, 0.3448 without), and both must win.
TEST(SblLct, BeatsLctBehindTheMeasuredIrfWithBackground) {
  const std::string irf = NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat";
  const std::string scene = "letter:S,depth=0.6,size=0.5";
  const Scores r = score(scene, 2e5, 1, irf, 0.1);
  EXPECT_GT(*r.sbl_lct.ssim, *r.lct.ssim) << "SSIM " << *r.sbl_lct.ssim << " vs " << *r.lct.ssim;
  EXPECT_GT(*r.sbl_lct.psnr_db, *r.lct.psnr_db) << "PSNR " << *r.sbl_lct.psnr_db << " vs " << *r.lct.psnr_db;
  const Scores no_beam = score(scene, 2e5, 1, irf, 0.1, 0.0);
  EXPECT_GT(*no_beam.sbl_lct.ssim, *r.lct.ssim) << "steps without the beam: SSIM " << *no_beam.sbl_lct.ssim;
  const double beam = SblSettings{}.restoring_beam_bins;
  const Scores spikes = score(scene, 2e5, 1, irf, 0.1, beam, 0.0);
  const Scores spikes_on_whole_bins = score(scene, 2e5, 1, irf, 0.1, 0.0, 0.0);
  EXPECT_GT(*spikes.sbl_lct.ssim, *r.lct.ssim) << "spikes: SSIM " << *spikes.sbl_lct.ssim;
  EXPECT_GT(*spikes.sbl_lct.ssim, *spikes_on_whole_bins.sbl_lct.ssim) << "with spikes the beam is what makes the difference";
}

// The aligned shared profile (--sbl-align-neighbours): a point returns several bins apart at
// neighbouring scan points, so the unaligned profile pools shifted returns and spreads each
// pixel's posterior over their union. Measured on the scene file's three points (seed 1):
// SBL-LCT 0.114 unaligned, 0.144 aligned within 8 bins. Here two points (seed 3) measured
// 0.182 and 0.196, and the aligned profile must keep at least half that gain.
TEST(SblLct, AligningTheSharedProfileLiftsPointsBehindABroadIrf) {
  const std::string scene = "point,depth=0.5,x=-0.2+point,depth=0.7,x=0.15,y=0.1";
  const SblSettings d;
  const Scores pooled = score(scene, 2e5, 3, "", 0.01, d.restoring_beam_bins, d.step_atom_bins, 0);
  const Scores aligned = score(scene, 2e5, 3, "", 0.01, d.restoring_beam_bins, d.step_atom_bins, 8);
  EXPECT_GT(*aligned.sbl_lct.ssim, *pooled.sbl_lct.ssim + 0.007)
      << "SSIM aligned " << *aligned.sbl_lct.ssim << " against " << *pooled.sbl_lct.ssim;
  EXPECT_GT(*aligned.sbl_lct.ssim, *aligned.lct.ssim);
}

}  // namespace
}  // namespace nlos
