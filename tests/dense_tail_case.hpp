// A surface's dense tail behind the measured IRF at 16 ps, the photon-starved case two test
// programs restore (test_deconv: the residual added back; test_poisson_noise: the per-bin
// noise): an 8-photon return at bin 60, then 120 bins of 0.1 photon each, over a 256-bin window.
#pragma once

#include <vector>

#include "deconv/convolution_model.hpp"
#include "deconv/irf_model.hpp"
#include "test_support.hpp"

namespace nlos::test {

struct DenseTailCase {
  int bins = 256, at = 60;    // the window and the return's bin
  PreparedIrf irf;
  ConvolutionModel model;
  std::vector<double> truth;  // the transient before the IRF
  std::vector<double> clean;  // its expected counts through the IRF
};

// Needs ../shared/data (REQUIRE_SHARED_DATA first).
inline DenseTailCase dense_tail_case() {
  DenseTailCase c;
  c.irf = prepare_irf(load_irf(shared_file("spad_jitter_4ps_system.mat")), 16e-12);
  c.model = ConvolutionModel(c.irf, c.bins);
  c.truth.assign(c.bins, 0.0);
  c.clean.resize(c.bins);
  c.truth[c.at] = 8;
  for (int i = c.at + 4; i < c.at + 124; ++i) c.truth[i] = 0.1;
  c.model.forward(c.truth.data(), c.clean.data());
  return c;
}

}  // namespace nlos::test
