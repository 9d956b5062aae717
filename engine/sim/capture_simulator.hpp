// Simulated confocal captures with known ground truth (algorithms.md §1): the noise-free
// transients of a scene, convolved with an IRF, scaled to a photon budget, plus a constant
// background per bin, drawn from Poisson with a seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/transient_cube.hpp"
#include "deconv/irf_model.hpp"
#include "sim/scene.hpp"

namespace nlos {

struct SimulationSettings {
  ScanSettings scan;
  std::string irf = "none";        // "none", a file, gauss:FWHM_PS or emg:FWHM_PS,TAIL_PS
  double photons = 1e6;            // expected signal photons in the whole capture
  double background_per_bin = 0;   // expected ambient + dark counts per bin and pixel
  std::uint64_t seed = 1;
};

struct SimulatedCapture {
  TransientCube noisy;     // what the detector records
  TransientCube expected;  // its mean: IRF * impulse + background
  TransientCube impulse;   // the transients before the IRF, same photon scale (no background)
  SceneTruth truth;
  PreparedIrf irf;         // empty h when irf = "none"
  std::size_t scene_points = 0;
};

// The setting of our reproduction of the paper's simulated letters: 32 x 32 scan points over a
// 1 m wall, 512 bins of 16 ps, diffuse returns, a 500 ps FWHM Gaussian IRF (the paper's laser
// pulse), 2e5 signal photons and 0.01 background counts per bin and pixel.
SimulationSettings paper_letter_settings();

SimulatedCapture simulate_capture(const std::vector<SceneObject>& scene, const SimulationSettings& settings);

// out = h * y with the IRF's time zero at `irf.origin` (the same model the deconvolution
// inverts), truncated to n bins.
void convolve_with_irf(const PreparedIrf& irf, const float* y, int n, float* out);

}  // namespace nlos
