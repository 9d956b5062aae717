// A number written as text, read whole: flag values, scene keys, IRF widths. "1e5" is a number,
// "5x", "", "nan" and "inf" are not; callers add their own bounds and name the setting in the error.
#pragma once

#include <cmath>
#include <optional>
#include <string>

namespace nlos {

inline std::optional<double> finite_number(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace nlos
