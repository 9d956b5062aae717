#include "recon/geometry.hpp"

#include <sstream>

#include "core/errors.hpp"

namespace nlos {

ConfocalGeometry ConfocalGeometry::of(const TransientCube& cube, const std::string& method) {
  if (!cube.confocal) throw InputError(method + " needs a confocal capture");
  if (cube.nx != cube.ny) {
    std::ostringstream msg;
    msg << method << " needs a square scan grid (got " << cube.nx << " x " << cube.ny << ")";
    throw InputError(msg.str());
  }
  if (cube.nt < 2) throw InputError(method + " needs at least 2 time bins");
  return ConfocalGeometry{cube.nx, cube.nt, cube.bin_width_s, cube.wall_half_width_m};
}

}  // namespace nlos
