#include "io/npy.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/errors.hpp"

namespace nlos {
namespace {

template <typename T>
void decode(const std::vector<char>& raw, bool swap, std::vector<double>& out) {
  const std::size_t n = raw.size() / sizeof(T);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, raw.data() + i * sizeof(T), sizeof(T));
    if (swap)
      for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(bytes[k], bytes[sizeof(T) - 1 - k]);
    T v;
    std::memcpy(&v, bytes, sizeof(T));
    out[i] = static_cast<double>(v);
  }
}

// Reorders a Fortran-ordered (first index fastest) buffer into C order.
std::vector<double> fortran_to_c(const std::vector<double>& f, const std::vector<std::size_t>& shape) {
  const std::size_t rank = shape.size();
  std::vector<double> c(f.size());
  std::vector<std::size_t> idx(rank, 0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    // i enumerates C order; compute its Fortran offset.
    std::size_t off = 0, stride = 1;
    for (std::size_t d = 0; d < rank; ++d) {
      off += idx[d] * stride;
      stride *= shape[d];
    }
    c[i] = f[off];
    for (std::size_t d = rank; d-- > 0;) {
      if (++idx[d] < shape[d]) break;
      idx[d] = 0;
    }
  }
  return c;
}

void write_npy(const std::string& path, const std::vector<std::size_t>& shape, const void* data,
               std::size_t elem_size, const char* descr) {
  std::ostringstream dict;
  dict << "{'descr': '" << descr << "', 'fortran_order': False, 'shape': (";
  std::size_t n = 1;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    dict << shape[i] << (shape.size() == 1 || i + 1 < shape.size() ? "," : "");
    if (i + 1 < shape.size()) dict << " ";
    n *= shape[i];
  }
  dict << "), }";
  std::string header = dict.str();
  // Pad with spaces so that magic + length + header + '\n' is a multiple of 64 bytes.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path + ": cannot open for writing");
  const unsigned char magic[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  out.write(reinterpret_cast<const char*>(magic), 8);
  const uint16_t len = static_cast<uint16_t>(header.size());
  const unsigned char len_le[2] = {static_cast<unsigned char>(len & 0xff),
                                   static_cast<unsigned char>(len >> 8)};
  out.write(reinterpret_cast<const char*>(len_le), 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(n * elem_size));
  out.flush();
  if (!out) throw InputError(path + ": write failed (disk full?)");
}

}  // namespace

NpyArray read_npy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  char magic[8];
  in.read(magic, 8);
  if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0) throw InputError(path + ": not a .npy file");
  const int major = static_cast<unsigned char>(magic[6]);
  uint32_t header_len = 0;
  if (major == 1) {
    unsigned char b[2];
    in.read(reinterpret_cast<char*>(b), 2);
    header_len = b[0] | (b[1] << 8);
  } else if (major == 2 || major == 3) {
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    header_len = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<uint32_t>(b[3]) << 24);
  } else {
    throw InputError(path + ": unsupported .npy format version " + std::to_string(major));
  }
  std::string header(header_len, '\0');
  in.read(header.data(), header_len);
  if (!in) throw InputError(path + ": truncated .npy header");

  std::smatch m;
  NpyArray out;
  if (!std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([^']+)'")))
    throw InputError(path + ": .npy header has no dtype");
  out.dtype = m[1];
  const bool fortran = std::regex_search(header, std::regex("'fortran_order'\\s*:\\s*True"));
  if (!std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)")))
    throw InputError(path + ": .npy header has no shape");
  {
    std::string dims = m[1];
    std::regex num("\\d+");
    for (auto it = std::sregex_iterator(dims.begin(), dims.end(), num); it != std::sregex_iterator(); ++it)
      out.shape.push_back(std::stoull(it->str()));
  }
  std::size_t n = 1;
  for (std::size_t d : out.shape) n *= d;

  const std::string& dt = out.dtype;
  if (dt.size() < 3) throw InputError(path + ": unsupported dtype '" + dt + "'");
  const char order = dt[0], kind = dt[1];
  const int size = std::atoi(dt.c_str() + 2);
  const bool swap = order == '>';
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw InputError(path + ": dtype '" + dt + "' is not a real number type");
  std::vector<char> raw(n * static_cast<std::size_t>(size));
  in.read(raw.data(), static_cast<std::streamsize>(raw.size()));
  if (static_cast<std::size_t>(in.gcount()) != raw.size())
    throw InputError(path + ": .npy data is shorter than its shape says");
  if (kind == 'f' && size == 4) decode<float>(raw, swap, out.values);
  else if (kind == 'f' && size == 8) decode<double>(raw, swap, out.values);
  else if (kind == 'i' && size == 1) decode<int8_t>(raw, swap, out.values);
  else if ((kind == 'u' || kind == 'b') && size == 1) decode<uint8_t>(raw, swap, out.values);
  else if (kind == 'i' && size == 2) decode<int16_t>(raw, swap, out.values);
  else if (kind == 'u' && size == 2) decode<uint16_t>(raw, swap, out.values);
  else if (kind == 'i' && size == 4) decode<int32_t>(raw, swap, out.values);
  else if (kind == 'u' && size == 4) decode<uint32_t>(raw, swap, out.values);
  else if (kind == 'i' && size == 8) decode<int64_t>(raw, swap, out.values);
  else if (kind == 'u' && size == 8) decode<uint64_t>(raw, swap, out.values);
  else throw InputError(path + ": unsupported dtype '" + dt + "'");
  if (fortran && out.shape.size() > 1) out.values = fortran_to_c(out.values, out.shape);
  return out;
}

void write_npy_f32(const std::string& path, const std::vector<std::size_t>& shape, const float* data) {
  write_npy(path, shape, data, sizeof(float), "<f4");
}

void write_npy_f64(const std::string& path, const std::vector<std::size_t>& shape, const double* data) {
  write_npy(path, shape, data, sizeof(double), "<f8");
}

}  // namespace nlos
