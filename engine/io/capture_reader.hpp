// Reading measured captures in the layouts the field publishes.
//
//   stanford  MATLAB .mat (v5 or v7.3) with `rect_data` (Nx x Ny x T) and `width` (half-width, m);
//             4 ps bins unless told otherwise (O'Toole et al. 2018).
//   fk        MATLAB v7.3 `meas` (N x N x T, time last) plus `tofgrid` (ps per scan point) from a
//             separate tof.mat; 32 ps bins (Lindell et al. 2019).
//   zaragoza  HDF5 of the Zaragoza NLOS dataset, confocal captures (`data`, `deltaT`, `t0`,
//             `cameraGridPositions`, `cameraGridSize`, `isConfocal`).
//   npy       NumPy cube of shape (Nx, Ny, T); bin width and wall width come from options.
// The format is recognised from the file's content; `format` overrides it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/transient_cube.hpp"

namespace nlos {

enum class CaptureFormat { Auto, Stanford, FkDataset, Zaragoza, Npy };

CaptureFormat parse_capture_format(const std::string& name);  // throws InputError
const char* capture_format_name(CaptureFormat format);

struct CaptureReadOptions {
  CaptureFormat format = CaptureFormat::Auto;
  std::optional<double> bin_width_ps;       // overrides the format's native bin width
  std::optional<double> wall_half_width_m;  // overrides (or supplies) the wall half-width
  std::string tof_path;                     // f-k layout: the tof.mat holding `tofgrid`
};

struct Capture {
  TransientCube cube;
  CaptureFormat format = CaptureFormat::Auto;
  std::string path;
  // f-k layout: per scan point delay in picoseconds, indexed like the cube's pixels
  // (ix * ny + iy); empty when the data are already aligned to the wall.
  std::vector<double> tof_grid_ps;
  // A Stanford file at its native 4 ps bins (no `bin_ps` variable, no --bin-ps): the
  // reference settings (binning x4, 600 bins trimmed) apply by default.
  bool stanford_native = false;
  // Facts a user should know about how the file was read (defaults taken, axes summed...).
  std::vector<std::string> notes;
};

// Recognises the layout of a capture file from its content; throws InputError if it is none.
CaptureFormat detect_capture_format(const std::string& path);

// Reads and validates (no NaN/Inf, not empty, not all zero, positive bin and wall widths).
Capture read_capture(const std::string& path, const CaptureReadOptions& options);

// Per-layout readers (the cube is not yet validated).
Capture read_stanford_capture(const std::string& path, const CaptureReadOptions& options);
Capture read_fk_capture(const std::string& path, const CaptureReadOptions& options);
Capture read_zaragoza_capture(const std::string& path, const CaptureReadOptions& options);
Capture read_npy_capture(const std::string& path, const CaptureReadOptions& options);

}  // namespace nlos
