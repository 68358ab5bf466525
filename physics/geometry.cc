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

Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

SegmentTriangleClosest ClosestSegmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                              const Vec3& c) {
  SegmentTriangleClosest best;
  best.distance = std::numeric_limits<double>::infinity();
  auto consider = [&](double s, const Vec3& on_seg, const Vec3& on_tri) {
    const double dist = (on_seg - on_tri).norm();
    if (dist < best.distance) {
      best.distance = dist;
      best.s = s;
      best.on_segment = on_seg;
      best.on_triangle = on_tri;
    }
  };
  // Does the segment cross the triangle's interior?
  const Vec3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if ((dp > 0.0) != (dq > 0.0) && dp != dq) {
    const double s = dp / (dp - dq);
    const Vec3 x = p + s * (q - p);
    const Vec3 onto = ClosestPointOnTriangle(x, a, b, c);
    if ((onto - x).squaredNorm() <= 1e-24 * std::max(1.0, n.norm())) {
      consider(s, x, x);
      best.distance = 0.0;
      return best;
    }
  }
  consider(0.0, p, ClosestPointOnTriangle(p, a, b, c));
  consider(1.0, q, ClosestPointOnTriangle(q, a, b, c));
  const Vec3* edges[3][2] = {{&a, &b}, {&b, &c}, {&c, &a}};
  for (auto& edge : edges) {
    const SegmentSegmentClosest ss = ClosestSegmentSegment(p, q, *edge[0], *edge[1]);
    consider(ss.s, ss.p1, ss.p2);
  }
  return best;
}

}  // namespace coilsim::physics
