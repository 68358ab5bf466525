#pragma once
// Broad phase of the wall queries: a uniform grid over the wall mesh's
// bounding box, each cell listing the triangles whose bounding boxes overlap
// it (compressed rows), built once per case. A query gathers the cells under
// a segment's box grown by the reach, and keeps the triangles whose bounding
// spheres come within the reach of the segment: every triangle within the
// reach is kept (a point of it lies in the grown box, so in a gathered cell
// its box overlaps), with a few farther ones that the exact test
// (physics/geometry.h) then discards. It replaces FCL's mesh collide, whose
// per-triangle narrow phase (GJK) cost about 100 us per segment
// (../shared/notes/fcl.md; docs/BENCHMARKS.md).
#include <cstdint>
#include <vector>

#include "physics/geometry.h"
#include "physics/rotation.h"

namespace coilsim::physics {

struct WallMesh;

class WallGrid {
 public:
  // At most this many cells: the cell grows for large meshes.
  static constexpr int64_t kMaxCells = int64_t{1} << 22;

  // `face_normals`: the unit normal of each triangle (WallModel's, which
  // rejects degenerate triangles), the triangles' planes for LowerBound.
  void Build(const WallMesh& mesh, const std::vector<Vec3>& face_normals);
  double cell_m() const { return cell_m_; }
  int64_t cell_count() const { return static_cast<int64_t>(cell_start_.size()) - 1; }

  // Triangles within `reach_m` of the segment (p, q) (and a few beyond),
  // appended to `out`, at most `max_count`; `stamp` is the caller's scratch
  // (sized to the triangle count on first use, then reused without allocation).
  // `bounds_m` (optional) receives each one's LowerBound, in the same order.
  void Query(const Vec3& p, const Vec3& q, double reach_m, int max_count, std::vector<uint32_t>* stamp,
             uint32_t* stamp_value, std::vector<int>* out, std::vector<double>* bounds_m = nullptr) const;

  // A lower bound (m) of the distance from the segment (p, q) to triangle f,
  // given the squared distance (m^2) from its sphere's centre to the segment:
  // the larger of the bounding sphere's (centre distance less radius) and the
  // plane's (the nearer end's distance to the triangle's plane when both ends
  // lie on one side of it, else 0). Near a smooth wall the plane's is within
  // a few micrometres of the distance, where the sphere's is a triangle's
  // size below it.
  double LowerBound(int f, const Vec3& p, const Vec3& q, double center_squared_distance_m2) const {
    return std::max(SphereBound(f, center_squared_distance_m2), PlaneBound(f, p, q));
  }
  // LowerBound's two parts (m), for a caller that can stop at the cheaper one.
  double SphereBound(int f, double center_squared_distance_m2) const {
    return std::sqrt(center_squared_distance_m2) - sphere_radius_m_[f];
  }
  double PlaneBound(int f, const Vec3& p, const Vec3& q) const {
    const double a = plane_normal_[f].dot(p) - plane_offset_m_[f];
    const double b = plane_normal_[f].dot(q) - plane_offset_m_[f];
    return a * b > 0.0 ? std::min(std::abs(a), std::abs(b)) : 0.0;
  }
  // The distance (m) from point x to triangle f's plane (a lower bound of its distance to the triangle).
  double PlaneDistance(int f, const Vec3& x) const { return std::abs(plane_normal_[f].dot(x) - plane_offset_m_[f]); }

  // Triangle f's bounding sphere (m): the centroid and the farthest vertex
  // from it. Its distance to a point or segment less the radius is a lower
  // bound of the triangle's (the exact tests skip what it rules out).
  const Vec3& sphere_center(int f) const { return sphere_center_m_[f]; }
  double sphere_radius(int f) const { return sphere_radius_m_[f]; }

 private:
  Vec3 origin_m_ = Vec3::Zero();  // m, corner of cell (0, 0, 0)
  double cell_m_ = 1.0;           // m, cell edge
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<int32_t> cell_start_;     // CSR: triangles of cell c are cell_triangles_[start[c] .. start[c + 1])
  std::vector<int32_t> cell_triangles_;
  std::vector<Vec3> sphere_center_m_;   // m, per triangle: centre of its bounding sphere (the centroid)
  std::vector<double> sphere_radius_m_; // m, farthest vertex from the centroid
  std::vector<Vec3> plane_normal_;      // 1, per triangle: unit normal of its plane
  std::vector<double> plane_offset_m_;  // m, normal . centroid (the plane's offset)
};

}  // namespace coilsim::physics
