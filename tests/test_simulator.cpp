// The simulator: scene parsing, geometry of the first return, photon budget, background,
// seeds, and ground truth.
#include <cmath>

#include "core/errors.hpp"
#include "sim/capture_simulator.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

SimulationSettings small_settings() {
  SimulationSettings s;
  s.scan.n = 16;
  s.scan.nt = 256;
  s.scan.bin_width_s = 16e-12;
  s.scan.wall_half_width_m = 0.4;
  s.irf = "none";
  s.photons = 1e5;
  s.background_per_bin = 0;
  return s;
}

TEST(Simulator, PointAtDepthZReturnsFirstAtBinTwoZOverCDt) {
  SimulationSettings s = small_settings();
  const double z = 0.3;
  const double x = wall_coordinate(5, 16, 0.4), y = wall_coordinate(9, 16, 0.4);
  SceneObject p;
  p.kind = SceneObject::Kind::Point;
  p.x = x;
  p.y = y;
  p.depth = z;
  const SimulatedCapture sim = simulate_capture({p}, s);
  int first = -1;
  for (int t = 0; t < 256 && first < 0; ++t)
    if (sim.impulse.at(5, 9, t) > 0) first = t;
  EXPECT_EQ(first, static_cast<int>(std::floor(2 * z / (3e8 * 16e-12))));
  // Farther wall points see it later.
  int first_far = -1;
  for (int t = 0; t < 256 && first_far < 0; ++t)
    if (sim.impulse.at(8, 12, t) > 0) first_far = t;
  EXPECT_GT(first_far, first);
}

TEST(Simulator, MeetsThePhotonBudgetAndAddsBackground) {
  SimulationSettings s = small_settings();
  s.irf = "gauss:100";
  s.background_per_bin = 0.05;
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:T,depth=0.5,size=0.4"), s);
  const double bg_total = 0.05 * 16 * 16 * 256;
  EXPECT_NEAR(sim.expected.total_counts() - bg_total, 1e5, 1e5 * 1e-4);
  // the impulse cube has the same scale; the blurred one loses a little light off its ends
  EXPECT_NEAR(sim.impulse.total_counts(), 1e5, 1e5 * 3e-2);
  const double mean = 1e5 + bg_total;
  EXPECT_NEAR(sim.noisy.total_counts(), mean, 5 * std::sqrt(mean)) << "Poisson total";
  EXPECT_FLOAT_EQ(sim.expected.at(0, 0, 0), 0.05f) << "bin 0 holds background only";
}

TEST(Simulator, SeedsMakeRunsRepeatable) {
  SimulationSettings s = small_settings();
  const auto scene = parse_scene("letter:E,depth=0.5");
  const SimulatedCapture a = simulate_capture(scene, s), b = simulate_capture(scene, s);
  EXPECT_EQ(a.noisy.counts, b.noisy.counts);
  s.seed = 2;
  EXPECT_NE(simulate_capture(scene, s).noisy.counts, a.noisy.counts);
}

