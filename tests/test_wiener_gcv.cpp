// LCT's Wiener constant chosen by generalised cross-validation (recon/wiener_gcv.hpp): the
// score against hand-computed values, the behaviour that makes it worth choosing (a cleaner
// cube gets a larger constant), and an automatic run being exactly a fixed run at its choice.
#include <cmath>
#include <cstdio>

#include "core/errors.hpp"
#include "deconv/convolution_model.hpp"
#include "deconv/restoration.hpp"
#include "metrics/metrics.hpp"
#include "pipeline/reconstruction_backend.hpp"
#include "recon/light_cone_transform.hpp"
#include "recon/wiener_gcv.hpp"
#include "sim/capture_simulator.hpp"
#include "sim/scene.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

// Two frequencies, |H|^2 = 1 and 0, |Y|^2 = 4 and 9, at snr 1 (lambda 1) and snr 4 (lambda 1/4):
//   lambda 1:   r = 1/2, 1    residual = 4/4 + 9 = 10       trace = 3/2   V = 2 * 10 / (9/4)      = 80/9
//   lambda 1/4: r = 1/5, 1    residual = 4/25 + 9 = 229/25  trace = 6/5   V = 2 * 229/25 / (36/25) = 229/18
TEST(WienerGcv, ScoresFollowTheFormulaOnHandComputedValues) {
  GcvSums sums({1.0, 4.0});
  sums.add(1.0, 4.0);
  sums.add(0.0, 9.0);
  const WienerGcv gcv = sums.finish(2.0);
  ASSERT_EQ(gcv.score.size(), 2u);
  EXPECT_NEAR(gcv.score[0], 80.0 / 9.0, 1e-12);
  EXPECT_NEAR(gcv.score[1], 229.0 / 18.0, 1e-12);
  EXPECT_EQ(gcv.best, 0u);
  EXPECT_DOUBLE_EQ(gcv.chosen_snr(), 1.0);
  EXPECT_TRUE(gcv.at_edge());
  // A weight of 2 is the same value added twice (a mirrored column of a half spectrum).
  GcvSums twice({1.0, 4.0}), weighted({1.0, 4.0});
  twice.add(1.0, 4.0);
  twice.add(1.0, 4.0);
  weighted.add(1.0, 4.0, 2.0);
  EXPECT_EQ(twice.finish(2.0).score, weighted.finish(2.0).score);
}

TEST(WienerGcv, CandidatesAreHalfOctavesFromTwoToTheMinus10To14) {
  const std::vector<double>& c = gcv_snr_candidates();
  ASSERT_EQ(c.size(), 49u);
  EXPECT_DOUBLE_EQ(c.front(), 1.0 / 1024);
  EXPECT_DOUBLE_EQ(c.back(), 16384.0);
  for (std::size_t k = 1; k < c.size(); ++k) EXPECT_NEAR(c[k] / c[k - 1], std::sqrt(2.0), 1e-12);
}

struct LetterCapture {
  SimulatedCapture sim;
  LightConeTransform lct;
};

// The E of the paper behind the measured IRF, LCT prepared to choose.
LetterCapture letter_capture(double photons, double background) {
  LetterCapture out;
  SimulationSettings s = paper_letter_settings();
  s.irf = NLOS_SOURCE_DIR "/assets/spad_jitter_4ps_system.mat";  // the bundled measured IRF
  s.photons = photons;
  s.background_per_bin = background;
  out.sim = simulate_capture(parse_scene("letter:E,depth=0.6"), s);
  LctSettings ls;
  ls.falloff = Falloff::Diffuse;
  ls.snr_by_gcv = true;
  out.lct.prepare(ConfocalGeometry::of(out.sim.noisy, "LCT"), ls);
  return out;
}

// LCT prepared with a fixed constant for `cube`'s geometry, t^4 weighting (the letters are diffuse).
LightConeTransform diffuse_lct_at(const TransientCube& cube, double snr) {
  LctSettings s;
  s.falloff = Falloff::Diffuse;
  s.snr = snr;
  LightConeTransform lct;
  lct.prepare(ConfocalGeometry::of(cube, "LCT"), s);
  return lct;
}

const LetterCapture& default_capture() {
  static const LetterCapture c = letter_capture(2e5, 0.01);
  return c;
}

