// The classical deconvolutions the paper compares SBL with (algorithms.md §6), on the same
// window and IRF model.
//   Richardson-Lucy: y <- y * K^T[tau / (K y + b)] / K^T 1, y >= 0, from a flat start; the
//                    iteration count is the regulariser.
//   Tikhonov/Wiener: y = F^-1[conj(H) T / (|H|^2 + lambda)], zero-padded to >= T + L - 1,
//                    with H the spectrum of the unit-sum IRF (|H(0)| = 1, so lambda is relative).
#pragma once

#include "deconv/convolution_model.hpp"

namespace nlos {

struct RichardsonLucySettings {
  int iterations = 50;
};

struct TikhonovSettings {
  double lambda = 1e-2;
};

// tau: raw window counts (background included); background: expected background per bin.
void richardson_lucy(const ConvolutionModel& model, const double* tau, double background,
                     const RichardsonLucySettings& s, double* y);

// tau: background-subtracted window. Output clipped at zero when `nonnegative`.
void tikhonov(const ConvolutionModel& model, const double* tau, const TikhonovSettings& s, bool nonnegative, double* y);

}  // namespace nlos
