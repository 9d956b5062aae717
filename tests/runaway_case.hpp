// The capture of SBL's runaway tests (test_sbl_runaway on the CPU, test_gpu_deconv on the
// device): an E 0.5 m tall at 0.6 m behind emg:50,150 over an 8 x 8 scan, 2e4 photons, its
// surfaces sampled as the bins ask. The pixel beside the letter's lower-right edge, whose
// neighbours' returns arrive before its own, swings by +-1400 counts in a window of 240 without
// the runaway test (engine/deconv/sbl.hpp: restoration_ran_away).
#pragma once

#include "sim/capture_simulator.hpp"

namespace nlos::test {

inline SimulatedCapture runaway_capture() {
  SimulationSettings s = paper_letter_settings();
  s.irf = "emg:50,150";
  s.scan.n = 8;
  s.photons = 2e4;
  return simulate_capture(parse_scene("letter:E,depth=0.6,size=0.5"), s);
}

}  // namespace nlos::test
