// The instrument response as the deconvolution uses it: sampled at the capture's (binned)
// bin width, background removed, unit sum, invalid leading bins and a negligible tail
// dropped, and with the index of its time zero, so that a return at bin i of the restored
// transient is the return that arrived at bin i (deconvolution must not shift echoes).
//
// Sources: a measured IRF file (see io/irf_reader.hpp) or a synthetic one,
//   gauss:FWHM_PS            a Gaussian pulse of that full width at half maximum,
//   emg:FWHM_PS,TAIL_PS      an exponentially modified Gaussian (Gaussian of FWHM, then an
//                            exponential tail of that time constant), the usual SPAD shape.
#pragma once

#include <string>
#include <vector>

#include "io/irf_reader.hpp"

namespace nlos {

struct IrfPrepareSettings {
  double leading_threshold = 1e-3;  // leading bins below this fraction of the peak are dropped
  double tail_threshold = 1e-3;     // trailing bins below this fraction of the peak are dropped
};

// The shape of an IRF at its own sampling, background removed, in seconds (an IRF sampled at
// the capture's bin width counts samples of `bin_width_s`): its width at half maximum, and
// how that splits about the peak. A narrow peak with a long tail (a SPAD's exponentially
// modified Gaussian) rises far faster than its FWHM says; the rise is what bounds how
// finely a return's onset can be placed.
struct IrfShape {
  double fwhm_s = 0;
  double rise_s = 0;  // from half maximum before the peak to the peak
  double fall_s = 0;  // from the peak to half maximum after it
};
IrfShape irf_shape(const Irf& irf, double bin_width_s);

struct PreparedIrf {
  std::vector<double> h;  // unit sum, one value per capture bin
  int origin = 0;         // index of the bin that holds the IRF's time zero
  int peak = 0;           // index of the maximum
  double bin_width_s = 0;
  double fwhm_bins = 0;
  IrfShape shape;  // of the source, before binning (irf_shape)
  std::string source;
  int dropped_leading = 0, dropped_tail = 0;  // in capture bins
  double background_fraction = 0;             // background removed, as a fraction of the peak

  int length() const { return static_cast<int>(h.size()); }
};

// "gauss:..." / "emg:..." give a synthetic IRF (finely sampled, with times); anything else is a
// file path. Throws InputError.
Irf load_irf(const std::string& spec);
bool is_synthetic_irf_spec(const std::string& spec);

// Resamples (area-preserving) to `bin_width_s`, removes the background, normalises and trims.
// Throws InputError when the IRF is sampled more coarsely than the capture (mismatched bin
// width) or nothing of it is left.
PreparedIrf prepare_irf(const Irf& irf, double bin_width_s, const IrfPrepareSettings& settings = {});

}  // namespace nlos
