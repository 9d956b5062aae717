#include "sim/scene.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "core/number_text.hpp"
#include "io/png_writer.hpp"
#include "render/bitmap_font.hpp"

namespace nlos {
namespace {

// More samples than this per object would take gigabytes and minutes; no step a capture's bins
// ask for comes near it (a 1 m plane at 8 ps bins: 2.8 million).
constexpr double kMaxSurfaceSamples = 5e7;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

double number(const std::string& key, const std::string& value) {
  const std::optional<double> v = finite_number(value);
  if (!v) throw InputError("--scene: '" + key + "=" + value + "' is not a number");
  return *v;
}

// Albedo of an object at local coordinates (u right, v up) in [-0.5, 0.5] x [-0.5, 0.5] of its
// bounding box (height = size).
struct Shape {
  SceneObject::Kind kind;
  std::array<std::uint8_t, kGlyphHeight> glyph{};
  RgbImage mask;
  double aspect = 1;  // width / height
  double albedo_at(double u, double v) const {
    if (std::abs(u) > 0.5 || std::abs(v) > 0.5) return 0;
    switch (kind) {
      case SceneObject::Kind::Letter: {
        const int gx = static_cast<int>(std::floor((u + 0.5) * kGlyphWidth));
        const int gy = static_cast<int>(std::floor((0.5 - v) * kGlyphHeight));
        return glyph_pixel(glyph, std::min(gx, kGlyphWidth - 1), std::min(gy, kGlyphHeight - 1)) ? 1.0 : 0.0;
      }
      case SceneObject::Kind::Mask: {
        const int px = std::min(mask.width - 1, static_cast<int>((u + 0.5) * mask.width));
        const int py = std::min(mask.height - 1, static_cast<int>((0.5 - v) * mask.height));
        const std::uint8_t* c = const_cast<RgbImage&>(mask).pixel(px, py);
        return (0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]) / 255.0;
      }
      default: return 1.0;
    }
  }
};

}  // namespace

std::vector<SceneObject> parse_scene(const std::string& spec) {
  if (spec.empty()) throw InputError("--scene is empty");
  if (spec.back() == '+') throw InputError("--scene: empty object after the last '+' in '" + spec + "'");
  std::vector<SceneObject> objects;
  for (const std::string& part : split(spec, '+')) {
    const std::vector<std::string> fields = split(part, ',');
    if (fields.empty() || fields[0].empty()) throw InputError("--scene: empty object in '" + spec + "'");
    SceneObject o;
    const std::string head = fields[0];
    const auto colon = head.find(':');
    const std::string kind = head.substr(0, colon);
    o.name = colon == std::string::npos ? "" : head.substr(colon + 1);
    if (kind == "letter") {
      o.kind = SceneObject::Kind::Letter;
      std::array<std::uint8_t, kGlyphHeight> rows;
      if (o.name.size() != 1 || !glyph_rows(o.name[0], rows))
        throw InputError("--scene: letter:" + o.name + " is not a built-in letter (A-Z, 0-9)");
    } else if (kind == "mask") {
      o.kind = SceneObject::Kind::Mask;
      if (o.name.empty()) throw InputError("--scene: mask needs a PNG path (mask:FILE.png)");
    } else if (kind == "plane") {
      o.kind = SceneObject::Kind::Plane;
    } else if (kind == "point") {
      o.kind = SceneObject::Kind::Point;
    } else {
      throw InputError("--scene: unknown object '" + kind + "' (expected letter, mask, plane or point)");
    }
    for (std::size_t i = 1; i < fields.size(); ++i) {
      const auto eq = fields[i].find('=');
      if (eq == std::string::npos) throw InputError("--scene: expected key=value, got '" + fields[i] + "'");
      const std::string key = fields[i].substr(0, eq), value = fields[i].substr(eq + 1);
      const double v = number(key, value);
      if (key == "depth" || key == "z") o.depth = v;
      else if (key == "size") o.size = v;
      else if (key == "x") o.x = v;
      else if (key == "y") o.y = v;
      else if (key == "tilt_x") o.tilt_x_deg = v;
      else if (key == "tilt_y") o.tilt_y_deg = v;
      else if (key == "albedo") o.albedo = v;
      else throw InputError("--scene: unknown key '" + key + "' (depth, size, x, y, tilt_x, tilt_y, albedo)");
    }
    if (!(o.depth > 0)) throw InputError("--scene: depth must be > 0 (objects stand in front of the wall)");
    if (!(o.size > 0)) throw InputError("--scene: size must be > 0");
    if (o.albedo < 0) throw InputError("--scene: albedo must be >= 0");
    // At 90 degrees an object is edge-on to the wall; beyond, it faces away from it.
    if (!(std::abs(o.tilt_x_deg) < 90) || !(std::abs(o.tilt_y_deg) < 90))
      throw InputError("--scene: tilt_x and tilt_y must lie strictly between -90 and 90 degrees (the object faces the wall)");
    objects.push_back(o);
  }
  return objects;
}

