#include "sim/capture_simulator.hpp"

#include <algorithm>
#include <random>

#include "core/errors.hpp"
#include "deconv/convolution_model.hpp"

namespace nlos {

void convolve_with_irf(const PreparedIrf& irf, const float* y, int n, float* out) {
  convolve_with_kernel(irf.h, irf.origin, y, n, out);
}

SimulationSettings paper_letter_settings() {
  SimulationSettings s;
  s.scan.n = 32;
  s.scan.nt = 512;
  s.scan.bin_width_s = 16e-12;
  s.scan.wall_half_width_m = 0.5;
  s.scan.falloff = Falloff::Diffuse;
  s.irf = "gauss:500";
  s.photons = 2e5;
  s.background_per_bin = 0.01;
  return s;
}

SimulatedCapture simulate_capture(const std::vector<SceneObject>& scene, const SimulationSettings& s) {
  // Upper bounds: the Poisson draw counts in a long, and at 1e30 photons libstdc++'s sampler
  // never returns; 1e15 photons is far beyond any capture (float32 counts resolve no Poisson
  // noise there anyway).
  if (!(s.photons > 0) || !(s.photons <= 1e15)) throw InputError("--photons must be > 0 and at most 1e15");
  if (!(s.background_per_bin >= 0) || !(s.background_per_bin <= 1e12))
    throw InputError("--background must be >= 0 and at most 1e12 counts per bin");
  if (s.scan.n < 2 || s.scan.nt < 2) throw InputError("--grid and --bins must be >= 2");
  if (!(s.scan.bin_width_s > 0)) throw InputError("--bin-ps must be > 0");
  if (!(s.scan.wall_half_width_m > 0)) throw InputError("--wall-width must be > 0");
  SimulatedCapture out;
  const SampledScene sampled = sample_scene(scene, s.scan);
  out.truth = sampled.truth;
  out.scene_points = sampled.points.size();
  TransientCube impulse = simulate_confocal(sampled.points, s.scan);
  if (!(impulse.total_counts() > 0))
    throw InputError("--scene returns no light within the " + std::to_string(s.scan.nt) +
                     " bins: the objects lie beyond the histogram's range");

  TransientCube blurred = impulse;
  if (s.irf != "none") {
    out.irf = prepare_irf(load_irf(s.irf), s.scan.bin_width_s);
    for (std::size_t p = 0; p < impulse.pixel_count(); ++p)
      convolve_with_irf(out.irf, impulse.counts.data() + p * impulse.nt, impulse.nt, blurred.counts.data() + p * impulse.nt);
  }
  // Scale both to the photon budget of the blurred capture (the unit-sum IRF keeps totals,
  // up to what falls off the end of the histogram).
  const double scale = s.photons / blurred.total_counts();
  for (float& v : blurred.counts) v = static_cast<float>(v * scale);
  for (float& v : impulse.counts) v = static_cast<float>(v * scale);
  out.impulse = impulse;
  out.expected = blurred;
  for (float& v : out.expected.counts) v += static_cast<float>(s.background_per_bin);

  out.noisy = out.expected;
  std::mt19937_64 rng(s.seed);
  for (float& v : out.noisy.counts) {
    if (!(v > 0)) {
      v = 0;
      continue;
    }
    std::poisson_distribution<long> draw(v);
    v = static_cast<float>(draw(rng));
  }
  return out;
}

}  // namespace nlos
