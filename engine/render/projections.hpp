// Pictures of a volume: maximum-intensity projections and a depth map.
//
// Orientation follows the reference code's display: x is flipped (the wall is seen from the
// hidden side), y runs down the image. Images are scaled up by an integer factor so that a
// 64 x 64 scan is readable on screen.
#pragma once

#include <vector>

#include "core/volume.hpp"
#include "io/png_writer.hpp"
#include "render/colormap.hpp"

namespace nlos {

// A 2-D float image, row-major.
struct Image2d {
  int width = 0, height = 0;
  std::vector<float> values;
  float& at(int x, int y) { return values[static_cast<std::size_t>(y) * width + x]; }
  float at(int x, int y) const { return values[static_cast<std::size_t>(y) * width + x]; }
};

// front: max over z, image (x flipped, y); top: max over y, image (x flipped, z down);
// side: max over x, image (z, y).
Image2d project_front(const Volume& v);
Image2d project_top(const Volume& v);
Image2d project_side(const Volume& v);
// Resamples the depth axis (rows of a top view, columns of a side view) so that a pixel spans
// the same distance along depth as across the wall; each new pixel keeps the maximum of the
// slices it covers, so thin surfaces never vanish.
enum class DepthAxis { Rows, Columns };
Image2d to_physical_aspect(const Image2d& image, DepthAxis axis, double depth_voxel_m, double lateral_voxel_m);

// Maximum over depth in volume orientation (no flip), row-major [iy * nx + ix]: the front
// view the image metrics score.
std::vector<double> max_over_depth(const Volume& v);

// Depth (metres) of the maximum of each (x, y) column; NaN where that maximum is below
// `mask_fraction` of the volume's maximum.
Image2d depth_of_maximum(const Volume& v, double mask_fraction);

// Everything the pictures need from a volume, over a run of its depth slices: the three
// projections above and, per column of the front view, the slice of its maximum (the first
// one on ties). A few hundred kilobytes where the volume is tens of megabytes, so a device
// backend computes them next to the volume and sends back only these (host/stages/
// gpu_projections is the device twin of project_volume).
struct VolumeProjections {
  SliceRange slices;
  Image2d front, top, side;    // top and side span slices.count() along depth
  std::vector<int> peak_slice;  // front orientation (x flipped), absolute slice index
};
VolumeProjections project_volume(const Volume& v, SliceRange slices);
// depth_of_maximum from the projections: `geometry` gives the depth of a slice (its voxels
// are not read, so it may be a volume that stayed on a device).
Image2d depth_of_maximum(const VolumeProjections& p, const Volume& geometry, double mask_fraction);

struct RenderSettings {
  double gamma = 1.0;  // display value = (v / max)^gamma
  Colormap colormap = Colormap::Gray;
  double depth_mask_fraction = 0.2;
  int min_size = 256;  // images are enlarged by an integer factor to at least this size
};

// Normalises to the image's maximum, applies gamma and the colour map.
RgbImage render_intensity(const Image2d& image, const RenderSettings& s);
// Colours depth between the valid minimum and maximum; masked pixels are black.
RgbImage render_depth(const Image2d& depth, const RenderSettings& s);
// The integer factor that enlarges a width x height picture to at least `min_size` pixels.
int picture_upscale_factor(int width, int height, int min_size);
// Colours values from `lo` (the map's first colour) to `hi` (its last), clamped; NaN pixels
// are black. Enlarged like every picture to at least `min_size` pixels.
RgbImage render_scalar_map(const Image2d& image, double lo, double hi, Colormap map, int min_size);

}  // namespace nlos
