// The per-pixel restoration status files (pipeline/pixel_status.hpp): status.npy keeps the
// cube's pixel layout and channel order, and status.png shows each pixel's state where
// front.png shows that scan point.
#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "pipeline/pixel_status.hpp"
#include "render/colormap.hpp"

namespace nlos {
namespace {

// A 4 x 2 grid whose every field tells its pixel apart: pixel p = x * ny + y.
PixelStatusGrid numbered_grid() {
  PixelStatusGrid g;
  g.nx = 4;
  g.ny = 2;
  g.pixels.resize(8);
  for (int p = 0; p < 8; ++p) {
    PixelRestoration& s = g.pixels[p];
    s.state = static_cast<PixelState>(p % 5);
    s.iterations = 10 * p;
    s.active_bins = 100 + p;
    s.sigma2 = 0.5f * static_cast<float>(p + 1);
    s.background = 0.01f * static_cast<float>(p);
    s.echo_from_neighbourhood = p == 6;
    s.starved = p == 3;
    s.fit_reduced_chi2 = 0.25f * static_cast<float>(p);
    s.fit_bins = p;
  }
  return g;
}

// A 4 x 4 grid of converged pixels, the size colour_in_map reads.
PixelStatusGrid converged_grid() {
  PixelStatusGrid g;
  g.nx = 4;
  g.ny = 4;
  g.pixels.assign(16, PixelRestoration{});
  for (PixelRestoration& p : g.pixels) p.state = PixelState::Converged;
  return g;
}

// The colour status.png shows for scan point (cube_x, cube_y) of a 4 x 4 grid in the map at
// grid cell (row, column): each cell a 6-pixel gap and a 22-pixel caption above its map,
// each scan point a block of 64 x 64 (enlarged to 256), x flipped like front.png.
Colour colour_in_map(const RgbImage& img, int row, int column, int cube_x, int cube_y) {
  constexpr int kNx = 4, kBlock = 64;
  const int left = 6 + column * (256 + 6), top = 6 + row * (256 + 22 + 6) + 22;
  const std::uint8_t* c = const_cast<RgbImage&>(img).pixel(left + (kNx - 1 - cube_x) * kBlock + kBlock / 2,
                                                            top + cube_y * kBlock + kBlock / 2);
  return Colour{c[0], c[1], c[2]};
}

TEST(PixelStatus, ArrayKeepsTheCubeLayoutAndTheChannelOrder) {
  const PixelStatusGrid g = numbered_grid();
  const std::vector<float> a = pixel_status_array(g);
  const std::size_t c = kPixelStatusChannels.size();
  ASSERT_EQ(c, 8u);
  ASSERT_EQ(a.size(), 8 * c);
  for (int x = 0; x < g.nx; ++x)
    for (int y = 0; y < g.ny; ++y) {
      const int p = x * g.ny + y;
      const float* v = a.data() + static_cast<std::size_t>(p) * c;
      EXPECT_EQ(v[0], static_cast<float>(p % 5)) << "state code, pixel " << p;
      EXPECT_EQ(v[1], 10.0f * p);
      EXPECT_EQ(v[2], 100.0f + p);
      EXPECT_FLOAT_EQ(v[3], 0.5f * (p + 1));
      EXPECT_FLOAT_EQ(v[4], 0.01f * p);
      EXPECT_EQ(v[5], p == 6 ? 1.0f : 0.0f);
      EXPECT_EQ(v[6], p == 3 ? 1.0f : 0.0f);
      EXPECT_FLOAT_EQ(v[7], 0.25f * p) << "fit reduced chi-square, pixel " << p;
    }
  EXPECT_STREQ(kPixelStatusChannels[7], "fit_reduced_chi2");
  EXPECT_STREQ(kPixelStateNames[static_cast<int>(PixelState::NotConverged)], "at_iteration_cap");
  EXPECT_STREQ(kPixelStateNames[static_cast<int>(PixelState::Empty)], "empty");
}

TEST(PixelStatus, StateMapShowsEachPixelWhereFrontPngShowsIt) {
  PixelStatusGrid g = converged_grid();
  g.pixels[0 * 4 + 1].state = PixelState::Fallback;      // x = 0, y = 1
  g.pixels[2 * 4 + 3].state = PixelState::NotConverged;  // x = 2, y = 3
  const RgbImage img = render_pixel_status(g);
  // The state map is the grid's first cell.
  auto colour_at = [&](int cube_x, int cube_y) { return colour_in_map(img, 0, 0, cube_x, cube_y); };
  EXPECT_EQ(colour_at(0, 1), pixel_state_colour(PixelState::Fallback));
  EXPECT_EQ(colour_at(2, 3), pixel_state_colour(PixelState::NotConverged));
  EXPECT_EQ(colour_at(1, 1), pixel_state_colour(PixelState::Converged));
  EXPECT_EQ(colour_at(3, 1), pixel_state_colour(PixelState::Converged)) << "x is flipped, not y";
  // Six maps and a legend, four to a row.
  EXPECT_EQ(img.width, 4 * (256 + 6) + 6);
  EXPECT_EQ(img.height, 2 * (256 + 22 + 6) + 6);
}

// The profile map (the second row's second cell) colours each restored pixel by its two
// flags and empty pixels black, where front.png shows them.
TEST(PixelStatus, ProfileMapShowsTheDimAndThePhotonStarvedPixels) {
  PixelStatusGrid g = converged_grid();
  g.pixels[0 * 4 + 1].starved = true;                  // x = 0, y = 1
  g.pixels[2 * 4 + 3].echo_from_neighbourhood = true;  // x = 2, y = 3
  g.pixels[3 * 4 + 0].starved = true;                  // x = 3, y = 0: both
  g.pixels[3 * 4 + 0].echo_from_neighbourhood = true;
  g.pixels[1 * 4 + 2].state = PixelState::Empty;       // x = 1, y = 2
  const RgbImage img = render_pixel_status(g);
  auto colour_at = [&](int cube_x, int cube_y) { return colour_in_map(img, 1, 1, cube_x, cube_y); };
  EXPECT_EQ(colour_at(0, 1), pixel_profile_colour(false, true));
  EXPECT_EQ(colour_at(2, 3), pixel_profile_colour(true, false));
  EXPECT_EQ(colour_at(3, 0), pixel_profile_colour(true, true));
  EXPECT_EQ(colour_at(1, 1), pixel_profile_colour(false, false));
  EXPECT_EQ(colour_at(1, 2), (Colour{0, 0, 0})) << "an empty pixel";
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      EXPECT_NE(pixel_profile_colour(a & 1, a & 2), pixel_profile_colour(b & 1, b & 2)) << a << " and " << b;
}

// The fit map (the second row's third cell) is on a fixed scale of 0 to 3 reduced chi-square,
// so that 1, the photon noise, has one colour in every run: values above 3 take the top colour,
// pixels with no assessed bin are black.
TEST(PixelStatus, FitMapShowsTheChiSquareOnAFixedScale) {
  PixelStatusGrid g = converged_grid();
  for (PixelRestoration& p : g.pixels) {
    p.fit_reduced_chi2 = 1.0f;
    p.fit_bins = 40;
  }
  g.pixels[0 * 4 + 1].fit_reduced_chi2 = 5.0f;  // x = 0, y = 1: off the scale
  g.pixels[2 * 4 + 3].fit_reduced_chi2 = 0.0f;  // x = 2, y = 3: nothing assessed
  g.pixels[2 * 4 + 3].fit_bins = 0;
  g.pixels[3 * 4 + 0].fit_reduced_chi2 = 1.5f;  // x = 3, y = 0
  const RgbImage img = render_pixel_status(g);
  auto colour_at = [&](int cube_x, int cube_y) { return colour_in_map(img, 1, 2, cube_x, cube_y); };
  auto viridis = [](double v) {
    const auto c = apply_colormap(Colormap::Viridis, v);
    return Colour{c[0], c[1], c[2]};
  };
  EXPECT_EQ(colour_at(1, 1), viridis(1.0 / 3.0));
  EXPECT_EQ(colour_at(0, 1), viridis(1.0));
  EXPECT_EQ(colour_at(3, 0), viridis(0.5));
  EXPECT_EQ(colour_at(2, 3), (Colour{0, 0, 0})) << "a pixel with no assessed bin";
}

TEST(PixelStatus, EveryStateHasItsOwnColour) {
  for (int a = 0; a < 5; ++a)
    for (int b = a + 1; b < 5; ++b)
      EXPECT_NE(pixel_state_colour(static_cast<PixelState>(a)), pixel_state_colour(static_cast<PixelState>(b)))
          << kPixelStateNames[a] << " and " << kPixelStateNames[b];
}

TEST(PixelStatus, StatusesThatDoNotFillTheGridAreRefused) {
  PixelStatusGrid g = numbered_grid();
  g.pixels.pop_back();
  EXPECT_THROW(render_pixel_status(g), InputError);
  g = numbered_grid();
  g.nx = 0;
  EXPECT_THROW(render_pixel_status(g), InputError);
}

}  // namespace
}  // namespace nlos