// The noise-free cube before the IRF, the capture at 2e5 photons, and one at a tenth of them
// over ten times the background: the constant falls with the noise, where a fixed one would not.
TEST(WienerGcv, TheConstantFallsAsTheCubeGetsNoisier) {
  const LetterCapture& c = default_capture();
  const WienerGcv clean = c.lct.choose_snr(c.sim.impulse);
  const WienerGcv noisy = c.lct.choose_snr(c.sim.noisy);
  const LetterCapture starved = letter_capture(2e4, 0.1);
  const WienerGcv noisier = starved.lct.choose_snr(starved.sim.noisy);
  EXPECT_GT(clean.chosen_snr(), noisy.chosen_snr());
  EXPECT_GT(noisy.chosen_snr(), 2 * noisier.chosen_snr());
  for (const WienerGcv* g : {&clean, &noisy, &noisier}) EXPECT_FALSE(g->at_edge());
  // The score has one valley: falling to the choice, rising after it.
  for (std::size_t k = 1; k <= noisy.best; ++k) EXPECT_LT(noisy.score[k], noisy.score[k - 1]) << k;
  for (std::size_t k = noisy.best + 1; k < noisy.score.size(); ++k) EXPECT_GT(noisy.score[k], noisy.score[k - 1]) << k;
  std::printf("chosen snr: clean %g, 2e5 photons %g, 2e4 photons over 0.1 background %g\n", clean.chosen_snr(),
              noisy.chosen_snr(), noisier.chosen_snr());
}

TEST(WienerGcv, AnAutomaticRunIsAFixedRunAtItsChoice) {
  const LetterCapture& c = default_capture();
  WienerGcv choice;
  const Volume automatic = c.lct.run(c.sim.noisy, nullptr, &choice);
  const LightConeTransform fixed = diffuse_lct_at(c.sim.noisy, choice.chosen_snr());
  const Volume at_choice = fixed.run(c.sim.noisy);
  EXPECT_LE(relative_l2(automatic.data, std::vector<double>(at_choice.data.begin(), at_choice.data.end())), 1e-6);
  // A transform prepared with a fixed constant scores the candidates the same way.
  const WienerGcv from_fixed = fixed.choose_snr(c.sim.noisy);
  EXPECT_EQ(from_fixed.best, choice.best);
  for (std::size_t k = 0; k < choice.score.size(); ++k) EXPECT_NEAR(from_fixed.score[k] / choice.score[k], 1.0, 1e-12);
}

// A run given another cube to choose from takes that cube's choice and reconstructs its own.
TEST(WienerGcv, ARunChoosesFromItsGcvSourceAndReconstructsItsCube) {
  const LetterCapture& c = default_capture();
  const WienerGcv from_source = c.lct.choose_snr(c.sim.impulse);
  ASSERT_NE(from_source.best, c.lct.choose_snr(c.sim.noisy).best) << "the test needs two cubes that choose apart";
  WienerGcv choice;
  const Volume v = c.lct.run(c.sim.noisy, nullptr, &choice, &c.sim.impulse);
  EXPECT_EQ(choice.best, from_source.best);
  EXPECT_EQ(choice.score, from_source.score);
  const LightConeTransform fixed = diffuse_lct_at(c.sim.noisy, from_source.chosen_snr());
  const Volume at_choice = fixed.run(c.sim.noisy);
  EXPECT_LE(relative_l2(v.data, std::vector<double>(at_choice.data.begin(), at_choice.data.end())), 1e-6);
}

// convolve_cube_with_irf is the forward model on every transient: a return at bin i lands
// where the IRF's time zero puts it, and each transient is convolved alone.
TEST(WienerGcv, ACubeConvolvedWithTheIrfPlacesEachReturnAtTheIrfsOrigin) {
  const PreparedIrf irf = prepare_irf(load_irf("gauss:200"), 16e-12);
  TransientCube cube(2, 1, 64, 16e-12, 0.5);
  cube.at(0, 0, 20) = 3.0f;
  cube.at(1, 0, 40) = 1.0f;
  const TransientCube out = convolve_cube_with_irf(cube, irf);
  for (int t = 0; t < 64; ++t) {
    const int k0 = t - 20 + irf.origin, k1 = t - 40 + irf.origin;
    const double want0 = k0 >= 0 && k0 < irf.length() ? 3.0 * irf.h[k0] : 0.0;
    const double want1 = k1 >= 0 && k1 < irf.length() ? irf.h[k1] : 0.0;
    EXPECT_NEAR(out.at(0, 0, t), want0, 1e-6) << t;
    EXPECT_NEAR(out.at(1, 0, t), want1, 1e-6) << t;
  }
  EXPECT_EQ(out.nt, cube.nt);
  EXPECT_EQ(out.bin_width_s, cube.bin_width_s);
}

