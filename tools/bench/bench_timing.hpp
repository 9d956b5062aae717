// Timing helpers shared by the benchmark programs.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace nlos::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Median wall time of `repeats` calls of f.
template <typename F>
double median_time(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    f();
    t.push_back(seconds_since(t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// One line naming the vector instructions the CPU code was built for (NLOS_NATIVE_ARCH): the
// figures of a run belong to a machine and a build, and both change the CPU timings.
inline void print_cpu_build() {
  std::printf("CPU code built for: %s\n", Eigen::SimdInstructionSetsInUse());
}

}  // namespace nlos::bench
