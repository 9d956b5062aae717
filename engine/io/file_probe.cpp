#include "io/file_probe.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/errors.hpp"

namespace nlos {

FileKind probe_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a folder, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::vector<char> head(2048, 0);
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  const std::size_t n = static_cast<std::size_t>(in.gcount());
  if (n == 0) throw InputError(path + ": file is empty");
  auto starts = [&](std::size_t at, const char* magic, std::size_t len) {
    return n >= at + len && std::memcmp(head.data() + at, magic, len) == 0;
  };
  static const char kHdf5[] = "\x89HDF\r\n\x1a\n";
  if (starts(0, "\x93NUMPY", 6)) return FileKind::Npy;
  if (starts(0, "MATLAB 7.3", 10)) return FileKind::Mat73;
  if (starts(0, "MATLAB 5.0", 10)) return FileKind::Mat5;
  // HDF5 puts its signature at 0, 512, 1024 or 2048 (after a user block).
  for (std::size_t at : {0u, 512u, 1024u})
    if (starts(at, kHdf5, 8)) return FileKind::Hdf5;
  bool printable = true;
  for (std::size_t i = 0; i < n && printable; ++i) {
    const unsigned char c = static_cast<unsigned char>(head[i]);
    printable = c == '\n' || c == '\r' || c == '\t' || (c >= 32 && c < 127);
  }
  return printable ? FileKind::Text : FileKind::Unknown;
}

const char* file_kind_name(FileKind kind) {
  switch (kind) {
    case FileKind::Mat5: return "MATLAB v5";
    case FileKind::Mat73: return "MATLAB v7.3 (HDF5)";
    case FileKind::Hdf5: return "HDF5";
    case FileKind::Npy: return "NumPy .npy";
    case FileKind::Text: return "text";
    case FileKind::Unknown: return "unknown";
  }
  return "unknown";
}

}  // namespace nlos
