// Physical constants, with the values the field's reference code uses so that our volumes
// match it to rounding error.
#pragma once

namespace nlos {

inline constexpr double kSpeedOfLight = 3e8;  // m/s, as in the reference code (not 299792458)

}  // namespace nlos
