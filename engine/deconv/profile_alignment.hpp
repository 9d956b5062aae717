// The shared profile aligned in time (SblSettings::align_neighbours_bins, an option).
//
// Why. The shared profile (SharedProfile, sbl.hpp) pools the evidence of a pixel's grid
// neighbours as if their returns came at the same bins. Behind a flat surface facing the wall
// they nearly do; behind a point, a tilted surface or a surface's edge they do not: a point at
// 0.5 m returns up to 10 bins of 16 ps apart at neighbouring wall points 0.7 m to its side
// (2 x 3.1 cm x x / r on a 32 x 32 grid of 1 m), so the pooled support is the union of the
// shifted returns and every pixel's posterior spreads over it. Shifting each neighbour's
// window so that its onset falls on the pixel's own before pooling keeps the support where
// the pixel's light is.
//
// How. A window's onset is the first bin by which the positive part of its background-free
// counts has gathered kOnsetFraction of its sum: a fraction rather than a threshold on the
// peak, so that behind a broad IRF, where the rise spans tens of bins, the noise of a few
// bins moves it little; the first fifth, so that a second, farther object in the same window
// decides it less than it would the centroid. (Aligning by the cross-correlation of the
// whole windows was tried first: it follows the bulk of an extended surface's return, not
// its onset, and widened the flat letters; docs/restoration_evaluation.md.)
#pragma once

#include <vector>

namespace nlos {

inline constexpr double kOnsetFraction = 0.2;

// The first bin of values[0 .. n) by which the sum of its positive parts reaches
// kOnsetFraction of their total; 0 when nothing is positive.
int window_onset_bin(const double* values, int n);

// How many bins later `other`'s onset falls than `own_onset` (the pixel's window_onset_bin,
// found once for all its neighbours), clamped to [-max_lag, max_lag].
int onset_lag(int own_onset, const double* other, int n, int max_lag);

// values[t] <- values[t + lag] for t in [0, n), zero where t + lag leaves the window: a
// window whose onset is `lag` bins late moved onto the pixel's.
void shift_window(std::vector<double>& values, int lag);

}  // namespace nlos
