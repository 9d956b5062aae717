#include "core/transient_cube.hpp"

#include <cmath>
#include <sstream>

#include "core/constants.hpp"
#include "core/errors.hpp"

namespace nlos {

TransientCube::TransientCube(int nx_, int ny_, int nt_, double bin_width_s_,
                             double wall_half_width_m_)
    : nx(nx_), ny(ny_), nt(nt_), bin_width_s(bin_width_s_),
      wall_half_width_m(wall_half_width_m_),
      counts(static_cast<std::size_t>(nx_) * ny_ * nt_, 0.0f) {}

double TransientCube::total_counts() const {
  double sum = 0.0;
  for (float c : counts) sum += c;
  return sum;
}

std::vector<double> TransientCube::temporal_profile() const {
  std::vector<double> profile(nt, 0.0);
  for (std::size_t p = 0; p < pixel_count(); ++p) {
    const float* tr = counts.data() + p * nt;
    for (int t = 0; t < nt; ++t) profile[t] += tr[t];
  }
  return profile;
}

double TransientCube::range_m() const { return nt * kSpeedOfLight * bin_width_s; }

void TransientCube::validate(const std::string& what) const {
  if (nx <= 0 || ny <= 0 || nt <= 0) {
    std::ostringstream msg;
    msg << what << ": empty cube (" << nx << " x " << ny << " x " << nt << ")";
    throw InputError(msg.str());
  }
  if (counts.size() != static_cast<std::size_t>(nx) * ny * nt)
    throw InputError(what + ": cube size does not match its shape");
  if (!(bin_width_s > 0.0) || !std::isfinite(bin_width_s))
    throw InputError(what + ": time-bin width must be > 0 seconds (got " +
                     std::to_string(bin_width_s) + ")");
  if (!(wall_half_width_m > 0.0) || !std::isfinite(wall_half_width_m))
    throw InputError(what + ": wall half-width must be > 0 metres (got " +
                     std::to_string(wall_half_width_m) + ")");
  bool any_positive = false;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const float c = counts[i];
    if (!std::isfinite(c)) {
      const std::size_t t = i % nt, p = i / nt;
      std::ostringstream msg;
      msg << what << ": non-finite count (" << (std::isnan(c) ? "NaN" : "Inf") << ") at x="
          << p / ny << " y=" << p % ny << " t=" << t;
      throw InputError(msg.str());
    }
    if (c < 0.0f) {
      const std::size_t t = i % nt, p = i / nt;
      std::ostringstream msg;
      msg << what << ": negative photon count " << c << " at x=" << p / ny << " y=" << p % ny
          << " t=" << t;
      throw InputError(msg.str());
    }
    any_positive = any_positive || c > 0.0f;
  }
  if (!any_positive) throw InputError(what + ": the cube holds no photon counts (all zero)");
}

}  // namespace nlos
