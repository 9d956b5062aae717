#include "render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/bitmap_font.hpp"

namespace nlos {
namespace {

void put(RgbImage& img, int x, int y, Colour c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::copy(c.begin(), c.end(), img.pixel(x, y));
}

void line(RgbImage& img, int x0, int y0, int x1, int y1, Colour c) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    put(img, x0, y0, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) { err += dy; x0 += sx; }
    if (e2 <= dx) { err += dx; y0 += sy; }
  }
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

void draw_text(RgbImage& img, int x, int y, const std::string& text, Colour colour, int scale) {
  int cx = x;
  for (char ch : text) {
    std::array<std::uint8_t, kGlyphHeight> rows;
    if (glyph_rows(ch, rows))
      for (int gy = 0; gy < kGlyphHeight; ++gy)
        for (int gx = 0; gx < kGlyphWidth; ++gx)
          if (glyph_pixel(rows, gx, gy))
            for (int sy = 0; sy < scale; ++sy)
              for (int sx = 0; sx < scale; ++sx) put(img, cx + gx * scale + sx, y + gy * scale + sy, colour);
    cx += (kGlyphWidth + 1) * scale;
  }
}

RgbImage plot_panels(const std::vector<PlotPanel>& panels, int width, int height) {
  RgbImage img(width, height * static_cast<int>(std::max<std::size_t>(1, panels.size())));
  std::fill(img.rgb.begin(), img.rgb.end(), 255);
  const Colour axis{90, 90, 90};
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const PlotPanel& panel = panels[p];
    const int top = static_cast<int>(p) * height;
    const int left = 12, right = width - 12, plot_top = top + 22, plot_bottom = top + height - 20;
    draw_text(img, left, top + 4, panel.title, {0, 0, 0});
    int legend_x = right;
    for (auto it = panel.series.rbegin(); it != panel.series.rend(); ++it) {
      legend_x -= static_cast<int>(it->label.size() + 3) * 12;
      line(img, legend_x, top + 10, legend_x + 18, top + 10, it->colour);
      draw_text(img, legend_x + 22, top + 4, it->label, it->colour);
    }
    line(img, left, plot_bottom, right, plot_bottom, axis);
    line(img, left, plot_top, left, plot_bottom, axis);
    std::size_t n = 0;
    for (const auto& s : panel.series) n = std::max(n, s.values.size());
    if (n < 2) continue;
    draw_text(img, left, plot_bottom + 4, format_number(panel.x0), axis);
    const std::string end = format_number(panel.x0 + (n - 1) * panel.x_step);
    draw_text(img, right - static_cast<int>(end.size()) * 12, plot_bottom + 4, end, axis);
    for (const auto& s : panel.series) {
      const bool shared = s.scale_of >= 0 && s.scale_of < static_cast<int>(panel.series.size()) &&
                          !panel.series[s.scale_of].values.empty();
      const std::vector<double>& scale = shared ? panel.series[s.scale_of].values : s.values;
      const double peak = *std::max_element(scale.begin(), scale.end());
      if (!(peak > 0)) continue;
      int px = -1, py = -1;
      for (std::size_t k = 0; k < s.values.size(); ++k) {
        const int x = left + static_cast<int>(std::lround((right - left) * static_cast<double>(k) / (n - 1)));
        const double height = std::clamp(s.values[k] / peak, 0.0, 1.0);  // a shared scale can be exceeded
        const int y = plot_bottom - static_cast<int>(std::lround((plot_bottom - plot_top) * height));
        if (px >= 0) line(img, px, py, x, y, s.colour);
        px = x;
        py = y;
      }
    }
  }
  return img;
}

RgbImage labelled_grid(const std::vector<RgbImage>& images, const std::vector<std::string>& captions, int columns) {
  int cell_w = 0, cell_h = 0;
  for (const auto& im : images) {
    cell_w = std::max(cell_w, im.width);
    cell_h = std::max(cell_h, im.height);
  }
  constexpr int kCaption = 22, kGap = 6;
  const int rows = (static_cast<int>(images.size()) + columns - 1) / columns;
  RgbImage out(columns * (cell_w + kGap) + kGap, rows * (cell_h + kCaption + kGap) + kGap);
  std::fill(out.rgb.begin(), out.rgb.end(), 255);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const int cx = kGap + static_cast<int>(i % columns) * (cell_w + kGap);
    const int cy = kGap + static_cast<int>(i / columns) * (cell_h + kCaption + kGap);
    if (i < captions.size()) draw_text(out, cx, cy + 3, captions[i], {0, 0, 0});
    const RgbImage& im = images[i];
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const std::uint8_t* src = const_cast<RgbImage&>(im).pixel(x, y);
        std::copy(src, src + 3, out.pixel(cx + x, cy + kCaption + y));
      }
  }
  return out;
}

}  // namespace nlos
