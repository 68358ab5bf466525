#pragma once
// Topology and geometry checks of a wall mesh (pure Eigen, no VTK).
//
// Definitions (E = undirected edges, each used by k triangles):
//   closed                 every edge is used by exactly two triangles (k == 2)
//   edge_manifold          no edge is used by more than two triangles (k <= 2)
//   consistently_oriented  every edge with k == 2 is traversed once in each
//                          direction, i.e. neighbouring triangles agree on the normal
//   signed volume          V = 1/6 sum_f v0 . (v1 x v2)  (divergence theorem), exact
//                          for a closed mesh; positive when normals point outward
//                          (mesh.h convention), independent of the origin only if closed
//   area                   A = 1/2 sum_f |(v1 - v0) x (v2 - v0)|
//   euler_characteristic   chi = #V - #E + #F (2 for a closed sphere-like surface,
//                          counting only referenced vertices)
#include <Eigen/Core>

#include "segmentation/mesh.h"

namespace coilsim::segmentation {

struct MeshReport {
  int vertex_count = 0;                // #V
  int triangle_count = 0;              // #F
  int edge_count = 0;                  // #E, undirected
  int unreferenced_vertex_count = 0;   // vertices used by no triangle
  int invalid_index_count = 0;         // triangle indices outside [0, #V)
  int degenerate_triangle_count = 0;   // a repeated vertex index, or zero area
  int boundary_edge_count = 0;         // edges used by one triangle
  int non_manifold_edge_count = 0;     // edges used by three or more triangles
  int inconsistent_edge_count = 0;     // two-triangle edges traversed twice the same way
  int euler_characteristic = 0;        // 1, #V(referenced) - #E + #F

  bool closed = false;
  bool edge_manifold = false;
  bool consistently_oriented = false;

  double signed_volume_m3 = 0.0;  // m^3, positive for outward normals
  double area_m2 = 0.0;           // m^2
  Eigen::Vector3d bbox_min_m = Eigen::Vector3d::Zero();  // m, of all vertices (zero if none)
  Eigen::Vector3d bbox_max_m = Eigen::Vector3d::Zero();  // m

  // Closed, edge-manifold, consistently oriented, valid indices, outward.
  bool IsClosedOutwardWall() const {
    return closed && edge_manifold && consistently_oriented && invalid_index_count == 0 &&
           signed_volume_m3 > 0.0;
  }
};

// O(#F log #F). Triangles with invalid indices are counted and skipped.
MeshReport CheckMesh(const TriMesh& mesh);

// Reverses the order of every triangle (flips all normals).
void FlipOrientation(TriMesh* mesh);

}  // namespace coilsim::segmentation
