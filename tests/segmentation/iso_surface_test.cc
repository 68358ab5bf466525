#include "segmentation/iso_surface.h"

#include <cmath>
#include <filesystem>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "segmentation/mesh_check.h"
#include "segmentation/mesh_distance.h"
#include "segmentation/mesh_io.h"
#include "segmentation/volume_io.h"

namespace coilsim::segmentation {
namespace {

// The signed distance to a sphere of radius 3 mm (negated: positive inside),
// sampled on a rotated, mirrored grid of 0.25 mm voxels.
Volume SphereDistance(const Eigen::Matrix3d& direction) {
  Volume v;
  v.size = Eigen::Vector3i(32, 32, 32);
  v.spacing_m = Eigen::Vector3d::Constant(0.25e-3);
  v.direction = direction;
  v.origin_m = -direction * v.spacing_m.cwiseProduct(Eigen::Vector3d::Constant(15.5));
  v.values.resize(v.VoxelCount());
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i)
        v.values[v.Linear(i, j, k)] = static_cast<float>(3e-3 - v.IndexToWorld(Eigen::Vector3d(i, j, k)).norm());
  return v;
}

TEST(IsoSurface, SphereIsClosedOutwardAndOnTheSphere) {
  Eigen::Matrix3d rotation;
  rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d mirror = rotation * Eigen::Vector3d(-1, 1, 1).asDiagonal();
  for (const Eigen::Matrix3d& d : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), rotation, mirror}) {
    const Volume v = SphereDistance(d);
    TriMesh mesh;
    std::string error;
    ASSERT_TRUE(ExtractIsoSurface(v, {0.0, true, true}, &mesh, &error)) << error;
    const MeshReport r = CheckMesh(mesh);
    EXPECT_TRUE(r.IsClosedOutwardWall()) << r.signed_volume_m3;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < mesh.vertices_m.rows(); ++i) {
      worst = std::max(worst, std::abs(mesh.vertices_m.row(i).norm() - 3e-3));
    }
    // Linear interpolation of a distance field along a grid edge of a sphere:
    // error below h^2 / (2 R) = 10 um.
    EXPECT_LT(worst, 0.25e-3 * 0.25e-3 / (2 * 3e-3)) << worst;
    // The same sphere as a level set (negative inside).
    Volume negated = v;
    for (float& x : negated.values) x = -x;
    TriMesh level_set;
    ASSERT_TRUE(ExtractIsoSurface(negated, {0.0, false, true}, &level_set, &error)) << error;
    EXPECT_TRUE(CheckMesh(level_set).IsClosedOutwardWall());
  }
}

// A region touching the border is closed by the padding, open without it.
TEST(IsoSurface, BorderPadding) {
  Volume v = SphereDistance(Eigen::Matrix3d::Identity());
  for (float& x : v.values) x += 1e-3f;  // radius 4 mm > the half-width 3.9 mm of the grid
  TriMesh closed, open;
  std::string error;
  ASSERT_TRUE(ExtractIsoSurface(v, {0.0, true, true}, &closed, &error)) << error;
  ASSERT_TRUE(ExtractIsoSurface(v, {0.0, true, false}, &open, &error)) << error;
  EXPECT_TRUE(CheckMesh(closed).IsClosedOutwardWall());
  EXPECT_GT(CheckMesh(open).boundary_edge_count, 0);
}

// VMTK's marching-cubes surface of its aorta level set at level 0: the same
// triangles, within 1e-3 mm, once our LPS points are mapped to VMTK's RAS.
TEST(IsoSurfaceData, VmtkAortaLevelSetMatchesReference) {
  const std::string dir = std::string(COILSIM_SHARED_DIR) + "/data/vmtk-aorta/";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "reference data absent: " << dir;
  Volume v;
  std::string error;
  ASSERT_TRUE(ReadVolume(dir + "aorta-final-levelset.mha", {}, &v, &error)) << error;
  TriMesh ours, reference;
  ASSERT_TRUE(ExtractIsoSurface(v, {0.0, false, false}, &ours, &error)) << error;
  ASSERT_TRUE(ReadMesh(dir + "aorta-final-levelset-marching-cubes-level0.vtp", 1e-3, &reference, &error)) << error;
  for (Eigen::Index i = 0; i < ours.vertices_m.rows(); ++i) {
    ours.vertices_m(i, 0) = -ours.vertices_m(i, 0);
    ours.vertices_m(i, 1) = -ours.vertices_m(i, 1);
  }
  EXPECT_EQ(ours.triangles.rows(), reference.triangles.rows());
  EXPECT_EQ(reference.triangles.rows(), 12932);
  const double hausdorff = HausdorffDistance(ours, reference);
  std::printf("vmtk aorta: %ld triangles (reference %ld), Hausdorff %.3g mm\n",
              static_cast<long>(ours.triangles.rows()), static_cast<long>(reference.triangles.rows()), 1e3 * hausdorff);
  EXPECT_LE(hausdorff, 1e-6);
  // Without the direction matrix the surface would sit hundreds of mm away.
  EXPECT_LT((ours.vertices_m.colwise().mean() - reference.vertices_m.colwise().mean()).norm(), 1e-6);
}

}  // namespace
}  // namespace coilsim::segmentation
