// Line plots and labelled picture grids for the PNG outputs that compare signals or
// reconstructions (text in the 5 x 7 bitmap font).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/png_writer.hpp"

namespace nlos {

using Colour = std::array<std::uint8_t, 3>;

struct PlotSeries {
  std::vector<double> values;
  Colour colour{0, 0, 0};
  std::string label;
  // Drawn on the scale of the panel's series at this index (its peak at the top) instead of its
  // own: a model laid over the data it fits. -1: its own peak at the top.
  int scale_of = -1;
};

struct PlotPanel {
  std::string title;
  std::vector<PlotSeries> series;  // all drawn against the same x axis, each scaled to its own maximum (or scale_of's)
  double x0 = 0, x_step = 1;       // axis label values: x of sample k is x0 + k * x_step
};

// Panels stacked vertically, each width x height pixels, with title, legend and x-axis ends.
RgbImage plot_panels(const std::vector<PlotPanel>& panels, int width = 640, int height = 180);

// Images in a grid with a caption above each; rows of `columns`.
RgbImage labelled_grid(const std::vector<RgbImage>& images, const std::vector<std::string>& captions, int columns);

// Draws `text` with its top-left corner at (x, y), each font pixel `scale` pixels wide.
void draw_text(RgbImage& image, int x, int y, const std::string& text, Colour colour, int scale = 2);

}  // namespace nlos
