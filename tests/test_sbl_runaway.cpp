// SBL's runaway test (engine/deconv/sbl.hpp: restoration_ran_away): a restored window holding
// far more light than its counts above background is left as its input and marked a fallback,
// and a restoration that keeps its light is left alone.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "deconv/restoration.hpp"
#include "deconv/sbl.hpp"
#include "runaway_case.hpp"

namespace nlos {
namespace {

TEST(SblRunaway, TheTestWeighsAbsoluteLightAgainstTheWindowsWithPoissonSlack) {
  // 100 counts of light and no background: at most 2 x 100 + 5 sqrt(101) = 250.2 restored counts.
  std::vector<double> tau(10, 10.0), restored(10, 25.0);
  EXPECT_FALSE(restoration_ran_away(tau.data(), restored.data(), 10, 0)) << "250 counts";
  restored[0] = 25.5;
  EXPECT_TRUE(restoration_ran_away(tau.data(), restored.data(), 10, 0)) << "250.5 counts";
  // Swings of either sign count: +-100 in turn sum to zero but hold 1000 counts of light.
  for (int i = 0; i < 10; ++i) restored[i] = i % 2 ? -100.0 : 100.0;
  EXPECT_TRUE(restoration_ran_away(tau.data(), restored.data(), 10, 0));
  // A window of noise around zero light: only the slack, 5 counts, is allowed; with 2 counts
  // of background a bin it recorded 20 counts, and 5 sqrt(21) = 22.9 are allowed.
  std::vector<double> noise = {1, -1, 2, -2, 0, 0, 0, 0, 0, 0}, small(10, 0.45), large(10, 0.55);
  EXPECT_FALSE(restoration_ran_away(noise.data(), small.data(), 10, 0));
  EXPECT_TRUE(restoration_ran_away(noise.data(), large.data(), 10, 0));
  std::vector<double> below(10, 2.25), above(10, 2.35);
  EXPECT_FALSE(restoration_ran_away(noise.data(), below.data(), 10, 2));
  EXPECT_TRUE(restoration_ran_away(noise.data(), above.data(), 10, 2));
}

// runaway_case.hpp's capture, whose pixel beside the E's lower-right edge runs away. Every window the test leaves alone keeps its light within the bound, the one it
// catches is its gated input, and the restoration is otherwise what it was.
TEST(SblRunaway, ARunawayWindowIsLeftAsItsInputAndTheOthersKeepTheirLight) {
  const SimulatedCapture sim = test::runaway_capture();
  RestorationSettings s;
  s.method = DeconvMethod::Sbl;
  const RestorationResult r = restore_cube(sim.noisy, 0, sim.irf, s);
  ASSERT_EQ(r.windows.size(), 1u);
  const TemporalWindow w = r.windows[0];
  const std::size_t nt = static_cast<std::size_t>(r.cube.nt);
  int fallbacks = 0;
  for (std::size_t p = 0; p < r.pixels.size(); ++p) {
    std::vector<double> tau(w.length), restored(w.length);
    for (int t = 0; t < w.length; ++t) {
      tau[t] = sim.noisy.counts[p * nt + w.start + t] - r.pixels[p].background;
      restored[t] = r.cube.counts[p * nt + w.start + t];
    }
    if (r.pixels[p].state != PixelState::Fallback) {
      EXPECT_FALSE(restoration_ran_away(tau.data(), restored.data(), w.length, r.pixels[p].background)) << "pixel " << p;
      continue;
    }
    ++fallbacks;
    for (int t = 0; t < w.length; ++t) EXPECT_NEAR(restored[t], std::max(0.0, tau[t]), 1e-4) << "pixel " << p << ", bin " << t;
  }
  EXPECT_EQ(r.fallback, fallbacks);
  EXPECT_GE(fallbacks, 1) << "the capture must hold a window that runs away";
  EXPECT_LE(fallbacks, 2);
  // The same window restored with every pixel alone (the paper's model) keeps its light: it is
  // the shared profile that lets it swing.
  RestorationSettings alone = s;
  alone.sbl.neighbourhood = 0;
  alone.sbl.starved_photons = 0;
  EXPECT_EQ(restore_cube(sim.noisy, 0, sim.irf, alone).fallback, 0);
}

}  // namespace
}  // namespace nlos
