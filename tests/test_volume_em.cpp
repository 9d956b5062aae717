// The restoration across pixels (deconv/volume_em.hpp) and the light-cone model it fits with
// (recon/light_cone_model.hpp): the model's adjoint is its transpose and it returns a voxel
// first at the voxel's own depth bin, where LCT finds it again; EM never lowers the Poisson
// likelihood and keeps everything non-negative and inside the span; on a filled hexagon behind
// a broad IRF, where a per-pixel restoration cannot tell the area's run of returns from a
// lump, its transients lie nearer the truth's than SBL's and LCT of them beats LCT of the
// capture and SBL-LCT; restore_cube restores only the windows with an echo and reports the
// iterations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/errors.hpp"
#include "deconv/restoration.hpp"
#include "deconv/volume_em.hpp"
#include "metrics/metrics.hpp"
#include "recon/light_cone_model.hpp"
#include "recon/light_cone_transform.hpp"
#include "render/projections.hpp"
#include "sim/capture_simulator.hpp"
#include "sim/scene.hpp"

namespace nlos {
namespace {

ConfocalGeometry small_geometry(int n = 8, int nt = 64) {
  TransientCube cube(n, n, nt, 32e-12, 0.5);
  return ConfocalGeometry::of(cube, "test");
}

TEST(LightConeModel, AdjointIsTheTransposeOfForward) {
  const ConfocalGeometry g = small_geometry();
  for (Falloff falloff : {Falloff::Diffuse, Falloff::Retroreflective}) {
    const LightConeModel model(g, falloff);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> volume(model.volume_size()), transients(model.volume_size()), a_volume, at_transients;
    for (double& x : volume) x = u(rng);
    for (double& x : transients) x = u(rng);
    model.forward(volume, a_volume);
    model.adjoint(transients, at_transients);
    double left = 0, right = 0, scale_left = 0, scale_right = 0;
    for (std::size_t i = 0; i < volume.size(); ++i) {
      left += a_volume[i] * transients[i];
      right += volume[i] * at_transients[i];
      scale_left += std::abs(a_volume[i] * transients[i]);
      scale_right += std::abs(volume[i] * at_transients[i]);
    }
    EXPECT_NEAR(left, right, 1e-10 * std::max(scale_left, scale_right)) << "<A v, u> against <v, A^T u>";
  }
}

TEST(LightConeModel, AVoxelReturnsFirstAtItsDepthBinAndLctFindsItThere) {
  const int n = 16, nt = 128;
  const ConfocalGeometry g = small_geometry(n, nt);
  const LightConeModel model(g, Falloff::Diffuse);
  const int z = 70, y = 6, x = 9;
  std::vector<double> volume(model.volume_size(), 0.0), transients;
  volume[(static_cast<std::size_t>(z) * n + y) * n + x] = 1.0;
  model.forward(volume, transients);
  auto peak_bin = [&](int px, int py) {
    const double* tr = transients.data() + (static_cast<std::size_t>(px) * n + py) * nt;
    return static_cast<int>(std::max_element(tr, tr + nt) - tr);
  };
  // Above the voxel its return peaks at its own depth bin; three scan steps away, later.
  EXPECT_NEAR(peak_bin(x, y), z, 1);
  EXPECT_GT(peak_bin(x - 3, y), peak_bin(x, y) + 1);
  for (double v : transients) EXPECT_GE(v, -1e-9);
  // LCT inverts this model: its volume of these transients peaks at the voxel.
  TransientCube cube(n, n, nt, g.bin_width_s, g.wall_half_width_m);
  for (std::size_t i = 0; i < transients.size(); ++i) cube.counts[i] = static_cast<float>(transients[i]);
  LctSettings ls;
  ls.falloff = Falloff::Diffuse;
  ls.snr = 1e3;
  LightConeTransform lct;
  lct.prepare(g, ls);
  const Volume v = lct.run(cube);
  const std::size_t best = std::max_element(v.data.begin(), v.data.end()) - v.data.begin();
  EXPECT_NEAR(static_cast<int>(best / (n * n)), z, 1);
  EXPECT_EQ(static_cast<int>(best / n % n), y);
  EXPECT_EQ(static_cast<int>(best % n), x);
}

// A filled square 0.3 m on a side at 0.6 m behind a 500 ps Gaussian: 16 x 16 scan points over
// a 1 m wall, 256 bins of 32 ps (the IRF 15.6 bins wide at half maximum).
SimulatedCapture filled_square(std::uint64_t seed = 5) {
  SimulationSettings s = paper_letter_settings();
  s.scan.n = 16;
  s.scan.nt = 256;
  s.scan.bin_width_s = 32e-12;
  s.photons = 1e5;
  s.seed = seed;
  return simulate_capture(parse_scene("plane,depth=0.6,size=0.3"), s);
}

std::vector<double> backgrounds_of(const RestorationResult& r) {
  std::vector<double> b;
  for (const PixelRestoration& p : r.pixels) b.push_back(p.background);
  return b;
}

TEST(VolumeEm, NeverLowersTheLikelihoodAndStaysNonNegativeInsideTheSpan) {
  const SimulatedCapture sim = filled_square();
  RestorationSettings gate;  // None: the windows and backgrounds volume EM starts from
  const RestorationResult gated = restore_cube(sim.noisy, 0, sim.irf, gate);
  VolumeEmSettings es;
  es.falloff = Falloff::Diffuse;
  es.max_iterations = 40;
  es.tolerance = 0;
  int reported = 0;
  const VolumeEmResult em = volume_em(sim.noisy, backgrounds_of(gated), gated.span(), sim.irf, es,
                                      [&](int i, int total) {
                                        reported = i;
                                        EXPECT_EQ(total, 40);
                                      });
  EXPECT_EQ(em.iterations, 40);
  EXPECT_EQ(reported, 40);
  EXPECT_FALSE(em.converged);
  ASSERT_EQ(em.log_likelihood.size(), 41u);
  for (std::size_t i = 1; i < em.log_likelihood.size(); ++i)
    EXPECT_GE(em.log_likelihood[i], em.log_likelihood[i - 1] - 1e-9 * std::abs(em.log_likelihood[i - 1])) << "iteration " << i;
  EXPECT_GT(em.log_likelihood.back(), em.log_likelihood.front());
  for (double v : em.volume) EXPECT_GE(v, 0.0);
  const TemporalWindow span = gated.span();
  for (std::size_t p = 0; p < sim.noisy.pixel_count(); ++p)
    for (int t = 0; t < sim.noisy.nt; ++t) {
      const double v = em.transients[p * sim.noisy.nt + t];
      EXPECT_GE(v, 0.0);
      if (t < span.start || t >= span.start + span.length) {
        EXPECT_EQ(v, 0.0) << "bin " << t << " outside the span";
      }
    }
}

double relative_l2(const std::vector<float>& a, const std::vector<float>& truth) {
  double e = 0, n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    e += (a[i] - truth[i]) * static_cast<double>(a[i] - truth[i]);
    n += truth[i] * static_cast<double>(truth[i]);
  }
  return std::sqrt(e / n);
}

// The filled hexagon of the scene set SBL-LCT loses on (assets/scenes/letter_beside_filled_area.txt,
// the hexagon alone) at the reproduction's scale: 32 x 32 scan points, 512 bins of 16 ps.
SimulatedCapture filled_hexagon() {
  SimulationSettings s = paper_letter_settings();
  s.photons = 1.5e5;
  s.seed = 101;
  return simulate_capture(parse_scene("mask:" + std::string(NLOS_SOURCE_DIR) + "/assets/masks/hexagon.png,depth=0.95,size=0.45,x=0.15"), s);
}

TEST(VolumeEm, RestoresAFilledAreaNearerTheTruthThanSblAndItsLctBeatsLct) {
  const SimulatedCapture sim = filled_hexagon();
  RestorationSettings rs;
  rs.method = DeconvMethod::VolumeEm;
  rs.volume_em.falloff = Falloff::Diffuse;
  const RestorationResult em = restore_cube(sim.noisy, 0, sim.irf, rs);
  rs.method = DeconvMethod::Sbl;
  const RestorationResult sbl = restore_cube(sim.noisy, 0, sim.irf, rs);
  const double em_error = relative_l2(em.cube.counts, sim.impulse.counts);
  const double sbl_error = relative_l2(sbl.cube.counts, sim.impulse.counts);
  EXPECT_LT(em_error, sbl_error) << "relative L2 to the truth's transients: volume EM " << em_error << ", SBL " << sbl_error;

  const ConfocalGeometry g = ConfocalGeometry::of(sim.noisy, "LCT");
  LctSettings ls;
  ls.falloff = Falloff::Diffuse;
  ls.snr = 0.08;  // the reference's for diffuse returns, for both
  LightConeTransform lct;
  lct.prepare(g, ls);
  const std::vector<double> truth(sim.truth.albedo.begin(), sim.truth.albedo.end());
  const int n = sim.noisy.nx;
  const ImageMetrics of_capture = image_metrics(max_over_depth(lct.run(sim.noisy)), &truth, n, n);
  const ImageMetrics of_em = image_metrics(max_over_depth(lct.run(em.cube)), &truth, n, n);
  const ImageMetrics of_sbl = image_metrics(max_over_depth(lct.run(sbl.cube)), &truth, n, n);
  EXPECT_GT(*of_em.ssim, *of_sbl.ssim);
  EXPECT_GT(*of_em.psnr_db, *of_sbl.psnr_db);
  EXPECT_GT(*of_em.ssim, *of_capture.ssim);
  EXPECT_GT(*of_em.psnr_db, *of_capture.psnr_db);
  std::cout << "filled hexagon: LCT " << *of_capture.ssim << " / " << *of_capture.psnr_db << " dB, volume-EM-LCT "
            << *of_em.ssim << " / " << *of_em.psnr_db << " dB, SBL-LCT " << *of_sbl.ssim << " / " << *of_sbl.psnr_db
            << " dB; transients' relative L2 EM " << em_error << ", SBL "
            << sbl_error << "\n";
}

TEST(VolumeEm, RestoreCubeRestoresTheWindowsWithAnEchoAndReportsTheIterations) {
  const SimulatedCapture sim = filled_square();
  RestorationSettings rs;
  rs.method = DeconvMethod::VolumeEm;
  rs.volume_em.max_iterations = 12;
  const RestorationResult r = restore_cube(sim.noisy, 0, sim.irf, rs);
  ASSERT_EQ(r.windows.size(), 1u);
  int restored = 0;
  for (std::size_t p = 0; p < r.pixels.size(); ++p) {
    const PixelRestoration& st = r.pixels[p];
    if (st.state == PixelState::Empty) {
      EXPECT_EQ(r.window_restored[p], 0);
      continue;
    }
    ++restored;
    EXPECT_EQ(r.window_restored[p], 1);
    EXPECT_TRUE(st.state == PixelState::Converged || st.state == PixelState::NotConverged);
    EXPECT_EQ(st.iterations, r.pixels[p].state == PixelState::NotConverged ? 12 : st.iterations);
  }
  EXPECT_GT(restored, 0);
  EXPECT_EQ(r.converged + r.not_converged, restored);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("volume EM: "), std::string::npos) << r.notes.back();
  EXPECT_STREQ(deconv_method_name(parse_deconv_method("volume-em")), "volume-em");
}

TEST(VolumeEm, RefusesWhatItCannotFit) {
  const SimulatedCapture sim = filled_square();
  const std::vector<double> background(sim.noisy.pixel_count(), 0.01);
  const TemporalWindow span{100, 100};
  VolumeEmSettings es;
  EXPECT_THROW(volume_em(sim.noisy, std::vector<double>(3, 0.0), span, sim.irf, es), InputError);
  EXPECT_THROW(volume_em(sim.noisy, background, TemporalWindow{200, 100}, sim.irf, es), InputError);
  EXPECT_THROW(volume_em(sim.noisy, background, span, PreparedIrf{}, es), InputError);
  es.max_iterations = 0;
  EXPECT_THROW(volume_em(sim.noisy, background, span, sim.irf, es), InputError);
  es = VolumeEmSettings{};
  es.support_fraction = 1;
  EXPECT_THROW(volume_em(sim.noisy, background, span, sim.irf, es), InputError);
}

}  // namespace
}  // namespace nlos
