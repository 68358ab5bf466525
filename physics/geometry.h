#pragma once
// Exact closest points between segments, points and triangles (the narrow
// phase of collision detection). After Ericson, "Real-Time Collision
// Detection" (2005), sections 5.1.5 and 5.1.9, written for this project.
#include "physics/rotation.h"

namespace coilsim::physics {

struct SegmentSegmentClosest {
  double s = 0.0;  // 1, parameter on the first segment [0, 1]
  double t = 0.0;  // 1, parameter on the second segment [0, 1]
  Vec3 p1;         // m, closest point on the first segment
  Vec3 p2;         // m, closest point on the second segment
  double distance = 0.0;  // m
};
SegmentSegmentClosest ClosestSegmentSegment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2);

// Closest point of triangle (a, b, c) to p.
Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

struct SegmentTriangleClosest {
  double s = 0.0;         // 1, parameter on the segment
  Vec3 on_segment;        // m
  Vec3 on_triangle;       // m
  double distance = 0.0;  // m (0 when the segment crosses the triangle)
};
SegmentTriangleClosest ClosestSegmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                              const Vec3& c);

}  // namespace coilsim::physics