TEST(Simulator, GroundTruthShowsTheLetterAtItsDepth) {
  SimulationSettings s = small_settings();
  const SimulatedCapture sim = simulate_capture(parse_scene("letter:L,depth=0.45,size=0.6"), s);
  int lit = 0;
  for (std::size_t i = 0; i < sim.truth.albedo.size(); ++i)
    if (sim.truth.albedo[i] > 0) {
      ++lit;
      EXPECT_NEAR(sim.truth.depth_m[i], 0.45, 1e-6);
    } else {
      EXPECT_TRUE(std::isnan(sim.truth.depth_m[i]));
    }
  EXPECT_GT(lit, 10);
  EXPECT_LT(lit, 16 * 16 / 2);
  // A tilted plane spans a range of depths.
  const SimulatedCapture tilted = simulate_capture(parse_scene("plane,depth=0.5,size=0.4,tilt_y=30"), s);
  float lo = 10, hi = 0;
  for (float d : tilted.truth.depth_m)
    if (!std::isnan(d)) {
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  EXPECT_NEAR(hi - lo, 0.4 * std::sin(M_PI / 6), 0.06);
}

// A PNG mask's grey level is the albedo (assets/masks/two_tone_disc.png: a disc of albedo 1,
// radius 0.203 of the side, inside a ring of grey 102/255 = 0.4 out to radius 0.453).
TEST(Simulator, PngMasksGiveTheirGreyLevelsAsAlbedo) {
  SimulationSettings s = small_settings();
  const std::string disc = std::string(NLOS_SOURCE_DIR) + "/assets/masks/two_tone_disc.png";
  const SimulatedCapture sim = simulate_capture(parse_scene("mask:" + disc + ",depth=0.5,size=0.5"), s);
  const int n = s.scan.n;
  auto albedo_at_radius = [&](double lo, double hi, double* light) {
    double sum = 0, light_sum = 0;
    int count = 0;
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix) {
        const double r = std::hypot(wall_coordinate(ix, n, 0.4), wall_coordinate(iy, n, 0.4));
        if (r < lo || r > hi) continue;
        sum += sim.truth.albedo[static_cast<std::size_t>(iy) * n + ix];
        double pixel_light = 0;
        for (int t = 0; t < s.scan.nt; ++t) pixel_light += sim.impulse.at(ix, iy, t);
        light_sum += pixel_light;
        ++count;
      }
    EXPECT_GT(count, 0);
    if (light) *light = light_sum / count;
    return sum / count;
  };
  double centre_light = 0, ring_light = 0;
  EXPECT_NEAR(albedo_at_radius(0, 0.06, &centre_light), 1.0, 0.01) << "the white centre";
  EXPECT_NEAR(albedo_at_radius(0.14, 0.19, &ring_light), 0.4, 0.02) << "the grey ring";
  EXPECT_EQ(albedo_at_radius(0.30, 1.0, nullptr), 0.0) << "outside the disc";
  // Each wall point sees the whole disc, so its light is not the albedo in front of it; but
  // a ring point, farther from the bright centre, sees less than a centre point.
  EXPECT_LT(ring_light, centre_light);
  // A ring mask leaves its hole dark, and a missing file is a clear error.
  const SimulatedCapture ring =
      simulate_capture(parse_scene("mask:" + std::string(NLOS_SOURCE_DIR) + "/assets/masks/ring.png,depth=0.5,size=0.5"), s);
  EXPECT_EQ(ring.truth.albedo[static_cast<std::size_t>(n / 2) * n + n / 2], 0.0f) << "the ring's hole";
  EXPECT_THROW(simulate_capture(parse_scene("mask:/no/such/mask.png,depth=0.5"), s), InputError);
}

// Relative L2 distance between two cubes' transients over every pixel.
double relative_l2(const TransientCube& a, const TransientCube& b) {
  double d = 0, n = 0;
  for (std::size_t i = 0; i < a.counts.size(); ++i) {
    d += (a.counts[i] - b.counts[i]) * double(a.counts[i] - b.counts[i]);
    n += b.counts[i] * double(b.counts[i]);
  }
  return std::sqrt(d / n);
}

