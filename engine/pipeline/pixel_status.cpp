#include "pipeline/pixel_status.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "core/errors.hpp"
#include "io/npy.hpp"
#include "render/plot.hpp"
#include "render/projections.hpp"

namespace nlos {
namespace {

constexpr int kMinPictureSize = RenderSettings{}.min_size;  // enlarged like the volume's pictures
constexpr float kFitChi2MapTop = 3.0f;  // the fit map's scale, 0 to 3: 1 (the photon noise) a third up

// One colour per PixelState code, chosen to read apart at a glance: grey for nothing to do,
// green for done, orange for stopped early, red for failed, blue for the non-iterative baselines.
constexpr std::array<Colour, kPixelStateNames.size()> kStateColours = {
    Colour{70, 70, 70}, Colour{40, 170, 70}, Colour{240, 150, 20}, Colour{220, 30, 30}, Colour{50, 110, 220}};
constexpr std::array<const char*, kPixelStateNames.size()> kStateLabels = {"EMPTY", "CONVERGED", "AT ITER CAP",
                                                                           "FALLBACK", "RESTORED"};
static_assert(static_cast<std::size_t>(PixelState::Restored) + 1 == kPixelStateNames.size(), "a name per PixelState");

int state_code(PixelState s) { return static_cast<int>(s); }

// The profile map's classes, indexed by echo_from_neighbourhood + 2 * starved: light grey for
// a window restored on its own profile, purple for one too dim alone (restored on its
// neighbourhood's echo), teal for a photon-starved one (learned over a wider neighbourhood),
// plum for both.
constexpr std::array<Colour, 4> kProfileColours = {Colour{205, 205, 205}, Colour{150, 80, 200}, Colour{0, 165, 160},
                                                   Colour{120, 40, 90}};
constexpr std::array<const char*, 4> kProfileLabels = {"OWN PROFILE", "DIM ALONE", "STARVED", "DIM, STARVED"};
int profile_code(bool echo_from_neighbourhood, bool starved) { return (echo_from_neighbourhood ? 1 : 0) + (starved ? 2 : 0); }
int profile_code(const PixelRestoration& p) { return profile_code(p.echo_from_neighbourhood, p.starved); }

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// A channel as an image in front.png's orientation (x flipped, y down); empty pixels NaN so
// that they render black.
Image2d channel_map(const std::vector<PixelRestoration>& pixels, int nx, int ny, float (*value)(const PixelRestoration&)) {
  Image2d img;
  img.width = nx;
  img.height = ny;
  img.values.assign(static_cast<std::size_t>(nx) * ny, std::numeric_limits<float>::quiet_NaN());
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y) {
      const PixelRestoration& p = pixels[static_cast<std::size_t>(x) * ny + y];
      if (p.state != PixelState::Empty) img.at(nx - 1 - x, y) = value(p);
    }
  return img;
}

struct Range {
  double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
  bool any() const { return hi >= lo; }
};

Range finite_range(const Image2d& img) {
  Range r;
  for (float v : img.values)
    if (std::isfinite(v)) {
      r.lo = std::min<double>(r.lo, v);
      r.hi = std::max<double>(r.hi, v);
    }
  return r;
}

// A map of one colour per pixel, enlarged and oriented like the scalar maps.
RgbImage class_map(const std::vector<PixelRestoration>& pixels, int nx, int ny, Colour (*colour)(const PixelRestoration&)) {
  const int f = picture_upscale_factor(nx, ny, kMinPictureSize);
  RgbImage img(nx * f, ny * f);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const int cube_x = nx - 1 - x / f, cube_y = y / f;
      const Colour c = colour(pixels[static_cast<std::size_t>(cube_x) * ny + cube_y]);
      std::copy(c.begin(), c.end(), img.pixel(x, y));
    }
  return img;
}

RgbImage state_map(const std::vector<PixelRestoration>& pixels, int nx, int ny) {
  return class_map(pixels, nx, ny, [](const PixelRestoration& p) { return kStateColours[state_code(p.state)]; });
}

