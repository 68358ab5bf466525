#include "segmentation/active_surface.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "segmentation/iso_surface.h"
#include "segmentation/mesh_check.h"
#include "segmentation/mesh_distance.h"
#include "segmentation/phantom_volume.h"
#include "segmentation/region.h"

namespace coilsim::segmentation {
namespace {

// The rows of `points` with |x| < x_max (the vessel is cut by the grid's x
// faces, where the segmented surface gets flat caps the phantom does not have).
MatX3d Central(const MatX3d& points, double x_max) {
  MatX3d out(points.rows(), 3);
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    if (std::abs(points(i, 0)) < x_max) out.row(n++) = points.row(i);
  out.conservativeResize(n, 3);
  return out;
}

struct Accuracy {
  double mean_voxels, hausdorff_voxels;
};

Accuracy Compare(const TriMesh& ours, const TriMesh& exact, double x_max, double voxel) {
  const std::vector<double> d1 = DistancesToMesh(Central(ours.vertices_m, x_max), exact);
  const std::vector<double> d2 = DistancesToMesh(Central(exact.vertices_m, x_max), ours);
  double sum = 0.0, worst = 0.0;
  for (double d : d1) {
    sum += d;
    worst = std::max(worst, d);
  }
  for (double d : d2) worst = std::max(worst, d);
  return {sum / d1.size() / voxel, worst / voxel};
}

// Paper section 2's claim on the sidewall phantom (0.3 mm voxels, PSF 0.5
// voxel, noise sigma 4 on a contrast of 180): the refined surface is closer to
// the analytic wall than the marching-cubes surface it starts from.
TEST(ActiveSurface, RefinesThePhantomBeyondMarchingCubes) {
  const PhantomShape shape = MakePhantomShape(PhantomKind::kSidewall);
  PhantomVolumeParams params;
  const Volume volume = RenderPhantomVolume(shape, params);
  const double voxel = params.voxel_m;
  std::vector<std::uint8_t> mask;
  RegionStats region;
  std::string error;
  ASSERT_TRUE(SelectRegion(volume, std::nullopt, shape.sac_center_m, &mask, &region, &error)) << error;
  TriMesh mc;
  ASSERT_TRUE(ExtractIsoSurface(RegionImage(volume, mask, region.threshold), {region.threshold, true, true}, &mc,
                                &error))
      << error;
  TriMesh exact;
  ASSERT_TRUE(ExtractIsoSurface(SamplePhantomDistance(shape, 0.1e-3), {0.0, true, true}, &exact, &error)) << error;
  const double x_max = 0.5 * shape.vessel_length_m - params.vessel_cut_m - 2e-3;
  const Accuracy before = Compare(mc, exact, x_max, voxel);

  TriMesh refined = mc;
  ActiveSurfaceParams p;
  ActiveSurfaceStats stats;
  ASSERT_TRUE(RefineSurface(ExternalField(volume, p.smoothing_sigma_voxels), p, &refined, &stats, &error)) << error;
  const Accuracy after = Compare(refined, exact, x_max, voxel);
  std::printf("threshold %.1f (Otsu); marching cubes: mean %.4f voxel, Hausdorff %.3f voxel; refined: mean %.4f, "
              "Hausdorff %.3f; %lld moves, %lld clamped, %lld halved, %lld rejected; E %.1f -> %.1f\n",
              region.threshold, before.mean_voxels, before.hausdorff_voxels, after.mean_voxels,
              after.hausdorff_voxels, stats.moves, stats.clamped_moves, stats.halved_moves, stats.rejected_moves,
              stats.energy_initial, stats.energy_final);
  EXPECT_LT(after.mean_voxels, 0.1);
  EXPECT_LT(after.mean_voxels, before.mean_voxels);
  EXPECT_LT(after.hausdorff_voxels, 0.5);
  EXPECT_LT(stats.energy_final, stats.energy_initial);
  // Still one closed, manifold, outward surface with the same connectivity.
  const MeshReport r = CheckMesh(refined);
  EXPECT_TRUE(r.IsClosedOutwardWall());
  EXPECT_EQ(r.degenerate_triangle_count, 0);
  EXPECT_EQ(refined.triangles, mc.triangles);
}

TEST(ActiveSurface, RejectsBadParameters) {
  TriMesh mesh;
  Volume field;
  std::string error;
  ActiveSurfaceParams p;
  p.step = 0.0;
  EXPECT_FALSE(RefineSurface(field, p, &mesh, nullptr, &error));
  EXPECT_NE(error.find("step"), std::string::npos);
}

}  // namespace
}  // namespace coilsim::segmentation
