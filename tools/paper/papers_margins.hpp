// The paper's own figures that "margins at least as large as the paper's" is counted against,
// shared by the reproduction of its tables and the scene evaluation and its summary.
//
// Table 3: SBL-LCT's SSIM over LCT's. Table 2: one transient behind its 500 ps laser in bins of
// 16 ps (its "Selected temporal resolution"), where SBL's peak lies 5 bins from the truth's and
// is 1.27 bins wide, RL's 16 bins off and 5.25 wide, Tikhonov's 14 off and 4.75 wide. Its
// transient margins are SBL's over the better baseline in each: 14 - 5 = 9 bins of shift and
// 4.75 - 1.27 = 3.48 bins of width, kept here in picoseconds so that captures of other bin
// widths are held to the same times.
#pragma once

#include <algorithm>

namespace nlos {

// Table 3: 0.1471 - 0.1040 on its F, the smaller of its two letters (0.2005 - 0.1472 on its E).
constexpr double kPaperSsimMarginOverLct = 0.1471 - 0.1040;

struct PaperTransientRow {
  double shift_bins, fwhm_bins;
};
constexpr double kPaperBinPs = 16;
constexpr PaperTransientRow kPaperSbl{5, 1.27}, kPaperRl{16, 5.25}, kPaperTikhonov{14, 4.75};
constexpr double kPaperShiftMarginPs =
    (std::min(kPaperRl.shift_bins, kPaperTikhonov.shift_bins) - kPaperSbl.shift_bins) * kPaperBinPs;  // 144 ps
constexpr double kPaperFwhmMarginPs =
    (std::min(kPaperRl.fwhm_bins, kPaperTikhonov.fwhm_bins) - kPaperSbl.fwhm_bins) * kPaperBinPs;  // 55.68 ps
// The same widths as a ratio, the narrower baseline's over SBL's: 3.74.
constexpr double kPaperFwhmRatio = std::min(kPaperRl.fwhm_bins, kPaperTikhonov.fwhm_bins) / kPaperSbl.fwhm_bins;

// SBL's transient margins over the better of RL and Tikhonov, from |shifts| and FWHMs in bins
// of `bin_ps` picoseconds: positive where SBL is the closer (narrower) one.
struct TransientMargins {
  double shift_ps = 0, fwhm_ps = 0, fwhm_ratio = 0;
  bool reaches_shift() const { return shift_ps >= kPaperShiftMarginPs; }
  bool reaches_fwhm() const { return fwhm_ps >= kPaperFwhmMarginPs; }
  bool reaches_fwhm_ratio() const { return fwhm_ratio >= kPaperFwhmRatio; }
};

inline TransientMargins transient_margins(double sbl_shift, double sbl_fwhm, double rl_shift, double rl_fwhm,
                                          double tk_shift, double tk_fwhm, double bin_ps) {
  TransientMargins m;
  m.shift_ps = (std::min(rl_shift, tk_shift) - sbl_shift) * bin_ps;
  m.fwhm_ps = (std::min(rl_fwhm, tk_fwhm) - sbl_fwhm) * bin_ps;
  m.fwhm_ratio = sbl_fwhm > 0 ? std::min(rl_fwhm, tk_fwhm) / sbl_fwhm : 0;
  return m;
}

}  // namespace nlos
