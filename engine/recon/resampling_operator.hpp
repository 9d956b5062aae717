// The light-cone transform's change of variable along time (algorithms.md §2.4).
//
// mtx (M x M) maps a transient sampled uniformly in t onto samples uniform in v ~ t^2:
//   mtx[i, j] = (1/M) * sum_{x = iM+1}^{(i+1)M} [ceil(sqrt(x)) = j+1] / sqrt(x),
// which is what the reference builds by halving an M^2 x M matrix log2(M) times. The inverse
// resampling the reference applies is exactly mtx^T (not a matrix inverse). Both are sparse
// (about 2M non-zeros) and are applied as gathers.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace nlos {

class ResamplingOperator {
 public:
  ResamplingOperator() = default;
  explicit ResamplingOperator(int m);

  int size() const { return m_; }
  std::size_t non_zeros() const { return values_.size(); }

  // out[i] = sum_j mtx[i, j] in[j]  (in: stride in_stride; out: stride out_stride)
  template <typename In, typename Out>
  void apply(const In* in, std::size_t in_stride, Out* out, std::size_t out_stride) const {
    for (int i = 0; i < m_; ++i) {
      Out acc{};
      for (int k = row_start_[i]; k < row_start_[i + 1]; ++k)
        acc += values_[k] * static_cast<Out>(in[cols_[k] * in_stride]);
      out[i * out_stride] = acc;
    }
  }
  // out[j] = sum_i mtx[i, j] in[i]  (mtxi = mtx^T)
  template <typename In, typename Out>
  void apply_transpose(const In* in, std::size_t in_stride, Out* out, std::size_t out_stride) const {
    for (int j = 0; j < m_; ++j) out[j * out_stride] = Out{};
    for (int i = 0; i < m_; ++i) {
      const In v = in[i * in_stride];
      for (int k = row_start_[i]; k < row_start_[i + 1]; ++k)
        out[cols_[k] * out_stride] += values_[k] * v;
    }
  }

  Eigen::MatrixXd dense() const;

  // The compressed-row arrays (row i holds entries row_start[i] .. row_start[i+1]-1), for
  // uploading to a device; transposed() is mtx^T in the same form.
  const std::vector<int>& row_start() const { return row_start_; }
  const std::vector<int>& cols() const { return cols_; }
  const std::vector<double>& values() const { return values_; }
  ResamplingOperator transposed() const;

 private:
  int m_ = 0;
  std::vector<int> row_start_, cols_;
  std::vector<double> values_;
};

}  // namespace nlos
