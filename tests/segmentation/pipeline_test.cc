#include "segmentation/segmentation.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include <gtest/gtest.h>

#include "segmentation/phantom_volume.h"
#include "segmentation/volume_io.h"

namespace coilsim::segmentation {
namespace {

// Connected surfaces of a mesh (vertices joined by triangles).
int SurfaceCount(const TriMesh& m) {
  std::vector<int> parent(m.vertices_m.rows());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
    parent[find(m.triangles(f, 1))] = find(m.triangles(f, 0));
    parent[find(m.triangles(f, 2))] = find(m.triangles(f, 0));
  }
  int count = 0;
  for (size_t v = 0; v < parent.size(); ++v) count += find(static_cast<int>(v)) == static_cast<int>(v);
  return count;
}

// Every phantom kind through the whole pipeline (Otsu threshold, seed in the
// sac, refinement, the sac plane): the sac volume within 2 % of the analytic one.
TEST(Pipeline, PhantomKindsSacVolume) {
  for (PhantomKind kind : {PhantomKind::kSidewall, PhantomKind::kLobulated, PhantomKind::kEllipsoidal,
                           PhantomKind::kWideNeck}) {
    const PhantomShape shape = MakePhantomShape(kind);
    const NeckPlane plane = PhantomSacPlane(shape);
    const double analytic = PhantomSacVolume(shape, plane, 0.04e-3);
    PipelineParams params;
    params.seed_m = shape.sac_center_m;
    params.neck = plane;
    PipelineResult result;
    std::string error;
    ASSERT_TRUE(RunPipeline(RenderPhantomVolume(shape, {}), params, &result, &error)) << error;
    EXPECT_TRUE(result.wall_report.IsClosedOutwardWall()) << PhantomKindName(kind);
    EXPECT_EQ(SurfaceCount(result.wall), 1);
    const double relative = result.sac.morphology.sac_volume_m3 / analytic - 1.0;
    std::printf("%-12s sac volume %.2f mm3, analytic %.2f mm3 (%+.2f %%), neck %.2f mm, dome %.2f mm, AR %.2f\n",
                PhantomKindName(kind), 1e9 * result.sac.morphology.sac_volume_m3, 1e9 * analytic, 1e2 * relative,
                1e3 * result.sac.morphology.neck_diameter_m, 1e3 * result.sac.morphology.dome_height_m,
                result.sac.morphology.aspect_ratio);
    EXPECT_LT(std::abs(relative), 0.02) << PhantomKindName(kind);
  }
}

// The real 3D rotational angiography (voxel size not recorded: 0.3 mm
// assumed). Sac centre near voxel (110, 107, 160), the parent vessel (carotid
// siphon) below it near voxel (113, 87, 160); the neck plane was chosen by a
// scan of planes between them (docs/segmentation.md): point (33.54, 28.47,
// 48.00) mm, normal (-0.105, 0.699, -0.707), sac ball 10 mm.
TEST(PipelineData, AneurismVtiThresholds80And128) {
  const std::string path = std::string(COILSIM_SHARED_DIR) + "/data/volumes/aneurism.vti";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "reference data absent: " << path;
  Volume volume;
  std::string error;
  VolumeReadOptions read;
  read.spacing_override_m = 0.3e-3;
  ASSERT_TRUE(ReadVolume(path, read, &volume, &error)) << error;
  double volumes[2] = {0, 0};
  const double thresholds[2] = {80, 128};
  for (int t = 0; t < 2; ++t) {
    PipelineParams params;
    params.threshold = thresholds[t];
    params.seed_m = 0.3e-3 * Eigen::Vector3d(110, 107, 160);
    NeckPlane plane;
    plane.point_m = 1e-3 * Eigen::Vector3d(33.54, 28.47, 48.00);
    plane.normal = Eigen::Vector3d(-0.105, 0.699, -0.707).normalized();
    params.neck = plane;
    params.sac_radius_m = 10e-3;
    PipelineResult result;
    ASSERT_TRUE(RunPipeline(volume, params, &result, &error)) << error;
    EXPECT_TRUE(result.wall_report.IsClosedOutwardWall());
    EXPECT_EQ(result.wall_report.non_manifold_edge_count, 0);
    EXPECT_EQ(SurfaceCount(result.wall), 1) << result.region.filled_count << " cavity voxels filled";
    EXPECT_GT(result.initial_wall.triangles.rows(), 100000);
    volumes[t] = result.sac.morphology.sac_volume_m3;
    const SacMorphology& m = result.sac.morphology;
    std::printf("T %.0f: wall %d triangles (chi %d), sac %.1f mm3, neck %.2f mm, dome %.2f mm, width %.2f mm, "
                "%d outlets\n",
                thresholds[t], result.wall_report.triangle_count, result.wall_report.euler_characteristic,
                1e9 * m.sac_volume_m3, 1e3 * m.neck_diameter_m, 1e3 * m.dome_height_m, 1e3 * m.max_width_m,
                result.sac.outlet_count);
  }
  EXPECT_LT(std::abs(volumes[1] / volumes[0] - 1.0), 0.10);
}

}  // namespace
}  // namespace coilsim::segmentation
