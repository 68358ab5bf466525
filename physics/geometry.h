#pragma once
// Exact closest points between segments, points and triangles (the narrow
// phase of collision detection). After Ericson, "Real-Time Collision
// Detection" (2005), sections 5.1.5 and 5.1.9, written for this project.
#include <cstdint>

#include "physics/rotation.h"

namespace coilsim::physics {

struct SegmentSegmentClosest {
  double s = 0.0;  // 1, parameter on the first segment [0, 1]
  double t = 0.0;  // 1, parameter on the second segment [0, 1]
  Vec3 p1;         // m, closest point on the first segment
  Vec3 p2;         // m, closest point on the second segment
  double distance = 0.0;  // m
};

// Squared distance (m^2) from point x to the segment (p, q).
double SquaredDistanceToSegment(const Vec3& x, const Vec3& p, const Vec3& q);

SegmentSegmentClosest ClosestSegmentSegment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2);

// The feature of triangle (a, b, c) a closest point lies on: the face's
// interior, edge i (from vertex i to vertex i + 1 mod 3: ab, bc, ca) or
// vertex i (a, b, c).
enum class TriangleFeature : uint8_t { kFace, kEdge0, kEdge1, kEdge2, kVertex0, kVertex1, kVertex2 };
inline TriangleFeature EdgeFeature(int i) { return static_cast<TriangleFeature>(1 + i); }
inline TriangleFeature VertexFeature(int i) { return static_cast<TriangleFeature>(4 + i); }

// Closest point of triangle (a, b, c) to p; `feature` (optional) says where it lies.
Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                            TriangleFeature* feature = nullptr);

struct SegmentTriangleClosest {
  double s = 0.0;         // 1, parameter on the segment
  Vec3 on_segment = Vec3::Zero();   // m
  Vec3 on_triangle = Vec3::Zero();  // m
  double distance = 0.0;  // m (0 when the segment crosses the triangle)
  TriangleFeature feature = TriangleFeature::kFace;  // where on_triangle lies
};
SegmentTriangleClosest ClosestSegmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                              const Vec3& c);

}  // namespace coilsim::physics
