// One reconstruction from a capture file to an output folder: read, preprocess, reconstruct
// (LCT or f-k), write volume.npy, the pictures and report.json. The command-line tool maps its
// flags onto ReconstructionJob; tests drive the same code.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/stage_timer.hpp"
#include "core/volume.hpp"
#include "io/capture_reader.hpp"
#include "io/json_writer.hpp"
#include "pipeline/reconstruction_backend.hpp"
#include "pipeline/pixel_status.hpp"
#include "pipeline/restoration_stage.hpp"
#include "preprocess/preprocess.hpp"
#include "recon/light_cone_transform.hpp"
#include "render/projections.hpp"

namespace nlos {

enum class Method { Lct, Fk };
Method parse_method(const std::string& name);  // throws InputError
const char* method_name(Method m);

struct ReconstructionJob {
  std::string input;
  CaptureReadOptions read;
  Method method = Method::Lct;
  // Unset values take the defaults of the capture's format (see resolve_preprocess()).
  std::optional<int> binning_log2;
  std::optional<int> trim_native_bins;
  std::optional<int> keep_bins;
  bool diffuse = false;                // t^4 weighting and snr 0.08 unless snr is given
  std::optional<double> snr;
  bool snr_by_gcv = false;             // --snr auto: LCT chooses its constant by GCV (recon/wiener_gcv), on
                                       // the cube, or behind a restoration on it convolved with the IRF
  bool snr_reference = false;          // --snr reference: the reference's constant, behind a restoration too
  std::optional<Falloff> falloff;      // overrides what `diffuse` implies
  bool backprojection = false;
  DeconvolutionOptions deconv;  // method None: LCT/f-k on the raw (preprocessed) cube
  std::optional<double> zmin_m, zmax_m;
  RenderSettings render;
  // Pictures only: show the depths where the capture has echoes (widened by 5 cm) rather
  // than the whole histogram range, which for t^4 weighting is dominated by far-range noise.
  // Ignored when zmin/zmax are given; volume.npy always holds the full (or cropped) volume.
  bool display_echo_window = true;
  // What the run produces: volume.npy and/or the pictures (front, top, side, depth). A device
  // backend sends back only these: without the volume, just the projections leave the device.
  bool write_volume = true;
  bool write_pictures = true;
  std::string out_dir;
  // Where LCT / f-k run; null: the CPU reference. Not owned.
  ReconstructionBackend* backend = nullptr;
};

using ProgressFn = std::function<void(const std::string&)>;

struct ReconstructionResult {
  Volume volume;  // without voxels when the job did not ask for the volume
  std::optional<VolumeProjections> projections;  // the pictures' inputs, in `volume`'s slices
  double display_zmin_m = 0, display_zmax_m = 0;
  PixelStatusGrid pixel_status;  // the restoration's, written as status.npy / status.png; no pixels without one
  Json report;
  std::vector<std::string> files;
};

// The format defaults: Stanford captures at their native 4 ps are binned x4 (to 16 ps) with the
// first 600 native bins zeroed; f-k layout captures keep their first 512 bins after the tof
// shift; the rest are used as they are.
PreprocessSettings resolve_preprocess(const ReconstructionJob& job, const Capture& capture);

// Read + preprocess, as every job starts.
struct PreparedCapture {
  Capture capture;
  PreprocessSettings settings;
  PreprocessReport report;
  TransientCube cube;
};
PreparedCapture read_and_preprocess(const ReconstructionJob& job, const ProgressFn& progress, StageTimes* times);
Json input_report(const PreparedCapture& prepared);
Json stage_times_report(const StageTimes& times);  // seconds per stage and their total
// LCT's settings for `job`. Without --snr, LCT of a capture takes the reference's constant
// (0.08 diffuse, 0.8 retroreflective: the reference code's volumes), and LCT behind a
// restoration chooses its own by GCV on the restored cube convolved with the IRF, never below
// the reference's: a restored cube is no noisier than the capture it came from, so it gets at
// least the capture's constant, and GCV may raise it.
LctSettings resolve_lct(const ReconstructionJob& job);
// Whether `job` takes that default: behind a restoration, no --snr given, LCT with its Wiener filter.
bool snr_by_gcv_at_least_reference(const ReconstructionJob& job);
// The progress line and the report.json object of a Wiener constant chosen by GCV; `restored`:
// a restoration ran in front, and GCV scored its cube convolved back with the IRF.
std::string wiener_choice_summary(const WienerGcv& gcv, bool restored);
Json wiener_gcv_report(const WienerGcv& gcv, bool restored);

// Depth range the pictures show (metres); see ReconstructionJob::display_echo_window.
struct DepthRange {
  double zmin_m = 0, zmax_m = 0;
};

// Everything up to the outputs the job asks for, no files written: the volume (cropped to
// zmin/zmax; voxels only if job.write_volume) and, if job.write_pictures, the projections
// over the picture depth range, numbered in the returned volume's slices. `pixel_status`, if
// given, receives the restoration's per-pixel statuses (left without pixels when none ran).
ReconstructionOutputs reconstruct_outputs(const ReconstructionJob& job, const ProgressFn& progress, Json* report,
                                          StageTimes* times, DepthRange* display = nullptr,
                                          PixelStatusGrid* pixel_status = nullptr);
// The volume alone, whatever the job's output flags (tests and benchmarks).
Volume reconstruct_volume(const ReconstructionJob& job, const ProgressFn& progress, Json* report,
                          StageTimes* times, DepthRange* display = nullptr);

// The whole job, outputs included; all or nothing on disk.
ReconstructionResult run_reconstruction(const ReconstructionJob& job, const ProgressFn& progress);

}  // namespace nlos
