#include "physics/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coilsim::physics {

SegmentSegmentClosest ClosestSegmentSegment(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1;
  const Vec3 d2 = q2 - p2;
  const Vec3 r = p1 - p2;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  double s = 0.0, t = 0.0;
  const double tiny = 1e-30;
  if (a <= tiny && e <= tiny) {
    s = t = 0.0;
  } else if (a <= tiny) {
    s = 0.0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= tiny) {
      t = 0.0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  SegmentSegmentClosest out;
  out.s = s;
  out.t = t;
  out.p1 = p1 + s * d1;
  out.p2 = p2 + t * d2;
  out.distance = (out.p1 - out.p2).norm();
  return out;
}

Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, TriangleFeature* feature) {
  TriangleFeature unused;
  TriangleFeature& f = feature != nullptr ? *feature : unused;
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    f = TriangleFeature::kVertex0;
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    f = TriangleFeature::kVertex1;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    f = TriangleFeature::kEdge0;
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    f = TriangleFeature::kVertex2;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    f = TriangleFeature::kEdge2;
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    f = TriangleFeature::kEdge1;
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  f = TriangleFeature::kFace;
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double SquaredDistanceToSegment(const Vec3& x, const Vec3& p, const Vec3& q) {
  const Vec3 axis = q - p;
  const double length2 = axis.squaredNorm();
  const double s = length2 > 0.0 ? std::clamp((x - p).dot(axis) / length2, 0.0, 1.0) : 0.0;
  return (x - (p + s * axis)).squaredNorm();
}

SegmentTriangleClosest ClosestSegmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                              const Vec3& c) {
  SegmentTriangleClosest best;
  best.distance = std::numeric_limits<double>::infinity();
  auto consider = [&](double s, const Vec3& on_seg, const Vec3& on_tri, TriangleFeature feature) {
    const double dist = (on_seg - on_tri).norm();
    if (dist < best.distance) {
      best.distance = dist;
      best.s = s;
      best.on_segment = on_seg;
      best.on_triangle = on_tri;
      best.feature = feature;
    }
  };
  // Does the segment cross the triangle's interior?
  const Vec3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if ((dp > 0.0) != (dq > 0.0) && dp != dq) {
    const double s = dp / (dp - dq);
    const Vec3 x = p + s * (q - p);
    TriangleFeature where;
    const Vec3 onto = ClosestPointOnTriangle(x, a, b, c, &where);
    if ((onto - x).squaredNorm() <= 1e-24 * std::max(1.0, n.norm())) {
      consider(s, x, x, where);
      best.distance = 0.0;
      return best;
    }
  }
  TriangleFeature where;
  Vec3 onto = ClosestPointOnTriangle(p, a, b, c, &where);
  consider(0.0, p, onto, where);
  onto = ClosestPointOnTriangle(q, a, b, c, &where);
  consider(1.0, q, onto, where);
  const Vec3* edges[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
  for (int e = 0; e < 3; ++e) {
    const SegmentSegmentClosest ss = ClosestSegmentSegment(p, q, *edges[e][0], *edges[e][1]);
    const TriangleFeature on_edge = ss.t <= 0.0 ? VertexFeature(e) : ss.t >= 1.0 ? VertexFeature((e + 1) % 3) : EdgeFeature(e);
    consider(ss.s, ss.p1, ss.p2, on_edge);
  }
  return best;
}

}  // namespace coilsim::physics