SampledScene sample_scene(const std::vector<SceneObject>& objects, const ScanSettings& scan) {
  SampledScene out;
  const int n = scan.n;
  const double w = scan.wall_half_width_m;
  out.truth.n = n;
  out.truth.albedo.assign(static_cast<std::size_t>(n) * n, 0.0f);
  out.truth.depth_m.assign(static_cast<std::size_t>(n) * n, std::numeric_limits<float>::quiet_NaN());
  const double spacing = scan_spacing(scan);
  // The truth images come from a lattice at a quarter of the scan step, whatever step the
  // transients are sampled at, so that finer sampling changes the light, not what is scored.
  const double truth_step = spacing / 4, step = surface_sample_step(scan);
  if (!(step > 0) || !std::isfinite(step)) throw InputError("the surface sampling step must be a positive length");

  auto record_truth = [&](double x, double y, double z, double albedo) {
    const int ix = static_cast<int>(std::lround((x + w) / spacing));
    const int iy = static_cast<int>(std::lround((y + w) / spacing));
    if (ix < 0 || iy < 0 || ix >= n || iy >= n || albedo <= 0) return;
    const std::size_t i = static_cast<std::size_t>(iy) * n + ix;
    if (std::isnan(out.truth.depth_m[i]) || z < out.truth.depth_m[i] - 1e-9) {
      out.truth.depth_m[i] = static_cast<float>(z);
      out.truth.albedo[i] = static_cast<float>(albedo);
    } else if (std::abs(z - out.truth.depth_m[i]) <= 1e-9) {
      out.truth.albedo[i] = std::max(out.truth.albedo[i], static_cast<float>(albedo));
    }
  };

  for (const SceneObject& o : objects) {
    if (o.kind == SceneObject::Kind::Point) {
      out.points.push_back({o.x, o.y, o.depth, o.albedo});
      record_truth(o.x, o.y, o.depth, o.albedo);
      continue;
    }
    Shape shape;
    shape.kind = o.kind;
    if (o.kind == SceneObject::Kind::Letter) {
      glyph_rows(o.name[0], shape.glyph);
      shape.aspect = static_cast<double>(kGlyphWidth) / kGlyphHeight;
    } else if (o.kind == SceneObject::Kind::Mask) {
      shape.mask = read_png(o.name);
      shape.aspect = static_cast<double>(shape.mask.width) / shape.mask.height;
    }
    const double height = o.size, width = o.size * shape.aspect;
    const double ax = o.tilt_x_deg * M_PI / 180, ay = o.tilt_y_deg * M_PI / 180;
    // Plane axes: e_u (the object's right) rotated about y, e_v (its up) rotated about x.
    // Right is -x and up is -y so that objects read as intended in front.png, whose display
    // convention (the reference's) flips x and puts y = -w at the top, as on the measured data.
    const double eu[3] = {-std::cos(ay), 0, std::sin(ay)};
    const double ev[3] = {0, -std::cos(ax), std::sin(ax)};
    // Places samples on a lattice of the given step over the object; `emit` gets the sample's
    // position, albedo and area in scan cells.
    auto sample_lattice = [&](double lattice_step, const auto& emit) {
      const double nu_wanted = std::ceil(width / lattice_step), nv_wanted = std::ceil(height / lattice_step);
      if (nu_wanted * nv_wanted > kMaxSurfaceSamples)
        throw InputError("a surface step of " + std::to_string(lattice_step * 1e3) + " mm samples an object " +
                         std::to_string(width) + " m x " + std::to_string(height) + " m at more than " +
                         std::to_string(static_cast<long>(kMaxSurfaceSamples)) + " points; give a larger --surface-step");
      const int nu = std::max(1, static_cast<int>(nu_wanted)), nv = std::max(1, static_cast<int>(nv_wanted));
      const double area = (width / nu) * (height / nv) / (spacing * spacing);  // per sample, in scan cells
      for (int iv = 0; iv < nv; ++iv)
        for (int iu = 0; iu < nu; ++iu) {
          const double u = (iu + 0.5) / nu - 0.5, v = (iv + 0.5) / nv - 0.5;
          const double a = shape.albedo_at(u, v) * o.albedo;
          if (a <= 0) continue;
          const double lu = u * width, lv = v * height;
          const double px = o.x + lu * eu[0] + lv * ev[0];
          const double py = o.y + lu * eu[1] + lv * ev[1];
          const double pz = o.depth + lu * eu[2] + lv * ev[2];
          if (!(pz > 0)) continue;  // behind the wall
          emit(px, py, pz, a, area);
        }
    };
    auto add_point = [&](double px, double py, double pz, double a, double area) {
      out.points.push_back({px, py, pz, a * area});
    };
    auto add_truth = [&](double px, double py, double pz, double a, double) { record_truth(px, py, pz, a); };
    if (step == truth_step) {
      sample_lattice(step, [&](double px, double py, double pz, double a, double area) {
        add_point(px, py, pz, a, area);
        add_truth(px, py, pz, a, area);
      });
    } else {
      sample_lattice(step, add_point);
      sample_lattice(truth_step, add_truth);
    }
  }
  if (out.points.empty()) throw InputError("--scene holds no visible surface");
  return out;
}

}  // namespace nlos
