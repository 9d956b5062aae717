#include "recon/resampling_operator.hpp"

#include <cmath>
#include <cstdint>

namespace nlos {
namespace {
// ceil(sqrt(x)) in exact integer arithmetic.
std::int64_t ceil_sqrt(std::int64_t x) {
  std::int64_t r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(x)));
  while (r * r < x) ++r;
  while (r > 0 && (r - 1) * (r - 1) >= x) --r;
  return r;
}
}  // namespace

ResamplingOperator::ResamplingOperator(int m) : m_(m) {
  row_start_.reserve(m + 1);
  row_start_.push_back(0);
  for (std::int64_t i = 0; i < m; ++i) {
    // x runs over the M consecutive values of row i; ceil(sqrt(x)) never decreases.
    std::int64_t current_col = -1;
    double acc = 0;
    for (std::int64_t x = i * m + 1; x <= (i + 1) * m; ++x) {
      const std::int64_t col = ceil_sqrt(x) - 1;
      if (col != current_col) {
        if (current_col >= 0) {
          cols_.push_back(static_cast<int>(current_col));
          values_.push_back(acc / m);
        }
        current_col = col;
        acc = 0;
      }
      acc += 1.0 / std::sqrt(static_cast<double>(x));
    }
    cols_.push_back(static_cast<int>(current_col));
    values_.push_back(acc / m);
    row_start_.push_back(static_cast<int>(cols_.size()));
  }
}

ResamplingOperator ResamplingOperator::transposed() const {
  ResamplingOperator t;
  t.m_ = m_;
  t.row_start_.assign(m_ + 1, 0);
  for (int c : cols_) ++t.row_start_[c + 1];
  for (int j = 0; j < m_; ++j) t.row_start_[j + 1] += t.row_start_[j];
  t.cols_.resize(cols_.size());
  t.values_.resize(values_.size());
  std::vector<int> next(t.row_start_.begin(), t.row_start_.end() - 1);
  for (int i = 0; i < m_; ++i)
    for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) {
      const int slot = next[cols_[k]]++;
      t.cols_[slot] = i;
      t.values_[slot] = values_[k];
    }
  return t;
}

Eigen::MatrixXd ResamplingOperator::dense() const {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m_, m_);
  for (int i = 0; i < m_; ++i)
    for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) d(i, cols_[k]) = values_[k];
  return d;
}

}  // namespace nlos
