// Readers: every capture and the IRF in ../shared/data, and self-written files of the
// layouts that are not there (f-k dataset, Zaragoza HDF5, NumPy, CSV/NumPy IRFs, v7.3 Stanford).
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "io/capture_reader.hpp"
#include "io/irf_reader.hpp"
#include "io/mat_file.hpp"
#include "io/npy.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

using test::scratch_dir;
using test::shared_file;

struct SharedCapture {
  const char* file;
  int n, nt;
  double half_width;
};

void PrintTo(const SharedCapture& c, std::ostream* os) { *os << c.file; }

class SharedCaptures : public ::testing::TestWithParam<SharedCapture> {};

TEST_P(SharedCaptures, ReadsStanfordLayoutWithNativeBins) {
  REQUIRE_SHARED_DATA();
  const SharedCapture& c = GetParam();
  const std::string path = shared_file(c.file);
  EXPECT_EQ(detect_capture_format(path), CaptureFormat::Stanford);
  const Capture cap = read_capture(path, {});
  EXPECT_EQ(cap.cube.nx, c.n);
  EXPECT_EQ(cap.cube.ny, c.n);
  EXPECT_EQ(cap.cube.nt, c.nt);
  EXPECT_DOUBLE_EQ(cap.cube.wall_half_width_m, c.half_width);
  EXPECT_DOUBLE_EQ(cap.cube.bin_width_s, 4e-12);
  EXPECT_GT(cap.cube.total_counts(), 0);
}

INSTANTIATE_TEST_SUITE_P(AllStanfordFiles, SharedCaptures,
                         ::testing::Values(SharedCapture{"data_s_u.mat", 64, 2048, 0.35},
                                           SharedCapture{"data_exit_sign.mat", 64, 2048, 0.40},
                                           SharedCapture{"data_diffuse_s.mat", 64, 2048, 0.35},
                                           SharedCapture{"data_outdoor_s.mat", 32, 4096, 0.50}));

TEST(StanfordReader, KeepsAxisOrderAndCountsOfDataSU) {
  REQUIRE_SHARED_DATA();
  const Capture cap = read_capture(shared_file("data_s_u.mat"), {});
  // PROVENANCE.md: 53.2 M counts, 4.83 M after bin 600, strongest echo near bin 1162.
  EXPECT_NEAR(cap.cube.total_counts() / 1e6, 53.2, 0.05);
  const auto profile = cap.cube.temporal_profile();
  double after = 0;
  std::size_t best = 600;
  for (std::size_t t = 600; t < profile.size(); ++t) {
    after += profile[t];
    if (profile[t] > profile[best]) best = t;
  }
  EXPECT_NEAR(after / 1e6, 4.83, 0.01);
  EXPECT_NEAR(static_cast<double>(best), 1162, 3);
  // Axis order: the cube's x is rect_data's first index. Compare one transient with the raw array.
  MatFile mat(shared_file("data_s_u.mat"));
  const NumericArray raw = mat.read("rect_data");
  const int ix = 5, iy = 40;
  for (int t = 1100; t < 1200; ++t)
    ASSERT_EQ(cap.cube.at(ix, iy, t), static_cast<float>(raw.values[ix + 64 * (iy + 64 * t)]));
}

TEST(StanfordReader, BinWidthAndWallWidthCanBeOverridden) {
  REQUIRE_SHARED_DATA();
  CaptureReadOptions opt;
  opt.bin_width_ps = 8;
  opt.wall_half_width_m = 0.5;
  const Capture cap = read_capture(shared_file("data_s_u.mat"), opt);
  EXPECT_DOUBLE_EQ(cap.cube.bin_width_s, 8e-12);
  EXPECT_DOUBLE_EQ(cap.cube.wall_half_width_m, 0.5);
}

TEST(StanfordReader, ReadsV73FilesWrittenByUs) {
  const std::string path = scratch_dir("v73") + "/capture.mat";
  NumericArray rect{{3, 2, 5}, std::vector<double>(30)};
  for (int i = 0; i < 30; ++i) rect.values[i] = i;
  MatFile::write(path, {{"rect_data", rect}, {"width", NumericArray{{1, 1}, {0.25}}}}, true);
  const Capture cap = read_capture(path, {});
  EXPECT_EQ(cap.format, CaptureFormat::Stanford);
  EXPECT_EQ(cap.cube.nx, 3);
  EXPECT_EQ(cap.cube.ny, 2);
  EXPECT_EQ(cap.cube.nt, 5);
  EXPECT_EQ(cap.cube.at(2, 1, 4), 2 + 3 * (1 + 2 * 4));
  EXPECT_DOUBLE_EQ(cap.cube.wall_half_width_m, 0.25);
}