// --snr auto behind a restoration (CpuBackend::reconstruct): the constant is GCV's on the
// restored cube convolved back with the IRF, which behind a broad IRF is smaller than GCV's
// on the restored cube itself (what the restoration's prior put where the IRF removes
// everything looks like signal to GCV), and the volume is LCT of the restored cube at it.
TEST(WienerGcv, BehindARestorationTheConstantIsChosenFromItConvolvedWithTheIrf) {
  const SimulationSettings s = paper_letter_settings();  // 32 x 32 x 512 bins of 16 ps, gauss:500
  const SimulatedCapture sim = simulate_capture(parse_scene("mask:" NLOS_SOURCE_DIR "/assets/masks/heart.png,depth=0.7,size=0.5"), s);
  RestorationSettings rs;
  rs.method = DeconvMethod::Sbl;
  RestorationRequest request;
  request.irf = &sim.irf;
  request.settings = &rs;
  LctSettings ls;
  ls.falloff = Falloff::Diffuse;
  ls.snr_by_gcv = true;
  RestorationResult restored;
  const ReconstructionOutputs out = CpuBackend().reconstruct(sim.noisy, &request, &restored, true, ls, OutputRequest{}, nullptr);
  ASSERT_TRUE(out.wiener_gcv);
  const RestorationResult again = restore_cube(sim.noisy, 0, sim.irf, rs);
  LightConeTransform lct;
  lct.prepare(ConfocalGeometry::of(sim.noisy, "LCT"), ls);
  const WienerGcv as_captured = lct.choose_snr(convolve_cube_with_irf(again.cube, sim.irf));
  const WienerGcv as_restored = lct.choose_snr(again.cube);
  EXPECT_EQ(out.wiener_gcv->best, as_captured.best);
  EXPECT_LT(as_captured.chosen_snr(), as_restored.chosen_snr());
  const Volume at_choice = diffuse_lct_at(sim.noisy, as_captured.chosen_snr()).run(again.cube);
  EXPECT_LE(relative_l2(out.volume.data, std::vector<double>(at_choice.data.begin(), at_choice.data.end())), 1e-6);
  std::printf("heart behind gauss:500: GCV on the restored cube %g, on it convolved with the IRF %g\n",
              as_restored.chosen_snr(), as_captured.chosen_snr());
}

// LctSettings::snr_floor (the default behind a restoration, at the reference's constant): a
// choice below the floor is raised to it, and the run is then a fixed run at the floor; a
// choice above it is GCV's own, as without a floor.
TEST(WienerGcv, AChoiceBelowTheFloorIsRaisedToIt) {
  const LetterCapture& c = default_capture();
  WienerGcv free_choice;
  const Volume unfloored = c.lct.run(c.sim.noisy, nullptr, &free_choice);
  ASSERT_FALSE(free_choice.raised_to_floor());
  const double gcv_snr = free_choice.chosen_snr();
  for (const double floor : {4 * gcv_snr, gcv_snr / 4}) {
    LctSettings ls;
    ls.falloff = Falloff::Diffuse;
    ls.snr_by_gcv = true;
    ls.snr_floor = floor;
    LightConeTransform floored;
    floored.prepare(ConfocalGeometry::of(c.sim.noisy, "LCT"), ls);
    WienerGcv choice;
    const Volume v = floored.run(c.sim.noisy, nullptr, &choice);
    EXPECT_EQ(choice.best, free_choice.best) << "the floor leaves GCV's scores and best candidate alone";
    const bool raised = floor > gcv_snr;
    EXPECT_EQ(choice.raised_to_floor(), raised) << floor;
    EXPECT_EQ(choice.chosen_snr(), raised ? floor : gcv_snr) << floor;
    EXPECT_FALSE(choice.at_edge());
    const Volume at_choice = diffuse_lct_at(c.sim.noisy, choice.chosen_snr()).run(c.sim.noisy);
    EXPECT_LE(relative_l2(v.data, std::vector<double>(at_choice.data.begin(), at_choice.data.end())), 1e-6) << floor;
    if (!raised) {
      EXPECT_EQ(v.data, unfloored.data);
    }
  }
}

TEST(WienerGcv, BackprojectionHasNoConstantToChoose) {
  LctSettings s;
  s.snr_by_gcv = true;
  s.backprojection = true;
  LightConeTransform lct;
  const TransientCube cube(4, 4, 16, 32e-12, 0.4);
  EXPECT_THROW(lct.prepare(ConfocalGeometry::of(cube, "LCT"), s), InputError);
}

}  // namespace
}  // namespace nlos
