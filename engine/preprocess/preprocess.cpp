#include "preprocess/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/errors.hpp"

namespace nlos {

int round_half_up(double v) { return static_cast<int>(std::floor(v + 0.5)); }

void shift_by_tofgrid(TransientCube& cube, const std::vector<double>& tof_ps, PreprocessReport* report) {
  if (tof_ps.size() != cube.pixel_count())
    throw InputError("tofgrid has " + std::to_string(tof_ps.size()) + " entries, the cube has " +
                     std::to_string(cube.pixel_count()) + " scan points");
  const double bin_ps = cube.bin_width_s * 1e12;
  int lo = std::numeric_limits<int>::max(), hi = std::numeric_limits<int>::min();
  std::vector<float> tmp(cube.nt);
  for (std::size_t p = 0; p < cube.pixel_count(); ++p) {
    const long shift = static_cast<long>(std::floor(tof_ps[p] / bin_ps));
    lo = std::min<int>(lo, static_cast<int>(shift));
    hi = std::max<int>(hi, static_cast<int>(shift));
    float* tr = cube.counts.data() + p * cube.nt;
    const long nt = cube.nt;
    const long s = ((shift % nt) + nt) % nt;  // circshift(x, -shift): out[t] = in[t + shift]
    for (long t = 0; t < nt; ++t) tmp[t] = tr[(t + s) % nt];
    std::copy(tmp.begin(), tmp.end(), tr);
  }
  if (report) {
    report->tof_applied = true;
    report->tof_shift_min_bins = lo;
    report->tof_shift_max_bins = hi;
  }
}

void keep_leading_bins(TransientCube& cube, int n) {
  if (n <= 0) throw InputError("the number of time bins to keep must be > 0");
  if (n >= cube.nt) return;
  std::vector<float> out(cube.pixel_count() * n);
  for (std::size_t p = 0; p < cube.pixel_count(); ++p)
    std::copy_n(cube.counts.data() + p * cube.nt, n, out.data() + p * n);
  cube.counts.swap(out);
  cube.nt = n;
}

void bin_time(TransientCube& cube, int times) {
  for (int k = 0; k < times; ++k) {
    const int nt = cube.nt / 2;
    if (nt < 1) throw InputError("temporal binning leaves no time bins");
    std::vector<float> out(cube.pixel_count() * nt);
    for (std::size_t p = 0; p < cube.pixel_count(); ++p) {
      const float* in = cube.counts.data() + p * cube.nt;
      float* o = out.data() + p * nt;
      for (int t = 0; t < nt; ++t) o[t] = in[2 * t] + in[2 * t + 1];
    }
    cube.counts.swap(out);
    cube.nt = nt;
    cube.bin_width_s *= 2;
  }
}

void zero_leading_bins(TransientCube& cube, int n) {
  n = std::min(n, cube.nt);
  if (n <= 0) return;
  for (std::size_t p = 0; p < cube.pixel_count(); ++p)
    std::fill_n(cube.counts.data() + p * cube.nt, n, 0.0f);
}

TransientCube preprocess(const TransientCube& raw, const std::vector<double>& tof_ps,
                         const PreprocessSettings& s, PreprocessReport* report) {
  if (s.binning_log2 < 0 || s.binning_log2 > 16) throw InputError("temporal binning must be a power of two between 1 and 65536");
  if (s.trim_native_bins < 0) throw InputError("--trim-bins must be >= 0");
  TransientCube cube = raw;
  PreprocessReport local;
  PreprocessReport& r = report ? *report : local;
  if (!tof_ps.empty()) shift_by_tofgrid(cube, tof_ps, &r);
  if (s.keep_bins) keep_leading_bins(cube, *s.keep_bins);
  if ((cube.nt >> s.binning_log2) < 2) {
    std::ostringstream msg;
    msg << "binning x" << (1 << s.binning_log2) << " leaves fewer than 2 of the " << cube.nt << " time bins";
    throw InputError(msg.str());
  }
  int trim = s.trim_native_bins;
  bin_time(cube, s.binning_log2);
  for (int k = 0; k < s.binning_log2; ++k) trim = round_half_up(trim / 2.0);
  if (trim >= cube.nt) {
    std::ostringstream msg;
    msg << "--trim-bins " << s.trim_native_bins << " zeroes every time bin of the capture";
    throw InputError(msg.str());
  }
  zero_leading_bins(cube, trim);
  r.binning_factor = 1 << s.binning_log2;
  r.trimmed_bins = trim;
  r.counts_after = cube.total_counts();
  if (!(r.counts_after > 0))
    throw InputError("no photon counts remain after zeroing the first " + std::to_string(s.trim_native_bins) + " native bins");
  return cube;
}

}  // namespace nlos
