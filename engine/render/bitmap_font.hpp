// A 5 x 7 bitmap font (A-Z, 0-9 and a few signs): the built-in letters of the simulator and
// the labels of plots.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace nlos {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;

// Row-major bits, row 0 at the top, bit 4 the leftmost column. False if the font lacks `c`
// (lower case maps to upper case).
bool glyph_rows(char c, std::array<std::uint8_t, kGlyphHeight>& rows);
bool glyph_pixel(const std::array<std::uint8_t, kGlyphHeight>& rows, int x, int y);

}  // namespace nlos
