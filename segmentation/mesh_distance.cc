#include "segmentation/mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace coilsim::segmentation {
namespace {

using Eigen::Vector3d;

// Closest point of triangle (a, b, c) to p by its Voronoi regions (vertex,
// edge, face), following the derivation in Ericson, Real-Time Collision
// Detection, section 5.1.5.
Vector3d ClosestOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct Grid {
  Vector3d lo;
  double cell = 1.0;
  Eigen::Vector3i n;
  std::unordered_map<long long, std::vector<int>> cells;
  long long Key(const Eigen::Vector3i& c) const { return (static_cast<long long>(c[2]) * n[1] + c[1]) * n[0] + c[0]; }
  Eigen::Vector3i CellOf(const Vector3d& p) const {
    return ((p - lo) / cell).array().floor().cast<int>().max(0).min(n.array() - 1);
  }
};

}  // namespace

std::vector<double> DistancesToMesh(const MatX3d& points, const TriMesh& mesh) {
  std::vector<double> out(points.rows(), std::numeric_limits<double>::infinity());
  const Eigen::Index nf = mesh.triangles.rows();
  if (nf == 0) return out;
  Grid grid;
  grid.lo = mesh.vertices_m.colwise().minCoeff().transpose();
  const Vector3d hi = mesh.vertices_m.colwise().maxCoeff().transpose();
  double edge_sum = 0.0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    edge_sum += (mesh.vertices_m.row(mesh.triangles(f, 1)) - mesh.vertices_m.row(mesh.triangles(f, 0))).norm();
  }
  const Vector3d extent = (hi - grid.lo).cwiseMax(1e-12);
  // About two mean edges per cell, at most ~2e6 cells.
  grid.cell = std::max(2.0 * edge_sum / nf, std::cbrt(extent.prod() / 2e6));
  grid.n = (extent / grid.cell).array().floor().cast<int>() + 1;
  for (Eigen::Index f = 0; f < nf; ++f) {
    Vector3d a = mesh.vertices_m.row(mesh.triangles(f, 0)).transpose(), b = a;
    for (int c = 1; c < 3; ++c) {
      a = a.cwiseMin(mesh.vertices_m.row(mesh.triangles(f, c)).transpose());
      b = b.cwiseMax(mesh.vertices_m.row(mesh.triangles(f, c)).transpose());
    }
    const Eigen::Vector3i c0 = grid.CellOf(a), c1 = grid.CellOf(b);
    for (int z = c0[2]; z <= c1[2]; ++z)
      for (int y = c0[1]; y <= c1[1]; ++y)
        for (int x = c0[0]; x <= c1[0]; ++x) grid.cells[grid.Key({x, y, z})].push_back(static_cast<int>(f));
  }
  const int max_ring = grid.n.maxCoeff();
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vector3d p = points.row(i).transpose();
    const Eigen::Vector3i c = grid.CellOf(p);
    // A triangle not met yet lies in cells more than `ring` cells from p's
    // (clamped) cell, hence at least ring * cell from p: stop once the best is below that.
    double best = std::numeric_limits<double>::infinity();
    for (int ring = 0; ring <= max_ring; ++ring) {
      for (int z = c[2] - ring; z <= c[2] + ring; ++z) {
        for (int y = c[1] - ring; y <= c[1] + ring; ++y) {
          for (int x = c[0] - ring; x <= c[0] + ring; ++x) {
            if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != ring) continue;
            if (x < 0 || y < 0 || z < 0 || x >= grid.n[0] || y >= grid.n[1] || z >= grid.n[2]) continue;
            const auto found = grid.cells.find(grid.Key({x, y, z}));
            if (found == grid.cells.end()) continue;
            for (int f : found->second) {
              const Vector3d q = ClosestOnTriangle(p, mesh.vertices_m.row(mesh.triangles(f, 0)).transpose(),
                                                   mesh.vertices_m.row(mesh.triangles(f, 1)).transpose(),
                                                   mesh.vertices_m.row(mesh.triangles(f, 2)).transpose());
              best = std::min(best, (p - q).norm());
            }
          }
        }
      }
      if (best <= ring * grid.cell) break;
    }
    out[i] = best;
  }
  return out;
}

SurfaceDistance OneSidedDistance(const TriMesh& a, const TriMesh& b) {
  SurfaceDistance d;
  const std::vector<double> dist = DistancesToMesh(a.vertices_m, b);
  for (double x : dist) {
    d.mean_m += x;
    d.max_m = std::max(d.max_m, x);
  }
  if (!dist.empty()) d.mean_m /= static_cast<double>(dist.size());
  return d;
}

double HausdorffDistance(const TriMesh& a, const TriMesh& b) {
  return std::max(OneSidedDistance(a, b).max_m, OneSidedDistance(b, a).max_m);
}

}  // namespace coilsim::segmentation
