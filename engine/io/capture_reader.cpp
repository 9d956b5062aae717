#include "io/capture_reader.hpp"

#include <hdf5.h>

#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "io/file_probe.hpp"
#include "io/mat_file.hpp"
#include "io/npy.hpp"

namespace nlos {
namespace {

constexpr double kStanfordNativeBinPs = 4.0;

bool hdf5_has(const std::string& path, const char* name) {
  H5E_auto2_t func;
  void* data;
  H5Eget_auto2(H5E_DEFAULT, &func, &data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // probing; failures are expected
  bool found = false;
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f >= 0) {
    found = H5Lexists(f, name, H5P_DEFAULT) > 0;
    H5Fclose(f);
  }
  H5Eset_auto2(H5E_DEFAULT, func, data);
  return found;
}

// Fills a cube from a column-major Nx x Ny x T MATLAB array.
void fill_from_matlab_order(TransientCube& cube, const NumericArray& a) {
  const std::size_t nx = cube.nx, ny = cube.ny, nt = cube.nt;
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t iy = 0; iy < ny; ++iy)
      for (std::size_t ix = 0; ix < nx; ++ix)
        cube.counts[(ix * ny + iy) * nt + t] =
            static_cast<float>(a.values[ix + nx * (iy + ny * t)]);
}

void require_rank3(const std::string& path, const char* var, const NumericArray& a) {
  if (a.dims.size() != 3) {
    std::ostringstream msg;
    msg << path << ": variable '" << var << "' has rank " << a.dims.size()
        << ", expected a 3-D array (x, y, time)";
    throw InputError(msg.str());
  }
}

}  // namespace

CaptureFormat parse_capture_format(const std::string& name) {
  if (name == "auto") return CaptureFormat::Auto;
  if (name == "stanford" || name == "lct") return CaptureFormat::Stanford;
  if (name == "fk") return CaptureFormat::FkDataset;
  if (name == "zaragoza") return CaptureFormat::Zaragoza;
  if (name == "npy") return CaptureFormat::Npy;
  throw InputError("unknown --format '" + name + "' (expected auto, stanford, fk, zaragoza or npy)");
}

const char* capture_format_name(CaptureFormat format) {
  switch (format) {
    case CaptureFormat::Auto: return "auto";
    case CaptureFormat::Stanford: return "stanford";
    case CaptureFormat::FkDataset: return "fk";
    case CaptureFormat::Zaragoza: return "zaragoza";
    case CaptureFormat::Npy: return "npy";
  }
  return "auto";
}

CaptureFormat detect_capture_format(const std::string& path) {
  const FileKind kind = probe_file(path);
  switch (kind) {
    case FileKind::Npy: return CaptureFormat::Npy;
    case FileKind::Mat5:
    case FileKind::Mat73: {
      MatFile mat(path);
      if (mat.has("rect_data")) return CaptureFormat::Stanford;
      if (mat.has("meas")) return CaptureFormat::FkDataset;
      std::string list;
      for (const auto& n : mat.variable_names()) list += (list.empty() ? "" : ", ") + n;
      throw InputError(path + ": .mat file holds neither 'rect_data' (Stanford) nor 'meas' (f-k); it has: " +
                       (list.empty() ? "nothing" : list));
    }
    case FileKind::Hdf5:
      if (hdf5_has(path, "data") && hdf5_has(path, "cameraGridPositions")) return CaptureFormat::Zaragoza;
      if (hdf5_has(path, "rect_data")) return CaptureFormat::Stanford;
      if (hdf5_has(path, "meas")) return CaptureFormat::FkDataset;
      throw InputError(path + ": HDF5 file is not a known capture layout (no 'data' + 'cameraGridPositions', 'rect_data' or 'meas')");
    case FileKind::Text:
    case FileKind::Unknown:
      break;
  }
  throw InputError(path + ": unknown file format (" + file_kind_name(kind) +
                   "); expected .mat, Zaragoza HDF5 or .npy");
}

Capture read_capture(const std::string& path, const CaptureReadOptions& options) {
  CaptureFormat format = options.format;
  if (format == CaptureFormat::Auto) format = detect_capture_format(path);
  else probe_file(path);  // missing / empty files get the same clear message either way
  // A tofgrid only means something to the f-k layout; elsewhere it would be ignored in silence.
  if (!options.tof_path.empty() && format != CaptureFormat::FkDataset)
    throw InputError("--tof " + options.tof_path + ": a tofgrid applies to f-k layout captures only, and " + path +
                     " is in the " + capture_format_name(format) + " layout");
  Capture capture;
  switch (format) {
    case CaptureFormat::Stanford: capture = read_stanford_capture(path, options); break;
    case CaptureFormat::FkDataset: capture = read_fk_capture(path, options); break;
    case CaptureFormat::Zaragoza: capture = read_zaragoza_capture(path, options); break;
    case CaptureFormat::Npy: capture = read_npy_capture(path, options); break;
    case CaptureFormat::Auto: break;
  }
  capture.format = format;
  capture.path = path;
  capture.cube.validate(path);
  return capture;
}

Capture read_stanford_capture(const std::string& path, const CaptureReadOptions& options) {
  MatFile mat(path);
  const NumericArray data = mat.read("rect_data");
  require_rank3(path, "rect_data", data);
  Capture capture;
  double half_width;
  if (options.wall_half_width_m) {
    half_width = *options.wall_half_width_m;
  } else {
    half_width = mat.read_scalar("width");
  }
  // Files written by `nlos simulate` carry their bin width in `bin_ps`.
  double bin_ps = kStanfordNativeBinPs;
  if (options.bin_width_ps) {
    bin_ps = *options.bin_width_ps;
  } else if (mat.has("bin_ps")) {
    bin_ps = mat.read_scalar("bin_ps");
    capture.notes.push_back("bin width from the file's bin_ps variable");
  } else {
    capture.stanford_native = true;
    capture.notes.push_back("bin width: Stanford native 4 ps");
  }
  capture.cube = TransientCube(static_cast<int>(data.dims[0]), static_cast<int>(data.dims[1]),
                               static_cast<int>(data.dims[2]), bin_ps * 1e-12, half_width);
  fill_from_matlab_order(capture.cube, data);
  return capture;
}

Capture read_npy_capture(const std::string& path, const CaptureReadOptions& options) {
  const NpyArray a = read_npy(path);
  if (a.shape.size() != 3) {
    std::ostringstream msg;
    msg << path << ": .npy cube has rank " << a.shape.size() << ", expected shape (Nx, Ny, T)";
    throw InputError(msg.str());
  }
  if (!options.bin_width_ps) throw InputError(path + ": a .npy cube needs --bin-ps (time-bin width in picoseconds)");
  if (!options.wall_half_width_m) throw InputError(path + ": a .npy cube needs --wall-width (wall half-width in metres)");
  Capture capture;
  capture.cube = TransientCube(static_cast<int>(a.shape[0]), static_cast<int>(a.shape[1]),
                               static_cast<int>(a.shape[2]), *options.bin_width_ps * 1e-12,
                               *options.wall_half_width_m);
  // (Nx, Ny, T) in C order is exactly the cube's own layout.
  for (std::size_t i = 0; i < a.values.size(); ++i) capture.cube.counts[i] = static_cast<float>(a.values[i]);
  return capture;
}

}  // namespace nlos
