#include "segmentation/mesh_check.h"

#include <cmath>

#include <gtest/gtest.h>

namespace coilsim::segmentation {
namespace {

// The unit corner tetrahedron (0, e_x, e_y, e_z), faces ordered outward.
TriMesh Tetrahedron() {
  TriMesh mesh;
  mesh.vertices_m.resize(4, 3);
  mesh.vertices_m << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  mesh.triangles.resize(4, 3);
  mesh.triangles << 0, 2, 1,  // z = 0, normal -z
      0, 1, 3,                // y = 0, normal -y
      0, 3, 2,                // x = 0, normal -x
      1, 2, 3;                // slanted face, normal (1, 1, 1)
  return mesh;
}

TEST(MeshCheck, ClosedOutwardTetrahedron) {
  const MeshReport r = CheckMesh(Tetrahedron());
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.edge_manifold);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_TRUE(r.IsClosedOutwardWall());
  EXPECT_EQ(r.edge_count, 6);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_NEAR(r.signed_volume_m3, 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(r.area_m2, 1.5 + std::sqrt(3.0) / 2.0, 1e-15);
  EXPECT_EQ(r.bbox_min_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.bbox_max_m, Eigen::Vector3d::Ones());
}

TEST(MeshCheck, VolumeDoesNotDependOnTheOriginForClosedMeshes) {
  TriMesh mesh = Tetrahedron();
  mesh.vertices_m.rowwise() += Eigen::RowVector3d(5.0, -7.0, 3.0);
  EXPECT_NEAR(CheckMesh(mesh).signed_volume_m3, 1.0 / 6.0, 1e-13);
}

TEST(MeshCheck, FlippedMeshHasNegativeVolume) {
  TriMesh mesh = Tetrahedron();
  FlipOrientation(&mesh);
  const MeshReport r = CheckMesh(mesh);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_NEAR(r.signed_volume_m3, -1.0 / 6.0, 1e-15);
  EXPECT_FALSE(r.IsClosedOutwardWall());
}

TEST(MeshCheck, OneFlippedFaceIsInconsistent) {
  TriMesh mesh = Tetrahedron();
  mesh.triangles.row(3) << 1, 3, 2;
  const MeshReport r = CheckMesh(mesh);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_EQ(r.inconsistent_edge_count, 3);
}

TEST(MeshCheck, MissingFaceLeavesBoundary) {
  TriMesh mesh = Tetrahedron();
  mesh.triangles.conservativeResize(3, 3);
  const MeshReport r = CheckMesh(mesh);
  EXPECT_FALSE(r.closed);
  EXPECT_TRUE(r.edge_manifold);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_EQ(r.boundary_edge_count, 3);
}

TEST(MeshCheck, FinOnAnEdgeIsNonManifold) {
  TriMesh mesh = Tetrahedron();
  mesh.vertices_m.conservativeResize(5, 3);
  mesh.vertices_m.row(4) << 1, 1, -1;
  mesh.triangles.conservativeResize(5, 3);
  mesh.triangles.row(4) << 1, 2, 4;  // a third triangle on edge (1, 2)
  const MeshReport r = CheckMesh(mesh);
  EXPECT_FALSE(r.edge_manifold);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.non_manifold_edge_count, 1);
}

TEST(MeshCheck, InvalidAndDegenerateTrianglesAreCounted) {
  TriMesh mesh = Tetrahedron();
  mesh.vertices_m.conservativeResize(5, 3);
  mesh.vertices_m.row(4) << 2, 2, 2;  // unreferenced
  mesh.triangles.conservativeResize(6, 3);
  mesh.triangles.row(4) << 0, 1, 7;  // out of range
  mesh.triangles.row(5) << 0, 0, 1;  // repeated index
  const MeshReport r = CheckMesh(mesh);
  EXPECT_EQ(r.invalid_index_count, 1);
  EXPECT_EQ(r.degenerate_triangle_count, 1);
  EXPECT_EQ(r.unreferenced_vertex_count, 1);
  EXPECT_FALSE(r.IsClosedOutwardWall());
}

TEST(MeshCheck, EmptyMesh) {
  const MeshReport r = CheckMesh(TriMesh());
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.triangle_count, 0);
  EXPECT_EQ(r.signed_volume_m3, 0.0);
}

}  // namespace
}  // namespace coilsim::segmentation