TEST(IrfReader, ReadsMeasuredSpadJitter) {
  REQUIRE_SHARED_DATA();
  const Irf irf = read_irf(shared_file("spad_jitter_4ps_system.mat"));
  ASSERT_EQ(irf.counts.size(), 901u);
  ASSERT_TRUE(irf.has_times());
  const double step = (irf.time_s.back() - irf.time_s.front()) / 900;
  EXPECT_NEAR(step * 1e12, 0.814, 0.001);
  EXPECT_NEAR(irf.time_s[irf.peak_index()], 0.0, 1e-15);  // peak at t = 0
  EXPECT_NEAR(irf.fwhm_samples() * step * 1e12, 36, 2);   // FWHM about 36 ps
}

TEST(IrfReader, ReadsTwoColumnCsvWithHeader) {
  const std::string path = scratch_dir("irf") + "/irf.csv";
  std::ofstream(path) << "time_s,counts\n0,1\n1e-12,4\n2e-12,9\n3e-12,4\n4e-12,1\n";
  const Irf irf = read_irf(path);
  ASSERT_EQ(irf.counts.size(), 5u);
  EXPECT_DOUBLE_EQ(irf.counts[2], 9);
  EXPECT_DOUBLE_EQ(irf.time_s[3], 3e-12);
  EXPECT_EQ(irf.peak_index(), 2u);
  EXPECT_NEAR(irf.fwhm_samples(), 1.8, 1e-12);  // half max 4.5: from 1.1 to 2.9
}

TEST(IrfReader, ReadsNpyCountsAtCaptureBins) {
  const std::string path = scratch_dir("irf") + "/irf.npy";
  const std::vector<float> counts = {0, 2, 10, 3, 1};
  write_npy_f32(path, {5}, counts.data());
  const Irf irf = read_irf(path);
  EXPECT_FALSE(irf.has_times());
  EXPECT_EQ(irf.counts.size(), 5u);
  EXPECT_EQ(irf.peak_index(), 2u);
}

TEST(IrfReader, RejectsBadIrfs) {
  const std::string dir = scratch_dir("irfbad");
  std::ofstream(dir + "/nan.csv") << "0,1\n1e-12,nan\n";
  EXPECT_THROW(read_irf(dir + "/nan.csv"), InputError);
  std::ofstream(dir + "/zero.csv") << "0,0\n1e-12,0\n";
  EXPECT_THROW(read_irf(dir + "/zero.csv"), InputError);
  std::ofstream(dir + "/back.csv") << "1e-12,1\n0,2\n";
  EXPECT_THROW(read_irf(dir + "/back.csv"), InputError);
  std::ofstream(dir + "/words.csv") << "t,c\n0,1\nabc,def\n";
  EXPECT_THROW(read_irf(dir + "/words.csv"), InputError);
}

// --- f-k dataset layout ---------------------------------------------------------------------

TEST(FkReader, ReadsMeasAndSeparateTofgrid) {
  const std::string dir = scratch_dir("fk");
  const int n = 4, nt = 16;
  NumericArray meas{{n, n, nt}, std::vector<double>(n * n * nt, 0.0)};
  for (int ix = 0; ix < n; ++ix)
    for (int iy = 0; iy < n; ++iy) meas.values[ix + n * (iy + n * (3 + ix))] = 10 + ix + 4 * iy;
  NumericArray tof{{n, n}, std::vector<double>(n * n, 0.0)};
  for (int ix = 0; ix < n; ++ix)
    for (int iy = 0; iy < n; ++iy) tof.values[ix + n * iy] = 32.0 * ix + 5;  // ps: floor -> ix bins
  MatFile::write(dir + "/meas.mat", {{"meas", meas}}, true);
  MatFile::write(dir + "/tof.mat", {{"tofgrid", tof}}, true);

  EXPECT_EQ(detect_capture_format(dir + "/meas.mat"), CaptureFormat::FkDataset);
  CaptureReadOptions opt;
  opt.tof_path = dir + "/tof.mat";
  const Capture cap = read_capture(dir + "/meas.mat", opt);
  EXPECT_EQ(cap.format, CaptureFormat::FkDataset);
  EXPECT_DOUBLE_EQ(cap.cube.bin_width_s, 32e-12);
  EXPECT_DOUBLE_EQ(cap.cube.wall_half_width_m, 1.0);  // dataset default, noted
  EXPECT_FALSE(cap.notes.empty());
  EXPECT_EQ(cap.cube.at(2, 3, 5), 10 + 2 + 12);
  ASSERT_EQ(cap.tof_grid_ps.size(), static_cast<std::size_t>(n * n));
  EXPECT_DOUBLE_EQ(cap.tof_grid_ps[2 * n + 3], 32.0 * 2 + 5);
}

