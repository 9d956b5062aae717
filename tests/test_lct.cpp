// Light-cone transform: a simulated point target, the reference volume of data_s_u, and the
// depths of the letters and of the exit sign.
#include "core/errors.hpp"
#include "io/npy.hpp"
#include "pipeline/reconstruction.hpp"
#include "recon/light_cone_transform.hpp"
#include "recon_test_util.hpp"
#include "sim/confocal_forward.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

struct PointCase {
  int ix, iy, depth_bin;
  Falloff falloff;
};

void PrintTo(const PointCase& c, std::ostream* os) {
  *os << "point at voxel (x " << c.ix << ", y " << c.iy << ", z " << c.depth_bin << ")"
      << (c.falloff == Falloff::Diffuse ? " diffuse" : " retroreflective");
}

class LctPointTarget : public ::testing::TestWithParam<PointCase> {};

TEST_P(LctPointTarget, PeakIsAtThePointsVoxel) {
  const PointCase& pc = GetParam();
  const ScanSettings scan = test::stanford_like_scan(pc.falloff);
  const ScenePoint p = test::point_at_voxel(scan, pc.ix, pc.iy, pc.depth_bin);
  const TransientCube cube = simulate_confocal({p}, scan);

  LightConeTransform lct;
  LctSettings s;
  s.falloff = pc.falloff;
  s.snr = pc.falloff == Falloff::Diffuse ? 0.08 : 0.8;
  lct.prepare(ConfocalGeometry::of(cube, "LCT"), s);
  const Volume v = lct.run(cube);
  const VolumeStats st = compute_stats(v);
  // Laterally within one voxel: the reference PSF puts the cone's apex between two grid
  // samples (linspace(-1, 1, 2N) has no zero), so the peak may land half a voxel towards +x/+y.
  EXPECT_NEAR(st.argmax_x, pc.ix, 1);
  EXPECT_NEAR(st.argmax_y, pc.iy, 1);
  // In depth within two voxels (4.8 mm): the one-sample-per-column cone of the reference
  // PSF biases off-axis points by up to two bins; f-k (test_fk) is exact on the same scenes.
  EXPECT_NEAR(st.argmax_z, pc.depth_bin, 2) << "depth " << v.depth_of_slice(st.argmax_z) << " m vs " << p.z << " m";
}

INSTANTIATE_TEST_SUITE_P(Points, LctPointTarget,
                         ::testing::Values(PointCase{16, 10, 262, Falloff::Retroreflective},
                                           PointCase{8, 22, 200, Falloff::Retroreflective},
                                           PointCase{20, 14, 330, Falloff::Diffuse}));

TEST(Lct, RejectsGeometryMismatchAndNonSquareGrids) {
  TransientCube a(4, 4, 16, 16e-12, 0.5), b(4, 4, 32, 16e-12, 0.5), c(4, 2, 16, 16e-12, 0.5);
  a.at(0, 0, 5) = b.at(0, 0, 5) = 1;
  LightConeTransform lct;
  lct.prepare(ConfocalGeometry::of(a, "LCT"), {});
  EXPECT_THROW(lct.run(b), InputError);
  EXPECT_THROW(ConfocalGeometry::of(c, "LCT"), InputError);
}

// data_s_u with the reference settings, computed once for the tests below.
const Volume& data_s_u_volume() {
  static const Volume v = [] {
    ReconstructionJob job;
    job.input = test::shared_file("data_s_u.mat");
    return reconstruct_volume(job, nullptr, nullptr, nullptr);
  }();
  return v;
}

TEST(LctOnMeasuredData, MatchesReferenceVolumeOfDataSU) {
  REQUIRE_SHARED_DATA();
  const Volume& v = data_s_u_volume();
  const NpyArray ref = read_npy(test::shared_file("reference/data_s_u_lct.npy"));
  ASSERT_EQ(ref.shape, (std::vector<std::size_t>{static_cast<std::size_t>(v.nz), static_cast<std::size_t>(v.ny),
                                                 static_cast<std::size_t>(v.nx)}));
  EXPECT_LE(relative_l2(v.data, ref.values), 1e-6);
}

TEST(LctOnMeasuredData, FindsTheLettersOfDataSUAtTheirDepths) {
  REQUIRE_SHARED_DATA();
  const Volume& v = data_s_u_volume();
  const double s_depth = test::strongest_depth(v, {}, 0);
  const double u_depth = test::strongest_depth(v, {s_depth}, 0.15);
  EXPECT_NEAR(s_depth, 0.63, 0.02) << "the S";
  EXPECT_NEAR(u_depth, 1.03, 0.02) << "the U";
}

TEST(LctOnMeasuredData, FindsTheExitSign) {
  REQUIRE_SHARED_DATA();
  ReconstructionJob job;
  job.input = test::shared_file("data_exit_sign.mat");
  const Volume v = reconstruct_volume(job, nullptr, nullptr, nullptr);
  EXPECT_NEAR(test::strongest_depth(v, {}, 0), 0.82, 0.02);
}

}  // namespace
}  // namespace nlos