// Empty pixels black, as on the scalar maps: nothing was restored there.
RgbImage profile_map(const std::vector<PixelRestoration>& pixels, int nx, int ny) {
  return class_map(pixels, nx, ny, [](const PixelRestoration& p) {
    return p.state == PixelState::Empty ? Colour{0, 0, 0} : kProfileColours[profile_code(p)];
  });
}

// The states' colours with their counts, then the profile classes' (over restored pixels).
RgbImage legend(const std::vector<PixelRestoration>& pixels, int width, int height) {
  std::array<int, kPixelStateNames.size()> state_count{};
  std::array<int, kProfileColours.size()> profile_count{};
  for (const PixelRestoration& p : pixels) {
    ++state_count[state_code(p.state)];
    if (p.state != PixelState::Empty) ++profile_count[profile_code(p)];
  }
  RgbImage img(width, height);
  std::fill(img.rgb.begin(), img.rgb.end(), 255);
  constexpr int kRow = 24, kSwatch = 16;
  int top = 8;
  auto entry = [&](const Colour& c, const std::string& text) {
    for (int y = top; y < top + kSwatch && y < height; ++y)
      for (int x = 4; x < 4 + kSwatch && x < width; ++x) std::copy(c.begin(), c.end(), img.pixel(x, y));
    draw_text(img, 8 + kSwatch, top + 1, text, {0, 0, 0});
    top += kRow;
  };
  for (std::size_t s = 0; s < kStateColours.size(); ++s)
    entry(kStateColours[s], std::string(kStateLabels[s]) + " " + std::to_string(state_count[s]));
  draw_text(img, 4, top + 2, "MAPS: BLACK = EMPTY", {0, 0, 0});
  top += kRow + 4;
  for (std::size_t k = 0; k < kProfileColours.size(); ++k)
    entry(kProfileColours[k], std::string(kProfileLabels[k]) + " " + std::to_string(profile_count[k]));
  return img;
}

}  // namespace

std::vector<float> pixel_status_array(const PixelStatusGrid& grid) {
  const std::vector<PixelRestoration>& pixels = grid.pixels;
  const std::size_t c = kPixelStatusChannels.size();
  std::vector<float> out(pixels.size() * c);
  for (std::size_t p = 0; p < pixels.size(); ++p) {
    const PixelRestoration& s = pixels[p];
    float* v = out.data() + p * c;
    v[0] = static_cast<float>(state_code(s.state));
    v[1] = static_cast<float>(s.iterations);
    v[2] = static_cast<float>(s.active_bins);
    v[3] = s.sigma2;
    v[4] = s.background;
    v[5] = s.echo_from_neighbourhood ? 1.0f : 0.0f;
    v[6] = s.starved ? 1.0f : 0.0f;
    v[7] = s.fit_reduced_chi2;
  }
  return out;
}

