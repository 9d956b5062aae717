#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "core/errors.hpp"
#include "core/parallel.hpp"
#include "deconv/convolution_model.hpp"
#include "deconv/restoration_fit.hpp"
#include "pipeline/reconstruction_backend.hpp"
#include "recon/fk_migration.hpp"

namespace nlos {
namespace {

std::string format_bytes(double bytes) {
  std::ostringstream s;
  s.precision(3);
  s << bytes / (1024.0 * 1024 * 1024) << " GiB";
  return s.str();
}

// Memory the kernel could hand out now (MemAvailable counts reclaimable page cache, which
// the free-page count does not); falls back to free pages where /proc is missing.
double available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  return static_cast<double>(sysconf(_SC_AVPHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
}

}  // namespace

// The padded work grid plus (for LCT) the filter spectrum, complex double each.
void CpuBackend::check_fits(const ConfocalGeometry& g, bool lct) const {
  const double grid = 8.0 * g.nt * g.n * g.n * sizeof(Complex);
  const double need = grid * (lct ? 2.0 : 1.0) + grid / 4;
  const double available = available_memory_bytes();
  if (available > 0 && need > available) {
    std::ostringstream msg;
    msg << "reconstruction of " << g.n << " x " << g.n << " x " << g.nt << " needs about " << format_bytes(need)
        << " of memory, " << format_bytes(available) << " is free; bin in time (--binning) or crop the capture";
    throw InputError(msg.str());
  }
}

Volume CpuBackend::lct(const TransientCube& cube, const LctSettings& settings, StageTimes* times) {
  return lct(cube, settings, times, nullptr);
}

Volume CpuBackend::lct(const TransientCube& cube, const LctSettings& settings, StageTimes* times,
                       std::optional<WienerGcv>* gcv, const TransientCube* gcv_source) {
  LightConeTransform lct;
  {
    ScopedStage stage(times, "lct.prepare");
    lct.prepare(ConfocalGeometry::of(cube, "LCT"), settings);
  }
  WienerGcv choice;
  Volume v = lct.run(cube, times, &choice, gcv_source);
  if (gcv && settings.snr_by_gcv) *gcv = std::move(choice);
  return v;
}

Volume CpuBackend::fk(const TransientCube& cube, StageTimes* times) {
  FkMigration fk;
  {
    ScopedStage stage(times, "fk.prepare");
    fk.prepare(ConfocalGeometry::of(cube, "f-k"));
  }
  return fk.run(cube, times);
}

RestorationResult CpuBackend::restore(const TransientCube& cube, const RestorationRequest& r, StageTimes* times) {
  RestorationResult restored;
  {
    ScopedStage stage(times, std::string("deconvolution.") + deconv_method_name(r.settings->method));
    restored = restore_cube(cube, r.first_valid_bin, *r.irf, *r.settings, r.progress);
  }
  ScopedStage fit(times, "deconvolution.fit");
  assess_restoration_fit(cube, *r.irf, restored);
  return restored;
}

ReconstructionOutputs CpuBackend::reconstruct(const TransientCube& cube, const RestorationRequest* request,
                                              RestorationResult* restoration, bool lct_method,
                                              const LctSettings& settings, const OutputRequest& outputs,
                                              StageTimes* times) {
  ReconstructionOutputs out;
  if (!request) {
    out.volume = lct_method ? lct(cube, settings, times, &out.wiener_gcv) : fk(cube, times);
  } else {
    RestorationResult r = restore(cube, *request, times);
    if (lct_method && settings.snr_by_gcv) {
      // GCV scores the restoration as the capture would show it (convolve_cube_with_irf).
      TransientCube as_captured;
      {
        ScopedStage stage(times, "lct.reblur_for_gcv");
        as_captured = convolve_cube_with_irf(r.cube, *request->irf);
      }
      out.volume = lct(r.cube, settings, times, &out.wiener_gcv, &as_captured);
    } else {
      out.volume = lct_method ? lct(r.cube, settings, times, &out.wiener_gcv) : fk(r.cube, times);
    }
    r.cube = TransientCube();
    if (restoration) *restoration = std::move(r);
  }
  if (outputs.projections) {
    ScopedStage stage(times, "projections");
    out.projections = project_volume(out.volume, *outputs.projections);
  }
  if (!outputs.volume) out.volume.data = std::vector<float>();
  return out;
}

Json CpuBackend::report() const {
  Json j = Json::object();
  j["name"] = "cpu";
  j["threads"] = worker_threads();
  return j;
}

}  // namespace nlos
