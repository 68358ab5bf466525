// Closest points against answers worked out by hand.
#include "physics/geometry.h"

#include <gtest/gtest.h>

namespace coilsim::physics {
namespace {

TEST(Geometry, SkewSegments) {
  // x axis from -1 to 1 at z = 0, and y axis from -1 to 1 at z = 2: distance 2 at the origins.
  const SegmentSegmentClosest c =
      ClosestSegmentSegment(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 2), Vec3(0, 1, 2));
  EXPECT_NEAR(c.distance, 2.0, 1e-15);
  EXPECT_NEAR(c.s, 0.5, 1e-15);
  EXPECT_NEAR(c.t, 0.5, 1e-15);
}

TEST(Geometry, ParallelAndEndpointSegments) {
  const SegmentSegmentClosest parallel =
      ClosestSegmentSegment(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 3, 0), Vec3(2, 3, 0));
  EXPECT_NEAR(parallel.distance, 3.0, 1e-15);
  // Beyond the end: the closest pair is endpoint to endpoint, distance sqrt(1 + 1).
  const SegmentSegmentClosest end =
      ClosestSegmentSegment(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0), Vec3(3, 1, 0));
  EXPECT_NEAR(end.distance, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(end.s, 1.0, 1e-15);
  EXPECT_NEAR(end.t, 0.0, 1e-15);
}

TEST(Geometry, PointTriangleRegions) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(ClosestPointOnTriangle(Vec3(0.2, 0.2, 5), a, b, c).isApprox(Vec3(0.2, 0.2, 0)));  // face
  EXPECT_TRUE(ClosestPointOnTriangle(Vec3(-1, -1, 0), a, b, c).isApprox(a));                    // vertex
  EXPECT_TRUE(ClosestPointOnTriangle(Vec3(0.5, -2, 1), a, b, c).isApprox(Vec3(0.5, 0, 0)));     // edge
  EXPECT_TRUE(ClosestPointOnTriangle(Vec3(1, 1, 0), a, b, c).isApprox(Vec3(0.5, 0.5, 0)));      // hypotenuse
}

TEST(Geometry, SegmentTriangle) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  // Parallel above the face at height 0.3.
  SegmentTriangleClosest r = ClosestSegmentTriangle(Vec3(0.1, 0.1, 0.3), Vec3(0.3, 0.2, 0.3), a, b, c);
  EXPECT_NEAR(r.distance, 0.3, 1e-15);
  // Crossing the face.
  r = ClosestSegmentTriangle(Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), a, b, c);
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_NEAR(r.s, 0.5, 1e-15);
  // Passing beside an edge: from (0.5, -1, 0.5) to (0.5, -1, -0.5): distance 1 to edge ab.
  r = ClosestSegmentTriangle(Vec3(0.5, -1, 0.5), Vec3(0.5, -1, -0.5), a, b, c);
  EXPECT_NEAR(r.distance, 1.0, 1e-15);
}

}  // namespace
}  // namespace coilsim::physics
