#pragma once
// The nearest wall point of a segment among candidate triangles (the wall
// grid's, physics/wall_grid.h): the exact segment-triangle distances
// (physics/geometry.h) in order of a lower bound, the side of the wall told
// by the feature's pseudo-normal, and the deepest point where the axis
// reaches the wall. DetectCollisions (physics/collision.h) and the
// penetration survey build on it.
#include <vector>

#include "physics/rotation.h"

namespace coilsim::physics {

class WallModel;

// The closest approach of a capsule (axis p-q, radius) to the wall among the
// candidate triangles. The side (inside the lumen or not) of the nearest wall
// point is told by the pseudo-normal of the feature it lies on (face, edge or
// vertex; WallModel::FeatureNormal), which is right at the wall's edges and
// vertices too, where the face normal of one of the triangles sharing the
// feature is not (Baerentzen and Aanaes 2005). When the axis reaches the
// wall (crosses it, or lies beyond it, which the wall's indentation allows)
// the gap is that of its deepest point, found by sampling the signed distance
// along the axis, not that of its nearest point (which would stay at -radius
// however deep the segment went).
struct WallProximity {
  bool found = false;
  double gap_m = 0.0;  // m, signed surface gap (> 0 inside the lumen, not touching)
  double xi = 0.0;     // 1, where along the segment
  int triangle = -1;   // the nearest triangle
  Vec3 normal = Vec3::UnitZ();  // 1, unit, towards the lumen at the segment's point
  // Where the axis reaches the wall, the samples along it that lay farther
  // than the reach from every candidate (not trusted, left out of the gap).
  int untrusted_samples = 0;
};
// The candidate triangles of a segment with a lower bound of each one's
// distance to it (WallGrid::LowerBound), possibly taken where the segment
// was before: `slack_m` is how far its ends have moved since (every point of
// it moved no farther, so bound - slack still bounds the distance). In
// ascending order of bound (WallQuery::CandidateTriangles' order), so that
// a search stops at the first bound beyond its nearest distance.
struct WallCandidates {
  const int* triangle = nullptr;
  const double* bound_m = nullptr;  // m, per candidate
  int count = 0;
  double slack_m = 0.0;             // m
  // A triangle measured first (the segment's nearest when last measured, -1:
  // none): its distance, usually within micrometres of the nearest, lets the
  // search skip the candidates that cannot come nearer from the start.
  int seed = -1;
};
// A list as WallQuery::CandidateTriangles gives it: bounds taken here, no slack.
inline WallCandidates FreshCandidates(const std::vector<int>& triangles, const std::vector<double>& bounds_m) {
  WallCandidates c;
  c.triangle = triangles.data();
  c.bound_m = bounds_m.data();
  c.count = static_cast<int>(triangles.size());
  return c;
}
// `reach_m`: the candidates are all the triangles within this distance of
// the segment (samples of the axis farther than it from every candidate are
// not trusted). The candidates are measured in their order (of bound) until
// a bound reaches the nearest distance so far: exact up to the choice among
// tied triangles (those sharing the nearest edge or vertex).
WallProximity NearestWall(const WallModel& wall, const WallCandidates& candidates, const Vec3& p, const Vec3& q,
                          double radius_m, double reach_m);
// The same over a plain list in any order (the bounds computed and sorted
// here; allocates: for checks and tests).
WallProximity NearestWall(const WallModel& wall, const std::vector<int>& candidates, const Vec3& p, const Vec3& q,
                          double radius_m, double reach_m);

}  // namespace coilsim::physics
