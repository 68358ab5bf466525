#include "segmentation/sac.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "segmentation/active_surface.h"
#include "segmentation/iso_surface.h"
#include "segmentation/mesh_check.h"
#include "segmentation/phantom_volume.h"
#include "segmentation/region.h"

namespace coilsim::segmentation {
namespace {

using Eigen::Vector3d;

// A sphere of radius R = 3 mm cut at height d = 1 mm above its centre: a cap
// of height R - d, volume pi (R - d)^2 (3 R - (R - d)) / 3, neck radius sqrt(R^2 - d^2).
TEST(Sac, SphereCap) {
  const double r = 3e-3, d = 1e-3;
  const TriMesh sphere = MakeSphereSac(2 * r, Vector3d::Zero(), 5);
  NeckPlane plane;
  plane.point_m = Vector3d(0, 0, d);
  SacResult sac;
  std::string error;
  ASSERT_TRUE(IsolateSac(sphere, plane, 0.0, &sac, &error)) << error;
  EXPECT_TRUE(CheckMesh(sac.closed_sac).IsClosedOutwardWall());
  EXPECT_GT(CheckMesh(sac.wall).boundary_edge_count, 0);
  const double height = r - d;
  const double cap = M_PI * height * height * (3 * r - height) / 3;
  // The inscribed polyhedron (s = 5, edges ~0.2 mm) loses ~3 h^2 / (8 R^2) ~ 0.2 % of the volume.
  EXPECT_NEAR(sac.morphology.sac_volume_m3, cap, 5e-3 * cap);
  EXPECT_NEAR(sac.morphology.neck_diameter_m, 2 * std::sqrt(r * r - d * d), 2e-3 * r);
  EXPECT_NEAR(sac.morphology.neck_max_width_m, 2 * std::sqrt(r * r - d * d), 2e-3 * r);
  EXPECT_NEAR(sac.morphology.dome_height_m, height, 1e-3 * r);
  // The widest section, the equator, lies below the plane: the neck is the widest.
  EXPECT_NEAR(sac.morphology.max_width_m, 2 * std::sqrt(r * r - d * d), 2e-3 * r);
  EXPECT_NEAR(sac.morphology.wall_area_m2, 2 * M_PI * r * height, 5e-3 * 2 * M_PI * r * height);
  EXPECT_NEAR(sac.morphology.aspect_ratio, height / (2 * std::sqrt(r * r - d * d)), 1e-2);
  for (Eigen::Index i = 0; i < sac.neck_contour_m.rows(); ++i) EXPECT_NEAR(sac.neck_contour_m(i, 2), d, 1e-12);
  // The plane from three points, oriented towards the dome.
  NeckPlane from_points;
  ASSERT_TRUE(NeckPlaneFromPoints(Vector3d(1e-3, 0, d), Vector3d(0, 1e-3, d), Vector3d(-1e-3, -1e-3, d),
                                  Vector3d(0, 0, r), &from_points, &error));
  EXPECT_LT((from_points.normal - Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_FALSE(NeckPlaneFromPoints(Vector3d::Zero(), Vector3d(1e-3, 0, 0), Vector3d(2e-3, 0, 0), Vector3d::UnitZ(),
                                   &from_points, &error));
  // A plane that misses the sphere.
  plane.point_m = Vector3d(0, 0, 2 * r);
  EXPECT_FALSE(IsolateSac(sphere, plane, 0.0, &sac, &error));
}

// The sidewall phantom: the exact wall's sac against the integrated volume,
// then the segmented (marching cubes + active surface) wall's sac: within 2 %.
TEST(Sac, SidewallPhantomVolume) {
  const PhantomShape shape = MakePhantomShape(PhantomKind::kSidewall);
  const NeckPlane plane = PhantomSacPlane(shape);
  const double analytic = PhantomSacVolume(shape, plane, 0.04e-3);
  TriMesh exact;
  std::string error;
  ASSERT_TRUE(ExtractIsoSurface(SamplePhantomDistance(shape, 0.1e-3), {0.0, true, true}, &exact, &error)) << error;
  SacResult exact_sac;
  ASSERT_TRUE(IsolateSac(exact, plane, 5e-3, &exact_sac, &error)) << error;
  EXPECT_NEAR(exact_sac.morphology.sac_volume_m3, analytic, 2e-3 * analytic);

  PhantomVolumeParams params;
  const Volume volume = RenderPhantomVolume(shape, params);
  std::vector<std::uint8_t> mask;
  RegionStats region;
  ASSERT_TRUE(SelectRegion(volume, std::nullopt, shape.sac_center_m, &mask, &region, &error)) << error;
  TriMesh wall;
  ASSERT_TRUE(ExtractIsoSurface(RegionImage(volume, mask, region.threshold), {region.threshold, true, true}, &wall,
                                &error));
  SacResult mc_sac, refined_sac;
  ASSERT_TRUE(IsolateSac(wall, plane, 5e-3, &mc_sac, &error)) << error;
  ActiveSurfaceParams p;
  ASSERT_TRUE(RefineSurface(ExternalField(volume, p.smoothing_sigma_voxels), p, &wall, nullptr, &error)) << error;
  ASSERT_TRUE(IsolateSac(wall, plane, 5e-3, &refined_sac, &error)) << error;
  const double mc_error = mc_sac.morphology.sac_volume_m3 / analytic - 1.0;
  const double refined_error = refined_sac.morphology.sac_volume_m3 / analytic - 1.0;
  std::printf("sac volume: analytic %.3f mm3, exact mesh %.3f, marching cubes %.3f (%+.2f %%), refined %.3f "
              "(%+.2f %%); neck diameter %.3f mm, dome height %.3f mm, max width %.3f mm\n",
              1e9 * analytic, 1e9 * exact_sac.morphology.sac_volume_m3, 1e9 * mc_sac.morphology.sac_volume_m3,
              1e2 * mc_error, 1e9 * refined_sac.morphology.sac_volume_m3, 1e2 * refined_error,
              1e3 * refined_sac.morphology.neck_diameter_m, 1e3 * refined_sac.morphology.dome_height_m,
              1e3 * refined_sac.morphology.max_width_m);
  EXPECT_LT(std::abs(refined_error), 0.02);
  EXPECT_TRUE(CheckMesh(refined_sac.closed_sac).IsClosedOutwardWall());

  // The neck plane at the neck curve's mean height crosses the parent vessel
  // along its length: inside the 5 mm sac ball that cut runs onto the sphere, refused.
  SacResult bad;
  EXPECT_FALSE(IsolateSac(exact, PhantomNeckPlane(shape), 5e-3, &bad, &error));
  std::printf("mean-height neck plane: %s\n", error.c_str());
}

}  // namespace
}  // namespace coilsim::segmentation
