// MATLAB .mat files (v5, v7 and v7.3/HDF5) through libmatio.
//
// Arrays come back as doubles in MATLAB's column-major order (first index fastest), which is
// the order every reader of the field's layouts is written against.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

struct _mat_t;

namespace nlos {

struct NumericArray {
  std::vector<std::size_t> dims;
  std::vector<double> values;  // column-major
  std::size_t numel() const { return values.size(); }
  // The dims with trailing/leading singleton dimensions removed (a 1x901 row is {901}).
  std::vector<std::size_t> squeezed_dims() const;
};

class MatFile {
 public:
  explicit MatFile(const std::string& path);  // throws InputError if it is not a readable .mat
  ~MatFile();
  MatFile(const MatFile&) = delete;
  MatFile& operator=(const MatFile&) = delete;

  const std::string& path() const { return path_; }
  bool is_v73() const;
  const std::vector<std::string>& variable_names() const { return names_; }
  bool has(const std::string& name) const;
  // Reads a real numeric or logical variable; throws InputError naming the file and variable.
  NumericArray read(const std::string& name) const;
  double read_scalar(const std::string& name) const;

  // Writes variables (doubles) to a new file; used by tests and tools that emit .mat files.
  static void write(const std::string& path,
                    const std::vector<std::pair<std::string, NumericArray>>& variables,
                    bool v73);

 private:
  std::string path_;
  _mat_t* mat_ = nullptr;
  std::vector<std::string> names_;
};

}  // namespace nlos
