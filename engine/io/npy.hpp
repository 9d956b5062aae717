// NumPy .npy files (format versions 1-3): read any real numeric dtype, write float32/float64.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace nlos {

struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<double> values;  // always C order (Fortran-ordered files are transposed on read)
  std::string dtype;           // as in the header, e.g. "<f4"
  std::size_t numel() const { return values.size(); }
};

NpyArray read_npy(const std::string& path);  // throws InputError

// Writes `data` (C order, product of shape elements) to `path` directly; callers that need
// atomicity write to a temporary path (see OutputFolder).
void write_npy_f32(const std::string& path, const std::vector<std::size_t>& shape,
                   const float* data);
void write_npy_f64(const std::string& path, const std::vector<std::size_t>& shape,
                   const double* data);

}  // namespace nlos
