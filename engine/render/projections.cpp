#include "render/projections.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nlos {
namespace {

Image2d make(int w, int h, float fill) {
  Image2d img;
  img.width = w;
  img.height = h;
  img.values.assign(static_cast<std::size_t>(w) * h, fill);
  return img;
}

int upscale_factor(const Image2d& img, int min_size) { return picture_upscale_factor(img.width, img.height, min_size); }

RgbImage colourise(const Image2d& img, int factor, const auto& colour_of) {
  RgbImage out(img.width * factor, img.height * factor);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const auto c = colour_of(img.at(x / factor, y / factor));
      std::copy(c.begin(), c.end(), out.pixel(x, y));
    }
  return out;
}

}  // namespace

int picture_upscale_factor(int width, int height, int min_size) {
  const int longest = std::max(width, height);
  return std::max(1, (min_size + longest - 1) / std::max(1, longest));
}

VolumeProjections project_volume(const Volume& v, SliceRange r) {
  VolumeProjections p;
  p.slices = r;
  p.front = make(v.nx, v.ny, 0.0f);
  p.top = make(v.nx, r.count(), 0.0f);
  p.side = make(r.count(), v.ny, 0.0f);
  p.peak_slice.assign(static_cast<std::size_t>(v.nx) * v.ny, r.first);
  std::vector<float> peak(p.peak_slice.size(), -std::numeric_limits<float>::infinity());
  for (int z = r.first; z <= r.last; ++z)
    for (int y = 0; y < v.ny; ++y)
      for (int x = 0; x < v.nx; ++x) {
        const float val = v.at(z, y, x);
        const int fx = v.nx - 1 - x;
        float& f = p.front.at(fx, y);
        f = std::max(f, val);
        float& t = p.top.at(fx, z - r.first);
        t = std::max(t, val);
        float& s = p.side.at(z - r.first, y);
        s = std::max(s, val);
        const std::size_t i = static_cast<std::size_t>(y) * v.nx + fx;
        if (val > peak[i]) {
          peak[i] = val;
          p.peak_slice[i] = z;
        }
      }
  return p;
}

Image2d project_front(const Volume& v) { return project_volume(v, {0, v.nz - 1}).front; }
Image2d project_top(const Volume& v) { return project_volume(v, {0, v.nz - 1}).top; }
Image2d project_side(const Volume& v) { return project_volume(v, {0, v.nz - 1}).side; }

std::vector<double> max_over_depth(const Volume& v) {
  std::vector<double> f(static_cast<std::size_t>(v.ny) * v.nx, 0.0);
  for (int z = 0; z < v.nz; ++z)
    for (int y = 0; y < v.ny; ++y)
      for (int x = 0; x < v.nx; ++x) {
        double& p = f[static_cast<std::size_t>(y) * v.nx + x];
        p = std::max<double>(p, v.at(z, y, x));
      }
  return f;
}

Image2d to_physical_aspect(const Image2d& img, DepthAxis axis, double depth_voxel_m, double lateral_voxel_m) {
  const int depth_len = axis == DepthAxis::Rows ? img.height : img.width;
  const int target = std::max(1, static_cast<int>(std::lround(depth_len * depth_voxel_m / lateral_voxel_m)));
  Image2d out = axis == DepthAxis::Rows ? make(img.width, target, 0.0f) : make(target, img.height, 0.0f);
  for (int k = 0; k < target; ++k) {
    // source slices [first, last] fall into output pixel k
    const int first = static_cast<int>(static_cast<long long>(k) * depth_len / target);
    const int last = std::max(first, static_cast<int>(static_cast<long long>(k + 1) * depth_len / target) - 1);
    for (int s = first; s <= last; ++s) {
      if (axis == DepthAxis::Rows)
        for (int x = 0; x < img.width; ++x) out.at(x, k) = std::max(out.at(x, k), img.at(x, s));
      else
        for (int y = 0; y < img.height; ++y) out.at(k, y) = std::max(out.at(k, y), img.at(s, y));
    }
  }
  return out;
}

Image2d depth_of_maximum(const VolumeProjections& p, const Volume& geometry, double mask_fraction) {
  // The front view holds each column's maximum, so its largest value is the maximum over the
  // projected slices.
  float global = 0;
  for (float f : p.front.values) global = std::max(global, f);
  Image2d depth = make(p.front.width, p.front.height, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < depth.values.size(); ++i)
    if (global > 0 && p.front.values[i] >= mask_fraction * global)
      depth.values[i] = static_cast<float>(geometry.depth_of_slice(p.peak_slice[i]));
  return depth;
}

Image2d depth_of_maximum(const Volume& v, double mask_fraction) {
  return depth_of_maximum(project_volume(v, {0, v.nz - 1}), v, mask_fraction);
}

RgbImage render_intensity(const Image2d& img, const RenderSettings& s) {
  float peak = 0;
  for (float v : img.values) peak = std::max(peak, v);
  const double scale = peak > 0 ? 1.0 / peak : 0.0;
  return colourise(img, upscale_factor(img, s.min_size), [&](float v) {
    return apply_colormap(s.colormap, std::pow(std::max(0.0, v * scale), s.gamma));
  });
}

RgbImage render_depth(const Image2d& depth, const RenderSettings& s) {
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  for (float d : depth.values)
    if (std::isfinite(d)) {
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  // The depth map always uses a colour map with a clear order; gray would hide the scale.
  const Colormap map = s.colormap == Colormap::Gray ? Colormap::Viridis : s.colormap;
  return render_scalar_map(depth, lo, hi, map, s.min_size);  // one depth only: its first colour
}

RgbImage render_scalar_map(const Image2d& image, double lo, double hi, Colormap map, int min_size) {
  const double span = hi > lo ? hi - lo : 1.0;
  return colourise(image, upscale_factor(image, min_size), [&](float v) -> std::array<std::uint8_t, 3> {
    if (!std::isfinite(v)) return {0, 0, 0};
    return apply_colormap(map, std::clamp((v - lo) / span, 0.0, 1.0));
  });
}

}  // namespace nlos
