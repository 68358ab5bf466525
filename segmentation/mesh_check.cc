#include "segmentation/mesh_check.h"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

namespace coilsim::segmentation {
namespace {

// One directed use of an undirected edge: key = (min, max), forward when the
// triangle traverses it from min to max.
struct HalfEdge {
  std::int64_t key;
  bool forward;
  bool operator<(const HalfEdge& other) const { return key < other.key; }
};

}  // namespace

MeshReport CheckMesh(const TriMesh& mesh) {
  MeshReport report;
  const MatX3d& v = mesh.vertices_m;
  const MatX3i& f = mesh.triangles;
  const int nv = static_cast<int>(v.rows());
  report.vertex_count = nv;
  report.triangle_count = static_cast<int>(f.rows());
  if (nv > 0) {
    report.bbox_min_m = v.colwise().minCoeff().transpose();
    report.bbox_max_m = v.colwise().maxCoeff().transpose();
  }

  std::vector<char> referenced(nv, 0);
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * static_cast<size_t>(f.rows()));
  int valid_triangles = 0;
  for (Eigen::Index t = 0; t < f.rows(); ++t) {
    const int a = f(t, 0), b = f(t, 1), c = f(t, 2);
    if (a < 0 || b < 0 || c < 0 || a >= nv || b >= nv || c >= nv) {
      ++report.invalid_index_count;
      continue;
    }
    ++valid_triangles;
    referenced[a] = referenced[b] = referenced[c] = 1;
    const Eigen::Vector3d p0 = v.row(a).transpose(), p1 = v.row(b).transpose(), p2 = v.row(c).transpose();
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    const double area2 = n.norm();
    if (a == b || b == c || c == a || area2 == 0.0) ++report.degenerate_triangle_count;
    report.area_m2 += 0.5 * area2;
    report.signed_volume_m3 += p0.dot(p1.cross(p2)) / 6.0;
    const int corners[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const int i = corners[k], j = corners[(k + 1) % 3];
      if (i == j) continue;  // a collapsed edge is no edge
      const std::int64_t lo = std::min(i, j), hi = std::max(i, j);
      half_edges.push_back({lo * static_cast<std::int64_t>(nv) + hi, i < j});
    }
  }
  for (char r : referenced) report.unreferenced_vertex_count += r ? 0 : 1;

  std::sort(half_edges.begin(), half_edges.end());
  for (size_t begin = 0; begin < half_edges.size();) {
    size_t end = begin + 1;
    while (end < half_edges.size() && half_edges[end].key == half_edges[begin].key) ++end;
    const size_t uses = end - begin;
    ++report.edge_count;
    if (uses == 1) ++report.boundary_edge_count;
    if (uses > 2) ++report.non_manifold_edge_count;
    if (uses == 2 && half_edges[begin].forward == half_edges[begin + 1].forward) {
      ++report.inconsistent_edge_count;
    }
    begin = end;
  }

  report.euler_characteristic =
      (nv - report.unreferenced_vertex_count) - report.edge_count + valid_triangles;
  report.edge_manifold = report.non_manifold_edge_count == 0;
  report.closed = report.edge_manifold && report.boundary_edge_count == 0 && valid_triangles > 0;
  report.consistently_oriented = report.inconsistent_edge_count == 0;
  return report;
}

void FlipOrientation(TriMesh* mesh) { mesh->triangles.col(1).swap(mesh->triangles.col(2)); }

}  // namespace coilsim::segmentation
