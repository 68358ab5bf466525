#pragma once
// The vessel wall as the simulation sees it: an immutable triangle mesh
// (vertices in m, triangles counter-clockwise seen from outside the lumen, so
// face normals point out of the lumen) with an FCL bounding-volume hierarchy
// (a uniform grid of triangles, physics/wall_grid.h) built once per case, and
// the wall's compliance parameters (paper eq. 5). Queries return candidate
// triangles near a segment; the exact distance is computed by
// physics/geometry.h.
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "physics/geometry.h"
#include "physics/rotation.h"
#include "physics/wall_grid.h"

namespace coilsim::physics {

struct WallMesh {
  std::vector<Vec3> vertices_m;            // m, in W
  std::vector<Eigen::Vector3i> triangles;  // vertex indices, CCW seen from outside the lumen
};

// Compliant wall (paper eq. 5): W_wall(a, b) = g(d_ab) / e H_a^T H_b with
// g(d) = exp(-d^2 / (2 sigma^2)) / (pi sigma): a load spread over a patch of
// radius sigma on an elastic half-space of modulus e (Boussinesq) has a
// compliance of about 1 / (pi e sigma). d is the straight distance between the
// contact points, which approximates the distance along the smooth wall for
// d << the wall's radius of curvature (where g matters).
struct WallCompliance {
  double elasticity_pa = 1e7;  // Pa, e
  double falloff_m = 0.5e-3;   // m, sigma
};

class WallModel {
 public:
  // Validates the mesh (indices in range, finite vertices, no degenerate
  // triangle) and builds the grid; false with a message when it is unusable.
  static std::shared_ptr<const WallModel> Build(const WallMesh& mesh, const WallCompliance& compliance,
                                                std::string* error);
  ~WallModel();
  WallModel(const WallModel&) = delete;
  WallModel& operator=(const WallModel&) = delete;

  const WallMesh& mesh() const { return mesh_; }
  const std::vector<Vec3>& face_normals() const { return normals_; }
  // The outward (out of the lumen) angle-weighted pseudo-normal of a feature
  // of triangle `triangle` (Baerentzen and Aanaes, IEEE TVCG 11(3), 2005): the
  // face normal for the interior, the mean of the two faces' normals for an
  // edge, the incident faces' normals weighted by their angles at a vertex.
  // For a point p whose nearest point on the mesh is x on that feature,
  // (p - x) . pseudo-normal > 0 exactly when p is outside, which a face
  // normal does not tell at edges and vertices of a non-convex mesh.
  const Vec3& FeatureNormal(int triangle, TriangleFeature feature) const;
  const WallCompliance& compliance() const { return compliance_; }
  const WallGrid& grid() const { return grid_; }

 private:
  WallModel() = default;
  WallMesh mesh_;
  std::vector<Vec3> normals_;
  std::vector<Vec3> edge_normals_;                 // per undirected edge
  std::vector<Vec3> vertex_normals_;               // per vertex
  std::vector<Eigen::Vector3i> triangle_edges_;    // edge i of triangle f: (t[i], t[(i + 1) % 3])
  WallCompliance compliance_;
  WallGrid grid_;
};

// Generalised winding number of the closed mesh about p (1 inside the lumen,
// 0 outside, in between only near the surface): the sum of the triangles'
// signed solid angles / 4 pi (Van Oosterom and Strackee 1983). O(triangles);
// for checks, not for the step.
double WindingNumber(const WallMesh& mesh, const Vec3& p);

// Reusable query state (the grid's marks), so that the per-step queries do
// not allocate once warmed up.
class WallQuery {
 public:
  WallQuery();
  ~WallQuery();
  WallQuery(WallQuery&&) noexcept;
  WallQuery& operator=(WallQuery&&) noexcept;

  // Indices of the triangles of `wall` that come within `radius_m` of the
  // segment (p, q), appended to `out`, at most `max_count`; `bounds_m`
  // (optional): a lower bound of each one's distance to the segment
  // (WallGrid::LowerBound), in the same order; with bounds, the appended
  // candidates are in ascending order of bound (ties by index).
  void CandidateTriangles(const WallModel& wall, const Vec3& p, const Vec3& q, double radius_m, int max_count,
                          std::vector<int>* out, std::vector<double>* bounds_m = nullptr);
  // Room for lists of up to `count` candidates (the sort's scratch), so that
  // queries within it do not allocate.
  void Reserve(size_t count);
  // Puts `count` candidates (triangles[i], bounds_m[i]) in ascending order of
  // bound, ties by index (the order CandidateTriangles gives); `scratch` is
  // reused (it allocates only to grow).
  static void SortByBound(int* triangles, double* bounds_m, size_t count, std::vector<std::pair<double, int>>* scratch);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coilsim::physics