RgbImage render_pixel_status(const PixelStatusGrid& grid) {
  const std::vector<PixelRestoration>& pixels = grid.pixels;
  const int nx = grid.nx, ny = grid.ny;
  if (nx <= 0 || ny <= 0 || pixels.size() != static_cast<std::size_t>(nx) * ny)
    throw InputError("pixel status: " + std::to_string(pixels.size()) + " statuses for a " + std::to_string(nx) + " x " +
                     std::to_string(ny) + " scan grid");
  std::vector<RgbImage> maps{state_map(pixels, nx, ny)};
  std::vector<std::string> captions{"STATE"};
  // Scales start at 0 so that a colour reads the same in every run; `at_least` keeps a map of
  // zeros from stretching nothing over the whole colour map.
  auto add_map_from_zero = [&](const char* name, double at_least, float (*value)(const PixelRestoration&)) {
    Image2d img = channel_map(pixels, nx, ny, value);
    const Range r = finite_range(img);
    const bool none = !(r.any() && r.hi > 0);  // e.g. active bins under RL: black, "NONE"
    if (none) std::fill(img.values.begin(), img.values.end(), std::numeric_limits<float>::quiet_NaN());
    const double hi = none ? 1.0 : std::max(at_least, r.hi);
    maps.push_back(render_scalar_map(img, 0.0, hi, Colormap::Viridis, kMinPictureSize));
    captions.push_back(std::string(name) + (none ? ": NONE" : " 0-" + short_number(hi)));
  };
  add_map_from_zero("ITERATIONS", 1.0, [](const PixelRestoration& p) { return static_cast<float>(p.iterations); });
  add_map_from_zero("ACTIVE BINS", 1.0, [](const PixelRestoration& p) { return static_cast<float>(p.active_bins); });
  // sigma^2 spans decades between dim and bright pixels: shown as log10, absent where none was
  // computed (RL, Tikhonov, fallbacks).
  Image2d log_var = channel_map(pixels, nx, ny, [](const PixelRestoration& p) {
    return p.sigma2 > 0 ? std::log10(p.sigma2) : std::numeric_limits<float>::quiet_NaN();
  });
  const Range v = finite_range(log_var);
  maps.push_back(render_scalar_map(log_var, v.any() ? v.lo : 0.0, v.any() ? v.hi : 1.0, Colormap::Viridis, kMinPictureSize));
  std::string var_caption = "NOISE VAR: NONE";
  if (v.any()) {
    char text[64];
    std::snprintf(text, sizeof text, "LOG VAR %.1f TO %.1f", v.lo, v.hi);
    var_caption = text;
  }
  captions.push_back(var_caption);
  add_map_from_zero("BACKGROUND", 0.0, [](const PixelRestoration& p) { return p.background; });
  maps.push_back(profile_map(pixels, nx, ny));
  captions.push_back("PROFILE");
  // A fixed scale, so that the colour of "explained to the photon noise" (1) is the same in
  // every run; pixels not assessed are black.
  Image2d fit = channel_map(pixels, nx, ny, [](const PixelRestoration& p) {
    return p.fit_bins > 0 ? std::min(p.fit_reduced_chi2, kFitChi2MapTop) : std::numeric_limits<float>::quiet_NaN();
  });
  const bool any_fit = finite_range(fit).any();
  maps.push_back(render_scalar_map(fit, 0.0, kFitChi2MapTop, Colormap::Viridis, kMinPictureSize));
  captions.push_back(any_fit ? "FIT REDUCED CHI2 0-3" : "FIT REDUCED CHI2: NONE");
  maps.push_back(legend(pixels, maps[0].width, maps[0].height));
  captions.push_back("");
  return labelled_grid(maps, captions, 4);
}

Colour pixel_state_colour(PixelState state) { return kStateColours[state_code(state)]; }

Colour pixel_profile_colour(bool echo_from_neighbourhood, bool starved) {
  return kProfileColours[profile_code(echo_from_neighbourhood, starved)];
}

Json pixel_status_report() {
  Json j = Json::object();
  j["array"] = "status.npy: float32 (Nx, Ny, C), the cube's pixel layout";
  j["picture"] = "status.png: the channels as maps, oriented like front.png (x flipped, y down)";
  Json channels = Json::array();
  for (const char* c : kPixelStatusChannels) channels.push_back(c);
  j["channels"] = channels;
  Json states = Json::array();
  for (const char* s : kPixelStateNames) states.push_back(s);
  j["state_codes"] = states;
  return j;
}

void stage_pixel_status(OutputFolder& out, const PixelStatusGrid& grid) {
  const RgbImage picture = render_pixel_status(grid);  // checks the sizes first
  const std::vector<float> array = pixel_status_array(grid);
  write_npy_f32(out.stage("status.npy"),
                {static_cast<std::size_t>(grid.nx), static_cast<std::size_t>(grid.ny), kPixelStatusChannels.size()},
                array.data());
  write_png(out.stage("status.png"), picture);
}

}  // namespace nlos
