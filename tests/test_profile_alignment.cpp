// The shared profile aligned in time (profile_alignment.hpp, SblSettings::align_neighbours_bins):
// a window's onset, the lag between two windows and the shift, against hand-computed values;
// what the option is for is tested on a point scene in test_sbl_lct.
#include <algorithm>
#include <vector>

#include "deconv/profile_alignment.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

TEST(ProfileAlignment, TheOnsetIsWhereTheFirstFifthOfThePositiveCountsHasArrived) {
  // Positive parts 0, 1, 0, 3, 4, 2 (the -5 counts nothing): total 10, a fifth 2, reached at bin 3.
  const std::vector<double> v = {0, 1, -5, 3, 4, 2};
  EXPECT_EQ(window_onset_bin(v.data(), 6), 3);
  // Exactly a fifth at bin 1: 2 of 10.
  const std::vector<double> w = {0, 2, 0, 0, 8};
  EXPECT_EQ(window_onset_bin(w.data(), 5), 1);
  const std::vector<double> nothing = {0, -1, 0};
  EXPECT_EQ(window_onset_bin(nothing.data(), 3), 0) << "no positive counts: no shift";
}

TEST(ProfileAlignment, TheLagOfAShiftedCopyIsItsShiftWithinTheLargestAllowed) {
  std::vector<double> own(40, 0.0);
  for (int t = 10; t < 20; ++t) own[t] = 20 - t;  // a step at bin 10 that decays
  const int own_onset = window_onset_bin(own.data(), 40);
  EXPECT_EQ(own_onset, 11) << "10 + 9 = 19 of 55 counts by bin 11, a fifth being 11";
  for (int shift : {-6, -1, 0, 3, 7}) {
    std::vector<double> other(40, 0.0);
    for (int t = 0; t < 40; ++t)
      if (t - shift >= 0 && t - shift < 40) other[t] = own[t - shift];
    EXPECT_EQ(onset_lag(own_onset, other.data(), 40, 8), shift) << shift;
    EXPECT_EQ(onset_lag(own_onset, other.data(), 40, 2), std::clamp(shift, -2, 2)) << "clamped: " << shift;
    shift_window(other, onset_lag(own_onset, other.data(), 40, 8));
    EXPECT_EQ(other, own) << "shifted back onto the pixel's: " << shift;
  }
}

TEST(ProfileAlignment, TheShiftFillsWithZerosWhatLeavesTheWindow) {
  std::vector<double> v = {1, 2, 3, 4};
  shift_window(v, 1);  // one bin late: moved one bin earlier
  EXPECT_EQ(v, (std::vector<double>{2, 3, 4, 0}));
  shift_window(v, -2);
  EXPECT_EQ(v, (std::vector<double>{0, 0, 2, 3}));
  shift_window(v, 0);
  EXPECT_EQ(v, (std::vector<double>{0, 0, 2, 3}));
  shift_window(v, 9);
  EXPECT_EQ(v, (std::vector<double>{0, 0, 0, 0})) << "a shift past the window leaves nothing";
}

}  // namespace
}  // namespace nlos
