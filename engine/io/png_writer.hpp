// 8-bit RGB images and their PNG encoding (libpng).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace nlos {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes a pixel, row 0 at the top

  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* pixel(int x, int y) { return rgb.data() + (static_cast<std::size_t>(y) * width + x) * 3; }
};

void write_png(const std::string& path, const RgbImage& image);  // throws InputError
RgbImage read_png(const std::string& path);                      // for tests and tools

}  // namespace nlos
