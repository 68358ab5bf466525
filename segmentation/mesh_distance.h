#pragma once
// Distances between surfaces (pure Eigen): point-to-triangle-mesh distances
// through a uniform grid of triangle bounding boxes, and the vertex-sampled
// one-sided and symmetric (Hausdorff) distances used by the tests and the
// benchmark.
#include <vector>

#include "segmentation/mesh.h"

namespace coilsim::segmentation {

// Exact distance (m) from every row of `points` to the nearest point of `mesh`'s triangles.
std::vector<double> DistancesToMesh(const MatX3d& points, const TriMesh& mesh);

struct SurfaceDistance {
  double mean_m = 0.0;  // m, mean over the vertices of A of the distance to B
  double max_m = 0.0;   // m, max of the same
};
// From the vertices of `a` to the surface of `b`.
SurfaceDistance OneSidedDistance(const TriMesh& a, const TriMesh& b);
// max of both one-sided maxima: the Hausdorff distance sampled at the vertices.
double HausdorffDistance(const TriMesh& a, const TriMesh& b);

}  // namespace coilsim::segmentation
