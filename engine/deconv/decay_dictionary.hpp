// SBL's dictionary with decay atoms beside the spikes (SblSettings::decay_atom_bins).
//
// Why. The transient of an extended surface seen from a wall point rises at once, when the
// surface's nearest point returns, and then decays as its farther parts return over tens of
// bins. Behind a broad IRF a prior that is sparse in spikes alone rebuilds that step as a few
// lumps, each at the centre of the light it stands for, so the first lump and the restored
// peak fall several bins after the onset (the tilted K behind gauss:500: 7 bins on the
// median pixel, where the truth peaks at its onset; README). A causal exponential atom
// starting at bin i, a[k] = exp(-k / decay) / sum for k = 0 .. 6 decay, puts a step and its
// decay into one column, so the sparse prior can keep the onset where it is; spikes remain
// for returns shorter than the decay (points, thin strokes).
//
// The model is tau = K D w with D = [I | decays]. Its columns are interleaved by the bin they
// start at, column 2i the spike at bin i and 2i + 1 the decay from bin i, so that A^T W A
// (A = K D) is banded in column order and SBL's banded posterior serves it as it serves K^T K.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

namespace nlos {

class DecayDictionary {
 public:
  DecayDictionary() = default;
  // window_bins: the window's length T; decay_bins: the atom's e-folding length (> 0);
  // gram_half_bandwidth: K^T K's (the IRF's length - 1, at most T - 1).
  DecayDictionary(int window_bins, double decay_bins, int gram_half_bandwidth);

  bool empty() const { return t_ == 0; }
  int columns() const { return 2 * t_; }
  // Entries of gram() vanish beyond this distance from the diagonal.
  int half_bandwidth() const { return std::min(2 * (p_ + static_cast<int>(atom_.size()) - 1), columns() - 1); }
  const std::vector<double>& atom() const { return atom_; }

  // D^T M D, interleaved, from M = K^T W K (T x T, banded within gram_half_bandwidth).
  Eigen::MatrixXd gram(const Eigen::MatrixXd& ktwk) const;
  // out (2T entries) = D^T kt_tau, from kt_tau = K^T W tau (T entries).
  void adjoint(const double* kt_tau, double* out) const;
  // y (T entries) += sum over a of coefficients[a] * scale * column columns[a] of D.
  void synthesise(const std::vector<int>& columns, const Eigen::VectorXd& coefficients, double scale, double* y) const;

 private:
  int t_ = 0;
  int p_ = 0;
  std::vector<double> atom_;
};

}  // namespace nlos