TEST(FkReader, TofgridOfWrongSizeIsRejected) {
  const std::string dir = scratch_dir("fkbad");
  MatFile::write(dir + "/meas.mat", {{"meas", NumericArray{{2, 2, 4}, std::vector<double>(16, 1.0)}}}, true);
  MatFile::write(dir + "/tof.mat", {{"tofgrid", NumericArray{{3, 1}, {1, 2, 3}}}}, true);
  CaptureReadOptions opt;
  opt.tof_path = dir + "/tof.mat";
  EXPECT_THROW(read_capture(dir + "/meas.mat", opt), InputError);
}

// --- Zaragoza HDF5 layout -------------------------------------------------------------------

void h5_write(hid_t file, const char* name, const std::vector<hsize_t>& dims, const std::vector<double>& v) {
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  hid_t ds = H5Dcreate2(file, name, H5T_IEEE_F32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  H5Dclose(ds);
  H5Sclose(space);
}

// (colours, time, bounces, sx, sy) with a return in bounce slot `b` at bin 10 + ix for each pixel.
std::string write_zaragoza(const std::string& dir, bool with_devices, bool confocal = true) {
  const std::string path = dir + "/capture.hdf5";
  const hsize_t colours = 1, nt = with_devices ? 256 : 32, bounces = 3, sx = 4, sy = 4;
  std::vector<double> data(colours * nt * bounces * sx * sy, 0.0);
  for (hsize_t ix = 0; ix < sx; ++ix)
    for (hsize_t iy = 0; iy < sy; ++iy) {
      data[(((0 * nt + 10 + ix) * bounces + 0) * sx + ix) * sy + iy] = 100;  // direct light: dropped
      data[(((0 * nt + 10 + ix) * bounces + 1) * sx + ix) * sy + iy] = 1 + iy;
      data[(((0 * nt + 12 + ix) * bounces + 2) * sx + ix) * sy + iy] = 2;
    }
  std::vector<double> grid(3 * sx * sy);
  for (hsize_t ix = 0; ix < sx; ++ix)
    for (hsize_t iy = 0; iy < sy; ++iy) {
      grid[(0 * sx + ix) * sy + iy] = -0.5 + ix / 3.0;
      grid[(1 * sx + ix) * sy + iy] = -0.5 + iy / 3.0;
      grid[(2 * sx + ix) * sy + iy] = 0;
    }
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  h5_write(f, "data", {colours, nt, bounces, sx, sy}, data);
  h5_write(f, "deltaT", {1}, {with_devices ? 0.01 : 0.003});  // metres of path a bin
  h5_write(f, "t0", {1}, {with_devices ? 1.6 : 0.0});
  h5_write(f, "cameraGridPositions", {3, sx, sy}, grid);
  h5_write(f, "cameraGridSize", {2}, {1.0, 1.0});
  h5_write(f, "isConfocal", {1}, {confocal ? 1.0 : 0.0});
  if (with_devices) {
    // Both devices 0.3 m in front of the wall centre: legs of 0.6 to 1.54 m.
    h5_write(f, "cameraPosition", {3}, {0, 0, 0.3});
    h5_write(f, "laserPosition", {3}, {0, 0, 0.3});
  }
  H5Fclose(f);
  return path;
}

TEST(ZaragozaReader, SumsBouncesFromTheSecondAndConvertsUnits) {
  const std::string path = write_zaragoza(scratch_dir("zar"), false);
  EXPECT_EQ(detect_capture_format(path), CaptureFormat::Zaragoza);
  const Capture cap = read_capture(path, {});
  EXPECT_EQ(cap.cube.nx, 4);
  EXPECT_EQ(cap.cube.ny, 4);
  EXPECT_EQ(cap.cube.nt, 32);
  EXPECT_NEAR(cap.cube.bin_width_s, 0.003 / 3e8, 1e-18);  // stored as float32
  EXPECT_DOUBLE_EQ(cap.cube.wall_half_width_m, 0.5);
  for (int ix = 0; ix < 4; ++ix)
    for (int iy = 0; iy < 4; ++iy) {
      EXPECT_FLOAT_EQ(cap.cube.at(ix, iy, 10 + ix), 1 + iy) << "direct slot must not be summed";
      EXPECT_FLOAT_EQ(cap.cube.at(ix, iy, 12 + ix), 2);
    }
  EXPECT_DOUBLE_EQ(cap.cube.total_counts(), 16 * 2 + 4 * (1 + 2 + 3 + 4));
}

TEST(ZaragozaReader, RemovesDeviceLegsPerScanPoint) {
  const std::string path = write_zaragoza(scratch_dir("zar2"), true);
  const Capture cap = read_capture(path, {});
  // Scan point (ix, iy): legs = 2 * sqrt(x^2 + y^2 + 0.09); shift = round((1.6 - legs) / 0.01).
  for (int ix = 0; ix < 4; ++ix)
    for (int iy = 0; iy < 4; ++iy) {
      const double x = -0.5 + ix / 3.0, y = -0.5 + iy / 3.0;
      const long shift = std::lround((1.6 - 2 * std::sqrt(x * x + y * y + 0.09)) / 0.01);
      ASSERT_GT(shift, 0);
      EXPECT_FLOAT_EQ(cap.cube.at(ix, iy, static_cast<int>(12 + ix + shift)), 2) << ix << "," << iy;
      EXPECT_FLOAT_EQ(cap.cube.at(ix, iy, static_cast<int>(10 + ix + shift)), 1 + iy) << ix << "," << iy;
    }
}

TEST(ZaragozaReader, RejectsNonConfocal) {
  const std::string path = write_zaragoza(scratch_dir("zar3"), false, false);
  EXPECT_THROW(read_capture(path, {}), InputError);
}

// --- NumPy cubes ----------------------------------------------------------------------------

TEST(NpyReader, ReadsCubeWithBinAndWallFromOptions) {
  const std::string path = scratch_dir("npy") + "/cube.npy";
  std::vector<float> v(2 * 3 * 4);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i);
  write_npy_f32(path, {2, 3, 4}, v.data());
  CaptureReadOptions opt;
  EXPECT_THROW(read_capture(path, opt), InputError);  // no bin width, no wall width
  opt.bin_width_ps = 16;
  EXPECT_THROW(read_capture(path, opt), InputError);
  opt.wall_half_width_m = 0.3;
  const Capture cap = read_capture(path, opt);
  EXPECT_EQ(cap.format, CaptureFormat::Npy);
  EXPECT_EQ(cap.cube.nx, 2);
  EXPECT_EQ(cap.cube.ny, 3);
  EXPECT_EQ(cap.cube.nt, 4);
  EXPECT_EQ(cap.cube.at(1, 2, 3), 23);
  EXPECT_DOUBLE_EQ(cap.cube.bin_width_s, 16e-12);
}

