// f-k migration: a simulated point target and the reference volume of data_s_u.
#include "io/npy.hpp"
#include "pipeline/reconstruction.hpp"
#include "recon/fk_migration.hpp"
#include "recon_test_util.hpp"
#include "sim/confocal_forward.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {

struct PointCase {
  int ix, iy, depth_bin;
};

void PrintTo(const PointCase& c, std::ostream* os) {
  *os << "point at voxel (x " << c.ix << ", y " << c.iy << ", z " << c.depth_bin << ")";
}

class FkPointTarget : public ::testing::TestWithParam<PointCase> {};

TEST_P(FkPointTarget, PeakIsAtThePointsVoxel) {
  const PointCase& pc = GetParam();
  const ScanSettings scan = test::stanford_like_scan(Falloff::Diffuse);
  const ScenePoint p = test::point_at_voxel(scan, pc.ix, pc.iy, pc.depth_bin);
  const TransientCube cube = simulate_confocal({p}, scan);
  FkMigration fk;
  fk.prepare(ConfocalGeometry::of(cube, "f-k"));
  const Volume v = fk.run(cube);
  const VolumeStats st = compute_stats(v);
  EXPECT_EQ(st.argmax_x, pc.ix);
  EXPECT_EQ(st.argmax_y, pc.iy);
  EXPECT_NEAR(st.argmax_z, pc.depth_bin, 1) << "depth " << v.depth_of_slice(st.argmax_z) << " m vs " << p.z << " m";
}

INSTANTIATE_TEST_SUITE_P(Points, FkPointTarget,
                         ::testing::Values(PointCase{16, 10, 262}, PointCase{8, 22, 200}, PointCase{20, 14, 330}));

TEST(FkOnMeasuredData, MatchesReferenceVolumeOfDataSU) {
  REQUIRE_SHARED_DATA();
  ReconstructionJob job;
  job.input = test::shared_file("data_s_u.mat");
  job.method = Method::Fk;
  const Volume v = reconstruct_volume(job, nullptr, nullptr, nullptr);
  const NpyArray ref = read_npy(test::shared_file("reference/data_s_u_fk.npy"));
  ASSERT_EQ(ref.values.size(), v.data.size());
  EXPECT_LE(relative_l2(v.data, ref.values), 1e-4);
}

}  // namespace
}  // namespace nlos
