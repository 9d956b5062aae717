#include "deconv/baselines.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <complex>
#include <vector>

namespace nlos {

void richardson_lucy(const ConvolutionModel& model, const double* tau, double background,
                     const RichardsonLucySettings& s, double* y) {
  const int t = model.bins();
  const Eigen::VectorXd& kt_one = model.adjoint_of_ones();
  double total = 0;
  for (int i = 0; i < t; ++i) total += std::max(0.0, tau[i] - background);
  std::fill(y, y + t, std::max(total / t, 1e-12));  // flat start with the signal's mean level
  std::vector<double> blurred(t), ratio(t), correction(t);
  const double b = std::max(background, 1e-12);  // keeps the ratio finite where K y vanishes
  for (int it = 0; it < s.iterations; ++it) {
    model.forward(y, blurred.data());
    for (int i = 0; i < t; ++i) ratio[i] = std::max(0.0, tau[i]) / (blurred[i] + b);
    model.adjoint(ratio.data(), correction.data());
    for (int i = 0; i < t; ++i) y[i] = kt_one[i] > 0 ? y[i] * correction[i] / kt_one[i] : 0.0;
  }
}

void tikhonov(const ConvolutionModel& model, const double* tau, const TikhonovSettings& s, bool nonnegative,
              double* y) {
  const int t = model.bins();
  const std::vector<double>& h = model.kernel();
  const int l = static_cast<int>(h.size());
  int n = 1;
  while (n < t + l - 1) n *= 2;
  // Circular kernel with its time zero at index 0, so the filter does not shift echoes.
  std::vector<std::complex<double>> kernel(n, 0.0), data(n, 0.0), hk, dk, out(n);
  for (int k = 0; k < l; ++k) kernel[((k - model.origin()) % n + n) % n] += h[k];
  for (int i = 0; i < t; ++i) data[i] = tau[i];
  Eigen::FFT<double> fft;
  fft.fwd(hk, kernel);
  fft.fwd(dk, data);
  for (int f = 0; f < n; ++f) dk[f] = std::conj(hk[f]) * dk[f] / (std::norm(hk[f]) + s.lambda);
  fft.inv(out, dk);
  for (int i = 0; i < t; ++i) y[i] = nonnegative ? std::max(0.0, out[i].real()) : out[i].real();
}

}  // namespace nlos
