// The Vulkan backend from the command line: device listing, --backend / --device, the report's
// device facts and device stage times, agreement of the two backends, and the one-line errors
// for a bad flag or a cube the device cannot hold.
#include <filesystem>
#include <fstream>
#include <iterator>

#include "gpu_test_support.hpp"
#include "io/npy.hpp"
#include "io/png_writer.hpp"
#include "metrics/metrics.hpp"
#include "sim/confocal_forward.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {
namespace fs = std::filesystem;

using test::run_nlos;

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

std::string point_capture(const std::string& dir, int n, int nt) {
  ScanSettings scan;
  scan.n = n;
  scan.nt = nt;
  const TransientCube c = simulate_confocal({{0.1, -0.1, 0.2, 1.0}, {-0.1, 0.05, 0.3, 0.5}}, scan);
  const std::string path = dir + "/capture.npy";
  write_npy_f32(path, {static_cast<std::size_t>(n), static_cast<std::size_t>(n), static_cast<std::size_t>(nt)},
                c.counts.data());
  return path;
}

class GpuCli : public test::GpuTest {};

TEST_F(GpuCli, DevicesListsTheDeviceAndItsLimits) {
  const auto r = run_nlos({"devices"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("0: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(gpu().context().info().name), std::string::npos) << r.out;
  for (const char* what : {"storage binding", "shared memory", "subgroup", "device-local memory"})
    EXPECT_NE(r.out.find(what), std::string::npos) << what;
}

TEST_F(GpuCli, BothBackendsGiveTheSameVolumesAndTheReportNamesTheDevice) {
  const std::string dir = test::scratch_dir("gpu_cli");
  const std::string input = point_capture(dir, 16, 128);
  for (const char* method : {"lct", "fk"}) {
    std::vector<NpyArray> volumes;
    for (const char* backend : {"cpu", "gpu"}) {
      const std::string out = dir + "/" + method + "_" + backend;
      std::vector<std::string> args = {"reconstruct", input, "--method", method, "--backend", backend,
                                       "--bin-ps", "16", "--wall-width", "0.5", "--out", out, "--quiet"};
      if (std::string(backend) == "gpu") {
        args.push_back("--device");
        args.push_back("0");
      }
      const auto run = run_nlos(args);
      ASSERT_EQ(run.exit_code, 0) << run.err;
      volumes.push_back(read_npy(out + "/volume.npy"));
      const std::string report = read_text(out + "/report.json");
      EXPECT_NE(report.find(std::string("\"name\": \"") + backend + "\""), std::string::npos) << report;
      if (std::string(backend) == "gpu") {
        EXPECT_NE(report.find("\"device\": \"" + gpu().context().info().name + "\""), std::string::npos);
        EXPECT_NE(report.find("\"device_stage_seconds\""), std::string::npos);
        EXPECT_NE(report.find("\"stage_to_own_ffts_ratio\""), std::string::npos);
      }
    }
    std::vector<double> cpu(volumes[0].values.begin(), volumes[0].values.end());
    std::vector<float> gpu_values(volumes[1].values.begin(), volumes[1].values.end());
    EXPECT_LE(relative_l2(gpu_values, cpu), 1e-5) << method;
  }
}

// --snr auto on the device: the constant the CPU chooses, its own device stage, the same volume.
TEST_F(GpuCli, SnrAutoChoosesTheCpusConstantOnTheDevice) {
  const std::string dir = test::scratch_dir("gpu_cli_snr_auto");
  const std::string input = point_capture(dir, 16, 128);
  std::vector<NpyArray> volumes;
  std::vector<std::string> reports;
  for (const char* backend : {"cpu", "gpu"}) {
    const std::string out = dir + "/" + backend;
    const auto run = run_nlos({"reconstruct", input, "--snr", "auto", "--backend", backend, "--bin-ps", "16",
                               "--wall-width", "0.5", "--out", out, "--quiet"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    volumes.push_back(read_npy(out + "/volume.npy"));
    reports.push_back(read_text(out + "/report.json"));
  }
  auto chosen = [](const std::string& report) {
    const std::size_t at = report.find("\"chosen\": ");
    return at == std::string::npos ? std::string() : report.substr(at, report.find(',', at) - at);
  };
  EXPECT_FALSE(chosen(reports[0]).empty()) << reports[0];
  EXPECT_EQ(chosen(reports[1]), chosen(reports[0]));
  EXPECT_NE(reports[1].find("\"lct.choose_snr\""), std::string::npos) << reports[1];
  std::vector<double> cpu(volumes[0].values.begin(), volumes[0].values.end());
  std::vector<float> gpu_values(volumes[1].values.begin(), volumes[1].values.end());
  EXPECT_LE(relative_l2(gpu_values, cpu), 1e-5);
}

// --snr auto behind SBL, restored on the CPU as on a CPU Vulkan device by default and
// reconstructed on the device: GCV scores the restored cube convolved with the IRF on both
// backends (the device's irf_convolve.comp, timed as lct.reblur_for_gcv), the same choice,
// the report says what was scored, and the volumes agree within 1e-5.
TEST_F(GpuCli, SnrAutoBehindSblScoresTheRestorationConvolvedWithTheIrfOnBothBackends) {
  const std::string dir = test::scratch_dir("gpu_cli_snr_auto_sbl");
  const std::string input = point_capture(dir, 16, 128);
  std::vector<NpyArray> volumes;
  std::vector<std::string> reports;
  for (const char* backend : {"cpu", "gpu"}) {
    const std::string out = dir + "/" + backend;
    const auto run = run_nlos({"reconstruct", input, "--deconv", "sbl", "--snr", "auto", "--backend", backend,
                               "--bin-ps", "16", "--wall-width", "0.5", "--out", out});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("LCT Wiener constant chosen by GCV on the restored cube convolved with the IRF: snr "),
              std::string::npos) << run.out;
    volumes.push_back(read_npy(out + "/volume.npy"));
    reports.push_back(read_text(out + "/report.json"));
    EXPECT_NE(reports.back().find("\"scored_on\": \"the restored cube convolved with the IRF\""), std::string::npos)
        << reports.back();
  }
  auto chosen = [](const std::string& report) {
    const std::size_t at = report.find("\"chosen\": ");
    return at == std::string::npos ? std::string() : report.substr(at, report.find(',', at) - at);
  };
  EXPECT_FALSE(chosen(reports[0]).empty()) << reports[0];
  EXPECT_EQ(chosen(reports[1]), chosen(reports[0]));
  EXPECT_NE(reports[1].find("\"lct.reblur_for_gcv\""), std::string::npos) << reports[1];
  EXPECT_NE(reports[1].find("\"deconvolution_on_cpu\""), std::string::npos) << "SBL restored on the CPU";
  std::vector<double> cpu(volumes[0].values.begin(), volumes[0].values.end());
  std::vector<float> gpu_values(volumes[1].values.begin(), volumes[1].values.end());
  EXPECT_LE(relative_l2(gpu_values, cpu), 1e-5);
}

// Pictures only: the volume never leaves the device; the pictures are those of a run that
// also downloads the volume, and within one grey level of the CPU backend's.
TEST_F(GpuCli, PicturesOnlyLeaveTheVolumeOnTheDevice) {
  const std::string dir = test::scratch_dir("gpu_cli_pictures");
  const std::string input = point_capture(dir, 16, 128);
  auto run = [&](const char* backend, const char* outputs, bool crop = false) {
    const std::string out = dir + "/" + backend + "_" + outputs + (crop ? "_crop" : "");
    std::vector<std::string> args = {"reconstruct", input, "--backend", backend, "--bin-ps", "16", "--wall-width",
                                     "0.5", "--out", out, "--quiet"};
    if (*outputs) {
      args.push_back("--outputs");
      args.push_back(outputs);
    }
    if (crop)
      for (const char* a : {"--zmin", "0.15", "--zmax", "0.35"}) args.push_back(a);
    const auto r = run_nlos(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  };
  auto worst_difference = [](const RgbImage& a, const RgbImage& b) {
    int worst = a.rgb.size() == b.rgb.size() ? 0 : 255;
    for (std::size_t i = 0; i < std::min(a.rgb.size(), b.rgb.size()); ++i)
      worst = std::max(worst, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
    return worst;
  };
  const std::string pictures = run("gpu", "pictures");
  EXPECT_FALSE(fs::exists(pictures + "/volume.npy"));
  EXPECT_EQ(test::count_files(pictures), 5);
  const std::string report = read_text(pictures + "/report.json");
  EXPECT_NE(report.find("\"projections\""), std::string::npos) << "a device stage time for the projections";
  EXPECT_NE(report.find("not downloaded"), std::string::npos) << report;
  const std::string both = run("gpu", ""), cpu = run("cpu", "");
  for (const char* png : {"front.png", "top.png", "side.png", "depth.png"}) {
    const RgbImage a = read_png(pictures + "/" + png), b = read_png(both + "/" + png), c = read_png(cpu + "/" + png);
    EXPECT_EQ(a.rgb, b.rgb) << png;
    EXPECT_LE(worst_difference(a, c), 1) << png;
  }
  // A depth crop with pictures only: the projections are renumbered into the crop's slices
  // (depth.png colours by depth) and the report gives the cropped geometry.
  const std::string cropped = run("gpu", "pictures", true), cropped_cpu = run("cpu", "", true);
  for (const char* png : {"front.png", "top.png", "side.png", "depth.png"})
    EXPECT_LE(worst_difference(read_png(cropped + "/" + png), read_png(cropped_cpu + "/" + png)), 1) << png;
  const NpyArray cpu_crop = read_npy(cropped_cpu + "/volume.npy");
  const std::string report_text = read_text(cropped + "/report.json");
  const std::size_t shape = report_text.find("\"shape_zyx\"");
  ASSERT_NE(shape, std::string::npos);
  EXPECT_EQ(std::stoul(report_text.substr(report_text.find('[', shape) + 1)), cpu_crop.shape[0]) << "cropped slices";
  // The strongest voxel's depth, from the projections' peak slices on the device and from the
  // whole cropped volume on the CPU: the same (a wrong renumbering would move it).
  auto peak_depth = [](const std::string& text) {
    const std::size_t at = text.find("\"depth_m\"", text.find("\"peak\"", text.find("\"volume\": {")));
    return std::stod(text.substr(text.find(':', at) + 1));
  };
  EXPECT_NEAR(peak_depth(report_text), peak_depth(read_text(cropped_cpu + "/report.json")), 1e-6);
  const std::string volume_only = run("gpu", "volume");
  EXPECT_TRUE(fs::exists(volume_only + "/volume.npy"));
  EXPECT_FALSE(fs::exists(volume_only + "/front.png"));
}

// A restoration on the device writes the same per-pixel status files as on the CPU, also when
// only the pictures come back: the states agree on all but at most 1 pixel in 50 (a pixel that
// converges in the last iterations before the cap on one backend may reach the cap on the
// other: float32 against double in the stopping test, as test_gpu_deconv states), the
// iterations of pixels in the same state within 3 and their photon-starved marks alike.
TEST_F(GpuCli, DeviceRestorationWritesThePixelStatusOfTheCpu) {
  const std::string dir = test::scratch_dir("gpu_cli_status");
  const std::string input = point_capture(dir, 16, 128);
  std::vector<NpyArray> statuses;
  const std::size_t c = 8;  // status.npy's channels (kPixelStatusChannels)
  for (const char* backend : {"cpu", "gpu"}) {
    const std::string out = dir + "/" + backend;
    std::vector<std::string> args = {"reconstruct", input, "--deconv", "sbl", "--backend", backend, "--outputs",
                                     "pictures", "--bin-ps", "16", "--wall-width", "0.5", "--out", out, "--quiet"};
    if (std::string(backend) == "gpu") args.push_back("--device-sbl");  // SBL on lavapipe too, not its CPU fallback
    const auto r = run_nlos(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out + "/status.png"));
    EXPECT_NE(read_text(out + "/report.json").find("\"pixel_status\""), std::string::npos);
    statuses.push_back(read_npy(out + "/status.npy"));
    ASSERT_EQ(statuses.back().shape, (std::vector<std::size_t>{16, 16, c})) << backend;
  }
  int differ = 0, restored = 0;
  for (std::size_t p = 0; p < 256; ++p) {
    const double cpu_state = statuses[0].values[p * c], gpu_state = statuses[1].values[p * c];
    restored += cpu_state != 0;
    if (cpu_state != gpu_state) {
      ++differ;
      continue;
    }
    EXPECT_NEAR(statuses[0].values[p * c + 1], statuses[1].values[p * c + 1], 3) << "iterations, pixel " << p;
    EXPECT_EQ(statuses[1].values[p * c + 6], statuses[0].values[p * c + 6]) << "starved on one backend only, pixel " << p;
  }
  EXPECT_GT(restored, 0);
  EXPECT_LE(differ * 50, 256) << differ << " pixels in another state";
}

// Each pixel's fit to the counts (status.npy's last channel) is the host's from the restored
// cube on both backends, the device's downloaded once: on a simulated letter's photon counts
// the two agree within 0.005 + 1 % of reduced chi-square (float32 on the device).
TEST_F(GpuCli, DeviceRestorationsFitIsTheCpusFromItsRestoredCube) {
  const std::string dir = test::scratch_dir("gpu_cli_fit");
  const std::string capture = dir + "/letter.mat";
  const auto sim = run_nlos({"simulate", "--scene", "letter:E,depth=0.5,size=0.6", "--grid", "8", "--bins", "256",
                             "--irf", "gauss:200", "--photons", "2e5", "--seed", "3", "--out", capture, "--quiet"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  std::vector<NpyArray> statuses;
  for (const char* backend : {"cpu", "gpu"}) {
    const std::string out = dir + "/" + backend;
    std::vector<std::string> args = {"reconstruct", capture, "--deconv", "sbl", "--irf", "gauss:200", "--backend",
                                     backend, "--outputs", "pictures", "--out", out, "--quiet"};
    if (std::string(backend) == "gpu") args.push_back("--device-sbl");
    const auto r = run_nlos(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    statuses.push_back(read_npy(out + "/status.npy"));
    ASSERT_EQ(statuses.back().shape, (std::vector<std::size_t>{8, 8, 8})) << backend;
  }
  int assessed = 0;
  for (std::size_t p = 0; p < 64; ++p) {
    const double cpu_fit = statuses[0].values[p * 8 + 7], gpu_fit = statuses[1].values[p * 8 + 7];
    EXPECT_NEAR(gpu_fit, cpu_fit, 0.005 + 0.01 * cpu_fit) << "fit reduced chi-square, pixel " << p;
    assessed += cpu_fit > 0 && statuses[0].values[p * 8] == 1;  // converged on the CPU
  }
  EXPECT_GT(assessed, 32) << "converged pixels with a fit to compare";
}

struct BadFlag {
  std::vector<std::string> extra;
  const char* expect;
};

TEST_F(GpuCli, BadBackendFlagsAndOversizedCubesGetOneLineAndNoOutput) {
  const std::string dir = test::scratch_dir("gpu_cli_bad");
  const std::string small = point_capture(dir, 8, 64);
  const std::vector<BadFlag> cases = {
      {{small, "--backend", "fpga"}, "--backend must be gpu or cpu"},
      {{small, "--backend", "gpu", "--device", "99"}, "--device 99"},
      {{small, "--backend", "gpu", "--device", "no-such-device"}, "no Vulkan device has that"},
      {{small, "--backend", "cpu", "--device", "0"}, "needs --backend gpu"},
      {{small, "--outputs", "volume,movie"}, "--outputs takes volume and/or pictures"},
      {{small, "--outputs", ","}, "--outputs: ask for the volume, the pictures or both"},
  };
  for (const BadFlag& c : cases) {
    std::vector<std::string> args = {"reconstruct"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    for (const char* f : {"--bin-ps", "16", "--wall-width", "0.5", "--out"}) args.push_back(f);
    args.push_back(dir + "/out");
    const auto r = run_nlos(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out")) << c.expect;
  }
}

// A work grid that needs more than the 8 bindings a split buffer may use: one line, exit 2,
// no output. The per-binding limit is lowered to 1 MiB so that a small capture shows it (the
// 32 x 32 x 256 LCT grid, complex once it must be split, is 64 x 64 x 512 complex floats, 16 MiB).
TEST_F(GpuCli, AGridBeyondEightBindingsIsRefusedWithTheSizes) {
  const std::string dir = test::scratch_dir("gpu_cli_limit");
  const std::string input = point_capture(dir, 32, 256);
  setenv("NLOS_MAX_BINDING_BYTES", "1048576", 1);
  const auto r = run_nlos({"reconstruct", input, "--backend", "gpu", "--bin-ps", "16", "--wall-width", "0.5", "--out",
                           dir + "/out"});
  unsetenv("NLOS_MAX_BINDING_BYTES");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("the LCT work grid needs 16 MiB, more than 8 storage bindings of 1 MiB"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

}  // namespace
}  // namespace nlos
