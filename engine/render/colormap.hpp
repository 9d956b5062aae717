// Colour maps for the pictures: value in [0, 1] -> 8-bit RGB.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace nlos {

enum class Colormap { Gray, Hot, Viridis, Magma };

Colormap parse_colormap(const std::string& name);  // throws InputError
const char* colormap_name(Colormap map);
std::array<std::uint8_t, 3> apply_colormap(Colormap map, double value);

}  // namespace nlos
