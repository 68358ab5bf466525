#include "segmentation/phantom_volume.h"

#include <cmath>

#include <gtest/gtest.h>

#include "segmentation/iso_surface.h"
#include "segmentation/mesh_check.h"
#include "segmentation/phantom_mesh.h"

namespace coilsim::segmentation {
namespace {

using Eigen::Vector3d;

TEST(PhantomShape, SidewallNeckPlaneMatchesThePhantomMesh) {
  const PhantomShape shape = MakePhantomShape(PhantomKind::kSidewall);
  SidewallParams p;  // R = 2 mm, sac 6 mm, neck 4 mm: the same construction
  const SidewallPhantom mesh = MakeSidewallAneurysm(p);
  ASSERT_TRUE(mesh.ok()) << mesh.error;
  EXPECT_LT((shape.sac_center_m - mesh.sac_center_m).norm(), 1e-12);
  EXPECT_NEAR(PhantomNeckPlane(shape).point_m.z(), mesh.neck.point_m.z(), 1e-6);
}

// Above the plane through the sac centre the lumen is exactly a half sphere
// (the vessel and the fillet stay below it): 2/3 pi Rs^3.
TEST(PhantomShape, SacVolumeIntegrationOnAHalfSphere) {
  const PhantomShape shape = MakePhantomShape(PhantomKind::kSidewall);
  NeckPlane plane;
  plane.point_m = shape.sac_center_m;
  const double exact = 2.0 / 3.0 * M_PI * std::pow(3e-3, 3);
  EXPECT_NEAR(PhantomSacVolume(shape, plane, 0.04e-3), exact, 1e-4 * exact);
}

TEST(PhantomVolume, EveryKindRendersAndHasAClosedExactSurface) {
  for (PhantomKind kind : {PhantomKind::kSidewall, PhantomKind::kLobulated, PhantomKind::kEllipsoidal,
                           PhantomKind::kWideNeck}) {
    const PhantomShape shape = MakePhantomShape(kind);
    const Volume exact = SamplePhantomDistance(shape, 0.2e-3);
    TriMesh mesh;
    std::string error;
    ASSERT_TRUE(ExtractIsoSurface(exact, {0.0, true, true}, &mesh, &error)) << error;
    const MeshReport r = CheckMesh(mesh);
    EXPECT_TRUE(r.IsClosedOutwardWall()) << PhantomKindName(kind);
    EXPECT_EQ(r.euler_characteristic, 2) << PhantomKindName(kind);
    const NeckPlane neck = PhantomNeckPlane(shape);
    EXPECT_GT(neck.point_m.z(), 0.0);
    EXPECT_LT(neck.point_m.z(), shape.vessel_radius_m);
    EXPECT_GT(PhantomSacVolume(shape, neck, 0.05e-3), 30e-9) << PhantomKindName(kind);
  }
}

TEST(PhantomVolume, IntensitiesNoiseAndSeed) {
  const PhantomShape shape = MakePhantomShape(PhantomKind::kSidewall);
  PhantomVolumeParams p;
  const Volume a = RenderPhantomVolume(shape, p), b = RenderPhantomVolume(shape, p);
  EXPECT_EQ(a.values, b.values);
  p.seed = 2;
  EXPECT_NE(RenderPhantomVolume(shape, p).values, a.values);
  EXPECT_NEAR(a.spacing_m.x(), 0.3e-3, 1e-15);
  // Vessel centre and a background corner: means and the noise spread.
  const Eigen::Vector3i centre = a.WorldToIndex(Vector3d(5e-3, 0, 0)).array().round().cast<int>();
  double in_sum = 0, out_sum = 0, out_sq = 0;
  int count = 0;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        in_sum += a.At(centre[0] + i - 1, centre[1] + j - 1, centre[2] + k - 1);
        const double x = a.At(i, j, k);
        out_sum += x;
        out_sq += x * x;
        ++count;
      }
  EXPECT_NEAR(in_sum / count, 200.0, 4.0);
  EXPECT_NEAR(out_sum / count, 20.0, 4.0);
  // The blur (0.5 voxel) lowers the white noise's spread to ~0.33 of its sigma.
  const double sd = std::sqrt(out_sq / count - std::pow(out_sum / count, 2));
  EXPECT_GT(sd, 0.5);
  EXPECT_LT(sd, 4.0);
  // The vessel crosses the x faces of the grid; the sac is inside it.
  EXPECT_GT(a.At(0, centre[1], centre[2]), 150.0);
  const Vector3d top = a.IndexToWorld((a.size - Eigen::Vector3i::Ones()).cast<double>());
  EXPECT_GT(top.z(), shape.sac_center_m.z() + 3e-3);
}

}  // namespace
}  // namespace coilsim::segmentation
