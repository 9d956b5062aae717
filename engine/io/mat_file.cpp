#include "io/mat_file.hpp"

#include <matio.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>

#include "core/errors.hpp"

namespace nlos {
namespace {

// libmatio reports problems by printing them; we turn every failure into an InputError
// ourselves, so its own messages are dropped.
void silent_matio_log(int, char*) {}

void install_silent_log() {
  static const bool done = [] {
    Mat_LogInitFunc("nlos", silent_matio_log);
    return true;
  }();
  (void)done;
}

struct VarDeleter {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using VarPtr = std::unique_ptr<matvar_t, VarDeleter>;

template <typename T>
void convert(const void* data, std::size_t n, std::vector<double>& out) {
  const T* src = static_cast<const T*>(data);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(src[i]);
}

}  // namespace

std::vector<std::size_t> NumericArray::squeezed_dims() const {
  std::vector<std::size_t> out;
  for (std::size_t d : dims)
    if (d != 1) out.push_back(d);
  if (out.empty() && !dims.empty()) out.push_back(1);
  return out;
}

MatFile::MatFile(const std::string& path) : path_(path) {
  install_silent_log();
  mat_ = Mat_Open(path.c_str(), MAT_ACC_RDONLY);
  if (!mat_) throw InputError(path + ": not a readable MATLAB .mat file");
  while (matvar_t* info = Mat_VarReadNextInfo(mat_)) {
    if (info->name) names_.emplace_back(info->name);
    Mat_VarFree(info);
  }
}

MatFile::~MatFile() {
  if (mat_) Mat_Close(mat_);
}

bool MatFile::is_v73() const { return Mat_GetVersion(mat_) == MAT_FT_MAT73; }

bool MatFile::has(const std::string& name) const {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

NumericArray MatFile::read(const std::string& name) const {
  if (!has(name)) {
    std::string list;
    for (const auto& n : names_) list += (list.empty() ? "" : ", ") + n;
    throw InputError(path_ + ": no variable '" + name + "' (the file holds: " +
                     (list.empty() ? "nothing" : list) + ")");
  }
  VarPtr var(Mat_VarRead(mat_, name.c_str()));
  if (!var) throw InputError(path_ + ": cannot read variable '" + name + "'");
  if (var->isComplex) throw InputError(path_ + ": variable '" + name + "' is complex, expected real");
  NumericArray out;
  out.dims.assign(var->dims, var->dims + var->rank);
  std::size_t n = 1;
  for (std::size_t d : out.dims) n *= d;
  if (n > 0 && !var->data) throw InputError(path_ + ": variable '" + name + "' has no data");
  switch (var->class_type) {
    case MAT_C_DOUBLE: convert<double>(var->data, n, out.values); break;
    case MAT_C_SINGLE: convert<float>(var->data, n, out.values); break;
    case MAT_C_INT8: convert<int8_t>(var->data, n, out.values); break;
    case MAT_C_UINT8:
      // logical arrays are stored as uint8 too
      convert<uint8_t>(var->data, n, out.values); break;
    case MAT_C_INT16: convert<int16_t>(var->data, n, out.values); break;
    case MAT_C_UINT16: convert<uint16_t>(var->data, n, out.values); break;
    case MAT_C_INT32: convert<int32_t>(var->data, n, out.values); break;
    case MAT_C_UINT32: convert<uint32_t>(var->data, n, out.values); break;
    case MAT_C_INT64: convert<int64_t>(var->data, n, out.values); break;
    case MAT_C_UINT64: convert<uint64_t>(var->data, n, out.values); break;
    default:
      throw InputError(path_ + ": variable '" + name + "' is not a numeric array");
  }
  return out;
}

double MatFile::read_scalar(const std::string& name) const {
  NumericArray a = read(name);
  if (a.numel() != 1)
    throw InputError(path_ + ": variable '" + name + "' should be a scalar, it has " +
                     std::to_string(a.numel()) + " elements");
  return a.values[0];
}

void MatFile::write(const std::string& path,
                    const std::vector<std::pair<std::string, NumericArray>>& variables, bool v73) {
  install_silent_log();
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, v73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
  if (!mat) throw InputError(path + ": cannot create .mat file");
  for (const auto& [name, array] : variables) {
    std::vector<std::size_t> dims = array.dims;
    matvar_t* var = Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE,
                                  static_cast<int>(dims.size()), dims.data(),
                                  const_cast<double*>(array.values.data()), MAT_F_DONT_COPY_DATA);
    const int rc = var ? Mat_VarWrite(mat, var, MAT_COMPRESSION_NONE) : 1;
    if (var) Mat_VarFree(var);
    if (rc != 0) {
      Mat_Close(mat);
      throw InputError(path + ": cannot write variable '" + name + "'");
    }
  }
  Mat_Close(mat);
}

}  // namespace nlos