TEST(Simulator, SurfacesSampledAsTheBinsAskReturnSmoothRuns) {
  // A plane tilted 30 degrees at 16 ps bins over a 5.3 cm scan step: a quarter of the step,
  // 1.3 cm, puts neighbouring samples up to 3 bins of round trip apart, and the transients come
  // out as combs; the default step, c dt / 4 = 1.2 mm, keeps them within a few per cent of a
  // step four times finer again.
  SimulationSettings s = small_settings();
  const auto scene = parse_scene("plane,depth=0.5,size=0.4,tilt_x=30");
  const SimulatedCapture follow = simulate_capture(scene, s);
  s.scan.surface_step = SurfaceStep::ScanQuarter;
  const SimulatedCapture quarter = simulate_capture(scene, s);
  s.scan.surface_step = SurfaceStep::Fixed;
  s.scan.surface_step_m = 0.3e-3;
  const SimulatedCapture fine = simulate_capture(scene, s);
  EXPECT_NEAR(surface_sample_step(small_settings().scan), 3e8 * 16e-12 / 4, 1e-12);
  const double follow_error = relative_l2(follow.impulse, fine.impulse);
  const double quarter_error = relative_l2(quarter.impulse, fine.impulse);
  EXPECT_LT(follow_error, 0.03);
  EXPECT_GT(quarter_error, 3 * follow_error);
  EXPECT_GT(follow.scene_points, 50 * quarter.scene_points);
  // The same light in total (each sample carries its share of the area), and the same truth
  // images: the step changes the transients, not what a reconstruction is scored against.
  EXPECT_NEAR(follow.impulse.total_counts(), quarter.impulse.total_counts(), 1e-2 * quarter.impulse.total_counts());
  EXPECT_EQ(follow.truth.albedo, quarter.truth.albedo);
  for (std::size_t i = 0; i < follow.truth.depth_m.size(); ++i)
    if (std::isnan(quarter.truth.depth_m[i])) EXPECT_TRUE(std::isnan(follow.truth.depth_m[i]));
    else EXPECT_EQ(follow.truth.depth_m[i], quarter.truth.depth_m[i]);
}

TEST(Simulator, SurfaceStepSettingsAndTheirLimits) {
  ScanSettings scan = small_settings().scan;
  set_surface_step("scan", "--surface-step", scan);
  EXPECT_EQ(scan.surface_step, SurfaceStep::ScanQuarter);
  EXPECT_NEAR(surface_sample_step(scan), scan_spacing(scan) / 4, 1e-15);
  EXPECT_EQ(surface_step_name(scan), "scan");
  set_surface_step("2.5", "--surface-step", scan);
  EXPECT_EQ(scan.surface_step, SurfaceStep::Fixed);
  EXPECT_NEAR(surface_sample_step(scan), 2.5e-3, 1e-15);
  EXPECT_EQ(surface_step_name(scan), "2.5");
  set_surface_step("auto", "--surface-step", scan);
  EXPECT_EQ(surface_step_name(scan), "auto");
  for (const char* bad : {"0", "-1", "fine", "1mm", "nan", ""}) EXPECT_THROW(set_surface_step(bad, "--surface-step", scan), InputError) << bad;
  // A step that would sample an object at more points than memory and minutes allow is refused.
  SimulationSettings s = small_settings();
  s.scan.surface_step = SurfaceStep::Fixed;
  s.scan.surface_step_m = 1e-6;
  EXPECT_THROW(simulate_capture(parse_scene("plane,depth=0.5,size=0.4"), s), InputError);
}

TEST(Simulator, RejectsBadScenes) {
  EXPECT_THROW(parse_scene(""), InputError);
  EXPECT_THROW(parse_scene("letter:ab"), InputError);
  EXPECT_THROW(parse_scene("cube,depth=1"), InputError);
  EXPECT_THROW(parse_scene("letter:E,depth=-1"), InputError);
  EXPECT_THROW(parse_scene("letter:E,colour=3"), InputError);
  EXPECT_THROW(parse_scene("letter:E,depth=abc"), InputError);
  EXPECT_THROW(parse_scene("letter:E+"), InputError) << "an empty object after the last '+'";
  EXPECT_THROW(parse_scene("plane,tilt_x=90"), InputError) << "edge-on to the wall";
  EXPECT_THROW(parse_scene("plane,tilt_y=-120"), InputError) << "facing away from the wall";
  EXPECT_EQ(parse_scene("plane,tilt_y=-89").size(), 1u);
  SimulationSettings s = small_settings();
  EXPECT_THROW(simulate_capture(parse_scene("letter:E,depth=5"), s), InputError) << "beyond the histogram";
  EXPECT_EQ(parse_scene("letter:S,depth=0.5+letter:U,depth=0.9,x=0.1").size(), 2u);
}

}  // namespace
}  // namespace nlos
