#include "physics/catheter.h"

#include <algorithm>

#include "physics/geometry.h"

namespace coilsim::physics {

Vec3 CatheterAxis(const CatheterPose& pose) { return pose.tip_orientation * Vec3::UnitZ(); }

Vec3 HeldPosition(const CatheterState& c, double arc_m) {
  return c.pose.tip_position_m + (c.deployed_length_m - arc_m) * CatheterAxis(c.pose);
}

Quat HeldFrame(const CatheterState& c) {
  // Roll about the tip's z, then turn half a revolution about x so that the
  // node tangent d3 points back into the tube (-z_T).
  const Quat roll(Eigen::AngleAxisd(c.roll_rad, Vec3::UnitZ()));
  const Quat flip(Eigen::AngleAxisd(M_PI, Vec3::UnitX()));
  return (c.pose.tip_orientation * roll * flip).normalized();
}

ShaftProximity CatheterShaftGap(const CatheterShaft& shaft, const CatheterPose& catheter, const Vec3& p,
                                const Vec3& q, double radius_m, double reach_m, double mouth_m) {
  ShaftProximity out;
  const Vec3 axis = CatheterAxis(catheter);
  const Vec3& tip = catheter.tip_position_m;
  // Cheap rejection: the segment's midpoint farther from the axis line than
  // half the segment plus the surfaces and the reach.
  const Vec3 mid = 0.5 * (p + q) - tip;
  const Vec3 radial = mid - mid.dot(axis) * axis;
  const double limit = 0.5 * (q - p).norm() + shaft.outer_radius_m + radius_m + reach_m;
  if (!(radial.squaredNorm() <= limit * limit)) return out;
  // Depth behind the mouth's plane (> 0 behind it) and distance from the axis line.
  auto depth = [&](const Vec3& x) { return -(x - tip).dot(axis); };
  auto off_axis = [&](const Vec3& x) { return ((x - tip) - (x - tip).dot(axis) * axis).norm(); };
  // An end in the lumen at the mouth (behind it by no more than `mouth_m`,
  // within what the wire's axis can reach of the catheter's inside it, and
  // 0.1 um for round-off): the segment is coming out of the catheter, not
  // against its outside. A node released in a step stands there, on the
  // axis, at the step's start. Deeper in, a node near the axis is inside
  // the shaft and measured as such.
  const double lumen_m = std::max(shaft.outer_radius_m - 2.0 * radius_m, 0.0) + 1e-7;
  for (const Vec3* x : {&p, &q}) {
    const double dx = depth(*x);
    if (dx >= 0.0 && dx <= mouth_m && off_axis(*x) <= lumen_m) return out;
  }
  // The part of the segment behind the mouth's plane (the open end is no
  // obstacle), measured against the axis; s is mapped back to the whole segment.
  const double dp = depth(p), dq = depth(q);
  if (dp < 0.0 && dq < 0.0) return out;  // wholly in front of the mouth
  double s0 = 0.0, s1 = 1.0;
  if (dp < 0.0) s0 = dp / (dp - dq);
  if (dq < 0.0) s1 = dp / (dp - dq);
  const Vec3 a = p + s0 * (q - p), b = p + s1 * (q - p);
  const SegmentSegmentClosest ss = ClosestSegmentSegment(a, b, tip - shaft.length_m * axis, tip);
  const double gap = ss.distance - shaft.outer_radius_m - radius_m;
  if (!(gap <= reach_m)) return out;
  out.found = true;
  out.gap_m = gap;
  out.s = s0 + ss.s * (s1 - s0);
  out.t = ss.t;
  if (ss.distance > 1e-12) {
    out.normal = (ss.p1 - ss.p2) / ss.distance;
  } else {  // on the axis: across both the axis and the segment (out of the plane they span)
    const Vec3 across = axis.cross(q - p);
    out.normal = across.norm() > 0.0 ? Vec3(across.normalized()) : Vec3(axis.unitOrthogonal());
  }
  return out;
}

}  // namespace coilsim::physics
