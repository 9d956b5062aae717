// Hidden scenes for the simulator, described by a one-line SPEC: objects joined by '+', each
// `KIND[:NAME],key=value,...`:
//   letter:E        a built-in 5x7 letter (A-Z, 0-9)
//   mask:FILE.png   a PNG albedo mask (grey level = albedo)
//   plane           a uniform square
//   point           a single point (keys x, y, z, albedo)
// keys (metres and degrees): depth (of the object's centre, default 0.6), size (height of
// letters/masks, side of planes, default 0.4), x, y (centre, default 0), tilt_x (rotation
// about the x axis: depth changes along y), tilt_y (about the y axis: depth changes along x),
// albedo (default 1). Example: "letter:S,depth=0.5,x=-0.1+letter:U,depth=0.9,x=0.12".
#pragma once

#include <string>
#include <vector>

#include "sim/confocal_forward.hpp"

namespace nlos {

struct SceneObject {
  enum class Kind { Letter, Mask, Plane, Point } kind = Kind::Letter;
  std::string name;  // letter, or mask path
  double depth = 0.6, size = 0.4, x = 0, y = 0, tilt_x_deg = 0, tilt_y_deg = 0, albedo = 1;
};

std::vector<SceneObject> parse_scene(const std::string& spec);  // throws InputError

// Ground truth on the scan grid, row-major [iy * n + ix] (volume orientation, no display flip):
// the albedo of the nearest surface seen straight from each wall point, and its depth
// (NaN where there is none).
struct SceneTruth {
  int n = 0;
  std::vector<float> albedo;
  std::vector<float> depth_m;
};

struct SampledScene {
  std::vector<ScenePoint> points;
  SceneTruth truth;
};

// Samples every object into points at surface_sample_step(scan) (the transients) and its truth
// images at a quarter of the scan spacing.
SampledScene sample_scene(const std::vector<SceneObject>& objects, const ScanSettings& scan);

}  // namespace nlos
