#include "physics/wall_proximity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "physics/geometry.h"
#include "physics/wall.h"

namespace coilsim::physics {

namespace {

// Signed distance (m, > 0 inside the lumen) of point x (on the candidates'
// segment) to the wall over the candidate triangles, with the outward
// direction from its nearest wall point. A triangle is measured only where
// its segment bound, its plane and its bounding sphere all come nearer than
// the nearest so far (each is a lower bound of its distance to x).
double SignedWallDistance(const WallModel& wall, const WallCandidates& candidates, const Vec3& x, Vec3* towards_lumen) {
  const auto& v = wall.mesh().vertices_m;
  const WallGrid& grid = wall.grid();
  double nearest = std::numeric_limits<double>::infinity();
  Vec3 on_wall = x;
  int triangle = -1;
  TriangleFeature feature = TriangleFeature::kFace;
  for (int i = 0; i < candidates.count; ++i) {
    if (candidates.bound_m[i] - candidates.slack_m >= nearest) break;  // in order of bound: no nearer one follows
    const int f = candidates.triangle[i];
    if (grid.PlaneDistance(f, x) >= nearest) continue;
    const double limit = nearest + grid.sphere_radius(f);
    if ((x - grid.sphere_center(f)).squaredNorm() >= limit * limit) continue;
    const Eigen::Vector3i& t = wall.mesh().triangles[f];
    TriangleFeature where;
    const Vec3 y = ClosestPointOnTriangle(x, v[t[0]], v[t[1]], v[t[2]], &where);
    const double dist = (x - y).norm();
    if (dist >= nearest) continue;
    nearest = dist;
    on_wall = y;
    triangle = f;
    feature = where;
  }
  if (triangle < 0) return nearest;
  const Vec3& pseudo_normal = wall.FeatureNormal(triangle, feature);
  const Vec3 offset = x - on_wall;
  const bool inside = offset.dot(pseudo_normal) <= 0.0;
  *towards_lumen = nearest > 1e-12 ? Vec3((inside ? 1.0 : -1.0) * offset / nearest) : Vec3(-pseudo_normal);
  return inside ? nearest : -nearest;
}

// When the segment reaches the wall (crosses it or lies beyond it, which the
// wall's indentation allows), its gap is that of its deepest point, not of
// its nearest one: the signed distance is sampled along the axis.
constexpr int kDepthSamples = 8;  // intervals along the segment (63 um for a 0.5 mm segment)

}  // namespace

WallProximity NearestWall(const WallModel& wall, const WallCandidates& candidates, const Vec3& p, const Vec3& q,
                          double radius, double reach) {
  WallProximity out;
  double nearest = std::numeric_limits<double>::infinity();
  SegmentTriangleClosest best;
  const auto& v = wall.mesh().vertices_m;
  const double* bound = candidates.bound_m;
  const double slack = candidates.slack_m;
  const WallGrid& grid = wall.grid();
  if (candidates.seed >= 0) {
    const Eigen::Vector3i& t = wall.mesh().triangles[candidates.seed];
    best = ClosestSegmentTriangle(p, q, v[t[0]], v[t[1]], v[t[2]]);
    nearest = best.distance;
    out.triangle = candidates.seed;
  }
  for (int i = 0; i < candidates.count; ++i) {
    if (bound[i] - slack >= nearest) break;  // in order of bound: no nearer one follows
    const int f = candidates.triangle[i];
    if (f == candidates.seed) continue;
    // A bound taken elsewhere is looser by the slack: the one here first
    // (its plane part, then its sphere part: the larger of the two is what
    // LowerBound gives, so either one reaching the nearest distance decides).
    if ((i > 0 || candidates.seed >= 0) && slack > 0.0 &&
        (grid.PlaneBound(f, p, q) >= nearest ||
         grid.SphereBound(f, SquaredDistanceToSegment(grid.sphere_center(f), p, q)) >= nearest)) {
      continue;
    }
    const Eigen::Vector3i& t = wall.mesh().triangles[f];
    const SegmentTriangleClosest c = ClosestSegmentTriangle(p, q, v[t[0]], v[t[1]], v[t[2]]);
    if (c.distance >= nearest) continue;
    nearest = c.distance;
    best = c;
    out.triangle = f;
  }
  if (out.triangle < 0) return out;
  const Vec3& pseudo_normal = wall.FeatureNormal(out.triangle, best.feature);
  const Vec3 offset = best.on_segment - best.on_triangle;
  const bool inside = offset.dot(pseudo_normal) <= 0.0;
  out.found = true;
  out.gap_m = (inside ? best.distance : -best.distance) - radius;
  out.xi = best.s;
  // From the wall point to the axis when inside, back otherwise.
  out.normal = best.distance > 1e-12 ? Vec3((inside ? 1.0 : -1.0) * offset / best.distance) : Vec3(-pseudo_normal);
  if (inside && best.distance > 1e-12) return out;
  // The axis reaches the wall: the deepest sample decides.
  double deepest = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kDepthSamples; ++i) {
    const double xi = static_cast<double>(i) / kDepthSamples;
    Vec3 n = Vec3::Zero();
    const double phi = SignedWallDistance(wall, candidates, (1.0 - xi) * p + xi * q, &n);
    // Farther than the candidates reach, the nearest candidate need not be
    // the nearest wall point, nor its side right: not a trusted sample.
    if (std::abs(phi) > reach) {
      ++out.untrusted_samples;
      continue;
    }
    if (phi < deepest) {
      deepest = phi;
      out.xi = xi;
      out.normal = n;
    }
  }
  if (deepest < 0.0) out.gap_m = deepest - radius;
  return out;
}

WallProximity NearestWall(const WallModel& wall, const std::vector<int>& candidates, const Vec3& p, const Vec3& q,
                          double radius, double reach) {
  const WallGrid& grid = wall.grid();
  std::vector<int> triangles = candidates;
  std::vector<double> bounds(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    const int f = candidates[i];
    bounds[i] = grid.LowerBound(f, p, q, SquaredDistanceToSegment(grid.sphere_center(f), p, q));
  }
  std::vector<std::pair<double, int>> scratch;
  WallQuery::SortByBound(triangles.data(), bounds.data(), triangles.size(), &scratch);
  return NearestWall(wall, FreshCandidates(triangles, bounds), p, q, radius, reach);
}

}  // namespace coilsim::physics
