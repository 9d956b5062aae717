// Zaragoza NLOS dataset (Galindo et al. 2019), confocal captures, HDF5.
//
// In the file's (C) order `data` is (colours, time, bounces, sx, sy). Bounce slot 0 holds the
// direct light, so the hidden-scene signal is the sum from the second slot on; colours are
// summed. `deltaT` and `t0` are optical path lengths in metres (bin width and the path of
// bin 0). When `cameraPosition` / `laserPosition` are present, time still contains the
// device-to-wall legs, which are removed per scan point so that bin 0 is the moment light
// leaves the wall, as for the other layouts.
#include <hdf5.h>

#include <cmath>
#include <sstream>

#include "core/constants.hpp"
#include "core/errors.hpp"
#include "io/capture_reader.hpp"

namespace nlos {
namespace {

class H5File {
 public:
  explicit H5File(const std::string& path) : path_(path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    id_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id_ < 0) throw InputError(path + ": not a readable HDF5 file");
  }
  ~H5File() { H5Fclose(id_); }
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  bool has(const char* name) const { return H5Lexists(id_, name, H5P_DEFAULT) > 0; }

  std::vector<double> read(const char* name, std::vector<hsize_t>* dims_out = nullptr) const {
    if (!has(name)) throw InputError(path_ + ": no dataset '" + name + "' (Zaragoza layout)");
    hid_t ds = H5Dopen2(id_, name, H5P_DEFAULT);
    if (ds < 0) throw InputError(path_ + ": cannot open dataset '" + name + "'");
    hid_t space = H5Dget_space(ds);
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(rank > 0 ? rank : 0);
    if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    hsize_t n = 1;
    for (hsize_t d : dims) n *= d;
    std::vector<double> values(n);
    const herr_t rc = H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Sclose(space);
    H5Dclose(ds);
    if (rc < 0) throw InputError(path_ + ": cannot read dataset '" + name + "' as numbers");
    if (dims_out) *dims_out = dims;
    return values;
  }

  double scalar(const char* name) const {
    const auto v = read(name);
    if (v.empty()) throw InputError(path_ + ": dataset '" + name + "' is empty");
    return v[0];
  }

 private:
  std::string path_;
  hid_t id_ = -1;
};

// Positions stored as (3, A, B) or (A, B, 3); returns the 3-vector of grid point (a, b).
struct GridPositions {
  std::vector<double> v;
  std::vector<hsize_t> dims;
  bool components_first() const { return dims.size() == 3 && dims[0] == 3; }
  void at(std::size_t a, std::size_t b, double out[3]) const {
    for (int k = 0; k < 3; ++k)
      out[k] = components_first() ? v[(k * dims[1] + a) * dims[2] + b] : v[(a * dims[1] + b) * 3 + k];
  }
};

}  // namespace

Capture read_zaragoza_capture(const std::string& path, const CaptureReadOptions& options) {
  H5File file(path);
  if (file.has("isConfocal") && file.scalar("isConfocal") == 0.0)
    throw InputError(path + ": non-confocal Zaragoza capture; only confocal captures are supported");
  std::vector<hsize_t> dims;
  const std::vector<double> data = file.read("data", &dims);
  if (dims.size() != 5) {
    std::ostringstream msg;
    msg << path << ": dataset 'data' has rank " << dims.size()
        << ", expected 5 (colours, time, bounces, sx, sy) for a confocal capture";
    throw InputError(msg.str());
  }
  const std::size_t colours = dims[0], nt = dims[1], bounces = dims[2], sx = dims[3], sy = dims[4];
  const double delta_m = file.scalar("deltaT");
  if (!(delta_m > 0)) throw InputError(path + ": 'deltaT' must be > 0");
  const double t0_m = file.has("t0") ? file.scalar("t0") : 0.0;

  Capture capture;
  double half_width = 0;
  if (options.wall_half_width_m) {
    half_width = *options.wall_half_width_m;
  } else {
    const auto size = file.read("cameraGridSize");
    if (size.empty()) throw InputError(path + ": 'cameraGridSize' is empty");
    half_width = size[0] / 2;
    if (size.size() > 1 && std::abs(size[1] - size[0]) > 1e-9 * std::abs(size[0]))
      capture.notes.push_back("wall is not square; its first side sets the half-width");
  }
  const double bin_s = options.bin_width_ps ? *options.bin_width_ps * 1e-12 : delta_m / kSpeedOfLight;
  capture.cube = TransientCube(static_cast<int>(sx), static_cast<int>(sy), static_cast<int>(nt), bin_s, half_width);

  const std::size_t first_bounce = bounces > 1 ? 1 : 0;
  if (bounces > 1) capture.notes.push_back("summed bounce slots 1.." + std::to_string(bounces - 1) + " (slot 0 is the direct light)");

  // Per scan point delay, in bins, from the path of bin 0 to the moment light leaves the wall.
  GridPositions grid;
  grid.v = file.read("cameraGridPositions", &grid.dims);
  const bool has_devices = file.has("cameraPosition") && file.has("laserPosition");
  std::vector<double> camera, laser;
  if (has_devices) {
    camera = file.read("cameraPosition");
    laser = file.read("laserPosition");
    capture.notes.push_back("removed laser-to-wall and wall-to-camera path per scan point");
  }
  const bool grid_ok = (grid.components_first() && grid.dims[1] == sx && grid.dims[2] == sy) ||
                       (grid.dims.size() == 3 && grid.dims[0] == sx && grid.dims[1] == sy && grid.dims[2] == 3);
  if (has_devices && !grid_ok)
    throw InputError(path + ": 'cameraGridPositions' does not match the scan grid of 'data'");

  for (std::size_t ix = 0; ix < sx; ++ix)
    for (std::size_t iy = 0; iy < sy; ++iy) {
      double legs_m = 0;
      if (has_devices && camera.size() >= 3 && laser.size() >= 3) {
        double p[3];
        grid.at(ix, iy, p);
        legs_m = std::hypot(p[0] - camera[0], p[1] - camera[1], p[2] - camera[2]) +
                 std::hypot(p[0] - laser[0], p[1] - laser[1], p[2] - laser[2]);
      }
      // Wall-referenced path of file bin k is t0 + k*delta - legs: bin k lands at k + shift.
      const long shift = std::lround((t0_m - legs_m) / delta_m);
      float* out = capture.cube.transient(static_cast<int>(ix), static_cast<int>(iy));
      for (std::size_t t = 0; t < nt; ++t) {
        const long dst = static_cast<long>(t) + shift;
        if (dst < 0 || dst >= static_cast<long>(nt)) continue;
        double sum = 0;
        for (std::size_t c = 0; c < colours; ++c)
          for (std::size_t b = first_bounce; b < bounces; ++b)
            sum += data[(((c * nt + t) * bounces + b) * sx + ix) * sy + iy];
        out[dst] += static_cast<float>(sum);
      }
    }
  return capture;
}

}  // namespace nlos
