// Preprocessing: binning, trimming (with the reference's halving and rounding), tof shift, crop.
#include "core/errors.hpp"
#include "preprocess/echo_window.hpp"
#include "preprocess/preprocess.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

TransientCube ramp_cube(int nx, int ny, int nt) {
  TransientCube c(nx, ny, nt, 4e-12, 0.5);
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int t = 0; t < nt; ++t) c.at(ix, iy, t) = static_cast<float>(t + 100 * ix + 1000 * iy);
  return c;
}

TEST(Preprocess, BinningSumsNeighboursAndDoublesBinWidth) {
  TransientCube c = ramp_cube(2, 2, 8);
  bin_time(c, 2);
  EXPECT_EQ(c.nt, 2);
  EXPECT_DOUBLE_EQ(c.bin_width_s, 16e-12);
  EXPECT_FLOAT_EQ(c.at(1, 1, 0), (0 + 1 + 2 + 3) + 4 * 1100.0f);
  EXPECT_FLOAT_EQ(c.at(1, 1, 1), (4 + 5 + 6 + 7) + 4 * 1100.0f);
}

TEST(Preprocess, BinningPreservesTotalCountsAndRange) {
  TransientCube c = ramp_cube(3, 2, 64);
  const double total = c.total_counts(), range = c.range_m();
  bin_time(c, 3);
  EXPECT_DOUBLE_EQ(c.total_counts(), total);
  EXPECT_DOUBLE_EQ(c.range_m(), range);
}

TEST(Preprocess, TrimIsHalvedAndRoundedWithEachBinning) {
  EXPECT_EQ(round_half_up(2.5), 3);  // MATLAB round
  EXPECT_EQ(round_half_up(2.4), 2);
  TransientCube raw = ramp_cube(1, 1, 64);
  PreprocessSettings s;
  s.binning_log2 = 2;
  s.trim_native_bins = 10;  // 10 -> 5 -> round(2.5) = 3
  PreprocessReport r;
  const TransientCube out = preprocess(raw, {}, s, &r);
  EXPECT_EQ(r.trimmed_bins, 3);
  EXPECT_EQ(r.binning_factor, 4);
  EXPECT_EQ(out.at(0, 0, 2), 0);
  EXPECT_GT(out.at(0, 0, 3), 0);
}

TEST(Preprocess, TofShiftIsCircularAndFloored) {
  TransientCube c = ramp_cube(2, 1, 8);
  // bin 4 ps: 9.9 ps -> 2 bins earlier, 4 ps -> 1 bin earlier
  shift_by_tofgrid(c, {9.9, 4.0});
  EXPECT_FLOAT_EQ(c.at(0, 0, 0), 2);
  EXPECT_FLOAT_EQ(c.at(0, 0, 7), 1);  // wrapped around
  EXPECT_FLOAT_EQ(c.at(1, 0, 0), 101);
  EXPECT_THROW(shift_by_tofgrid(c, {1.0}), InputError);
}

TEST(Preprocess, KeepLeadingBinsCrops) {
  TransientCube c = ramp_cube(2, 2, 16);
  keep_leading_bins(c, 5);
  EXPECT_EQ(c.nt, 5);
  EXPECT_FLOAT_EQ(c.at(1, 1, 4), 4 + 1100.0f);
}

TEST(Preprocess, RejectsSettingsThatLeaveNothing) {
  const TransientCube raw = ramp_cube(1, 1, 8);
  PreprocessSettings s;
  s.trim_native_bins = 8;
  EXPECT_THROW(preprocess(raw, {}, s), InputError);
  s.trim_native_bins = 0;
  s.binning_log2 = 3;
  EXPECT_THROW(preprocess(raw, {}, s), InputError);
}

}  // namespace
}  // namespace nlos

namespace nlos {
namespace {

TEST(EchoWindow, SpansNearAndWeakerFarSurfaceAboveBackground) {
  std::vector<double> profile(400, 10.0);          // flat background
  for (int t = 0; t < 40; ++t) profile[t] = 1000;   // direct return, before first_bin
  for (int t = 100; t < 120; ++t) profile[t] = 200; // near surface
  for (int t = 250; t < 260; ++t) profile[t] = 40;  // weaker far surface after a quiet gap
  const EchoWindow w = find_echo_window(profile, 50);
  ASSERT_TRUE(w.found);
  EXPECT_EQ(w.strongest, 100);
  EXPECT_DOUBLE_EQ(w.background, 10);
  EXPECT_EQ(w.begin, 100);
  EXPECT_EQ(w.end, 260);
}

TEST(EchoWindow, SplitsIntoGroupsAtQuietGapsOfTheGivenLength) {
  std::vector<double> profile(400, 10.0);
  for (int t = 100; t < 120; ++t) profile[t] = 200;
  profile[125] = 200;                                // a 5-bin dip: same group
  for (int t = 250; t < 260; ++t) profile[t] = 40;  // 124 quiet bins before it
  const EchoWindow w = find_echo_window(profile, 50);
  const std::vector<BinRange> groups = split_echo_groups(profile, w, 50);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].begin, 100);
  EXPECT_EQ(groups[0].end, 126);
  EXPECT_EQ(groups[1].begin, 250);
  EXPECT_EQ(groups[1].end, 260);
  EXPECT_EQ(split_echo_groups(profile, w, 200).size(), 1u) << "no gap that long";
  EXPECT_TRUE(split_echo_groups(std::vector<double>(100, 3.0), find_echo_window(std::vector<double>(100, 3.0), 0), 5).empty());
}

TEST(EchoWindow, FlatProfileHasNoEcho) {
  EXPECT_FALSE(find_echo_window(std::vector<double>(100, 3.0), 10).found);
  EXPECT_FALSE(find_echo_window(std::vector<double>(100, 3.0), 200).found);
}

}  // namespace
}  // namespace nlos