TEST(NpyReader, ReadsFortranOrderAndIntegerDtypes) {
  // Hand-made header: uint16, Fortran order, shape (2, 3).
  const std::string path = scratch_dir("npyf") + "/f.npy";
  std::string header = "{'descr': '<u2', 'fortran_order': True, 'shape': (2, 3), }";
  header.append(64 - (10 + header.size() + 1) % 64, ' ');
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const char len[2] = {static_cast<char>(header.size() & 0xff), static_cast<char>(header.size() >> 8)};
  out.write(len, 2);
  out << header;
  const uint16_t f_order[6] = {0, 10, 1, 11, 2, 12};  // element (i, j) = 10 i + j
  out.write(reinterpret_cast<const char*>(f_order), sizeof f_order);
  out.close();
  const NpyArray a = read_npy(path);
  ASSERT_EQ(a.shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(a.values, (std::vector<double>{0, 1, 2, 10, 11, 12}));
}

TEST(FormatDetection, UsesContentNotName) {
  REQUIRE_SHARED_DATA();
  const std::string dir = scratch_dir("detect");
  const std::string renamed = dir + "/capture.npy";  // a .mat with the wrong extension
  std::filesystem::copy_file(shared_file("data_s_u.mat"), renamed);
  EXPECT_EQ(detect_capture_format(renamed), CaptureFormat::Stanford);
  std::ofstream(dir + "/junk.mat", std::ios::binary) << std::string("\x01\x02\x03\xff\xfe", 5);
  EXPECT_THROW(detect_capture_format(dir + "/junk.mat"), InputError);
}

TEST(FormatDetection, ExplicitFormatOverridesDetection) {
  REQUIRE_SHARED_DATA();
  CaptureReadOptions opt;
  opt.format = CaptureFormat::FkDataset;  // data_s_u has no `meas`
  EXPECT_THROW(read_capture(shared_file("data_s_u.mat"), opt), InputError);
  EXPECT_EQ(parse_capture_format("zaragoza"), CaptureFormat::Zaragoza);
  EXPECT_THROW(parse_capture_format("tiff"), InputError);
}

}  // namespace
}  // namespace nlos
