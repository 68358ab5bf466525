// The wall's closest approach (physics/collision.h, NearestWall) at a sharp
// edge of the wall and beyond the wall, against closed-form answers.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "physics/collision.h"
#include "physics/wall.h"

namespace coilsim::physics {
namespace {

constexpr double kRadius = 0.127e-3;  // m, half the wire diameter
constexpr double kReach = 1e-3;       // m, every triangle of the small meshes is within it

// Keeps the triangle's vertex order when its normal points along `out`
// (out of the lumen), reverses it otherwise.
Eigen::Vector3i Oriented(const WallMesh& mesh, int a, int b, int c, const Vec3& out) {
  const Vec3 n = (mesh.vertices_m[b] - mesh.vertices_m[a]).cross(mesh.vertices_m[c] - mesh.vertices_m[a]);
  return n.dot(out) > 0.0 ? Eigen::Vector3i(a, b, c) : Eigen::Vector3i(a, c, b);
}

// A ridge of the wall along y (a rim, like the neck's where the sac meets the
// vessel): the wall material lies below the two faces z = -|x| tan(alpha),
// the lumen above, so the lumen wraps around the edge x = z = 0. With alpha =
// 60 degrees the material's wedge is 60 degrees wide. The triangles of the
// second face (x < 0) come first, so that a nearest-triangle rule picks one of
// them for a point nearest to the edge.
struct Ridge {
  std::shared_ptr<const WallModel> wall;
  std::vector<int> all;
};

Ridge MakeRidge(double alpha, double half_width_m) {
  const double w = half_width_m, drop = w * std::tan(alpha);
  WallMesh mesh;
  mesh.vertices_m = {Vec3(0, -w, 0),  Vec3(0, w, 0),  Vec3(w, -w, -drop), Vec3(w, w, -drop),
                     Vec3(-w, -w, -drop), Vec3(-w, w, -drop)};
  const Vec3 out_a(-std::sin(alpha), 0, -std::cos(alpha));  // face x > 0, out of the lumen
  const Vec3 out_b(std::sin(alpha), 0, -std::cos(alpha));   // face x < 0
  mesh.triangles = {Oriented(mesh, 0, 1, 5, out_b), Oriented(mesh, 0, 5, 4, out_b), Oriented(mesh, 0, 2, 3, out_a),
                    Oriented(mesh, 0, 3, 1, out_a)};
  std::string error;
  Ridge r;
  r.wall = WallModel::Build(mesh, WallCompliance{}, &error);
  EXPECT_TRUE(r.wall != nullptr) << error;
  r.all = {0, 1, 2, 3};
  return r;
}

TEST(wall_contact, EdgePseudoNormalIsTheMeanOfItsFaces) {
  const double alpha = M_PI / 3.0;
  const Ridge r = MakeRidge(alpha, 2e-3);
  // Triangle 0 holds the ridge edge (vertices 0 and 1) and vertex 0.
  const Eigen::Vector3i& t = r.wall->mesh().triangles[0];
  int edge = -1, vertex = -1;
  for (int i = 0; i < 3; ++i) {
    if (t[i] + t[(i + 1) % 3] == 1) edge = i;
    if (t[i] == 0) vertex = i;
  }
  ASSERT_GE(edge, 0);
  EXPECT_TRUE(r.wall->FeatureNormal(0, EdgeFeature(edge)).isApprox(Vec3(0, 0, -1), 1e-12));
  // Vertex 0, on the ridge: each face meets it with a total angle of pi / 2
  // (its two triangles' angles there), so the faces weigh the same.
  EXPECT_TRUE(r.wall->FeatureNormal(0, VertexFeature(vertex)).isApprox(Vec3(0, 0, -1), 1e-12));
  // Inside a face: the face normal.
  EXPECT_TRUE(r.wall->FeatureNormal(0, TriangleFeature::kFace)
                  .isApprox(Vec3(std::sin(alpha), 0, -std::cos(alpha)), 1e-12));
}

TEST(wall_contact, CapsuleAlongASharpEdge) {
  const double alpha = M_PI / 3.0;
  const Ridge r = MakeRidge(alpha, 2e-3);
  // A segment parallel to the edge, at distance D from it, in the direction
  // 50 degrees from +z towards +x: inside the lumen, its nearest wall point is
  // on the edge (the edge's region spans 60 degrees either side of +z). The
  // face normal of the x < 0 face says "outside" there:
  //   (sin 50, 0, cos 50) . (sin 60, 0, -cos 60) = -cos 110 > 0;
  // the edge's pseudo-normal (0, 0, -1) says inside.
  const double theta = 50.0 * M_PI / 180.0, distance = 0.2e-3;
  const Vec3 u(std::sin(theta), 0, std::cos(theta));
  const Vec3 p = distance * u + Vec3(0, -0.25e-3, 0), q = distance * u + Vec3(0, 0.25e-3, 0);
  const WallProximity near = NearestWall(*r.wall, r.all, p, q, kRadius, kReach);
  ASSERT_TRUE(near.found);
  EXPECT_NEAR(near.gap_m, distance - kRadius, 1e-15);
  EXPECT_TRUE(near.normal.isApprox(u, 1e-12));
  // Touching the edge: the same with D = radius - 3 um.
  const double touching = kRadius - 3e-6;
  const WallProximity overlap =
      NearestWall(*r.wall, r.all, touching * u + Vec3(0, -0.25e-3, 0), touching * u + Vec3(0, 0.25e-3, 0), kRadius, kReach);
  EXPECT_NEAR(overlap.gap_m, -3e-6, 1e-15);
  EXPECT_TRUE(overlap.normal.isApprox(u, 1e-12));
}

TEST(wall_contact, SegmentBeyondTheWallTakesItsDeepestPoint) {
  // The x > 0 face of a flat "ridge" (alpha = 0: the plane z = 0, lumen above).
  const Ridge r = MakeRidge(0.0, 2e-3);
  // From 40 um above the wall to 100 um below it (the wall's indentation lets
  // the axis cross the undeformed wall): the gap is -100 um - radius at the
  // far end, not the crossing's -radius.
  const Vec3 p(0.5e-3, 0, 40e-6), q(1.0e-3, 0, -100e-6);
  const WallProximity near = NearestWall(*r.wall, r.all, p, q, kRadius, kReach);
  ASSERT_TRUE(near.found);
  EXPECT_NEAR(near.gap_m, -100e-6 - kRadius, 1e-15);
  EXPECT_NEAR(near.xi, 1.0, 1e-15);
  EXPECT_TRUE(near.normal.isApprox(Vec3(0, 0, 1), 1e-12));
  // Wholly beyond the wall, parallel to it at 30 um: -30 um - radius.
  const WallProximity beyond = NearestWall(*r.wall, r.all, Vec3(0.5e-3, 0, -30e-6), Vec3(1.0e-3, 0.1e-3, -30e-6), kRadius, kReach);
  EXPECT_NEAR(beyond.gap_m, -30e-6 - kRadius, 1e-15);
  EXPECT_TRUE(beyond.normal.isApprox(Vec3(0, 0, 1), 1e-12));
}

TEST(wall_contact, WindingNumberOfAClosedTetrahedron) {
  WallMesh mesh;
  mesh.vertices_m = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  const Vec3 centre(0.25, 0.25, 0.25);
  for (const auto& t : {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 1, 3), Eigen::Vector3i(0, 2, 3),
                        Eigen::Vector3i(1, 2, 3)}) {
    const Vec3 face = (mesh.vertices_m[t[0]] + mesh.vertices_m[t[1]] + mesh.vertices_m[t[2]]) / 3.0;
    mesh.triangles.push_back(Oriented(mesh, t[0], t[1], t[2], face - centre));
  }
  EXPECT_NEAR(WindingNumber(mesh, centre), 1.0, 1e-12);
  EXPECT_NEAR(WindingNumber(mesh, Vec3(2, 2, 2)), 0.0, 1e-12);
}

}  // namespace
}  // namespace coilsim::physics
