#include "physics/rest_shape.h"

#include <cmath>
#include <functional>
#include <string>

namespace coilsim::physics {
namespace {

using Curve = std::function<Vec3(double)>;

Curve CurveOf(const RestShapeSpec& spec) {
  const double r = 0.5 * spec.loop_diameter_m;
  switch (spec.kind) {
    case RestShapeKind::kStraight:
      return [](double u) { return Vec3(0.0, 0.0, u); };
    case RestShapeKind::kHelical: {
      const double rise = spec.pitch_m / (2.0 * M_PI);
      return [r, rise](double u) { return Vec3(r * std::cos(u), r * std::sin(u), rise * u); };
    }
    case RestShapeKind::kThreeD: {
      const Vec3 axis(std::sin(M_PI / 3.0), 0.0, std::cos(M_PI / 3.0));
      const double rate = spec.loop_turn_rad / (2.0 * M_PI);
      return [r, axis, rate](double u) {
        const Eigen::AngleAxisd turn(rate * u, axis);
        return Vec3(turn * Vec3(r * std::cos(u), r * std::sin(u), 0.0));
      };
    }
  }
  return [](double u) { return Vec3(0.0, 0.0, u); };
}

// Speed |c'(u)| estimated by a central difference (only used to guess a step).
double SpeedAt(const Curve& c, double u) {
  const double du = 1e-6;
  return (c(u + du) - c(u - du)).norm() / (2.0 * du);
}

// The parameter u > u0 at which |c(u) - c(u0)| == chord, by bracketing and
// bisection to machine precision (the curves here have |c'| > 0).
double NextAtChord(const Curve& c, double u0, double chord) {
  const Vec3 p0 = c(u0);
  double lo = u0;
  double step = chord / std::max(SpeedAt(c, u0), 1e-12);
  double hi = u0 + step;
  while ((c(hi) - p0).norm() < chord) {
    lo = hi;
    step *= 2.0;
    hi = u0 + step;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    if ((c(mid) - p0).norm() < chord) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::vector<Quat> FramesAlong(const std::vector<Vec3>& x) {
  const size_t n = x.size();
  std::vector<Quat> frames(n, Quat::Identity());
  if (n < 2) return frames;
  std::vector<Vec3> t(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 d = i == 0 ? x[1] - x[0] : (i + 1 == n ? x[i] - x[i - 1] : x[i + 1] - x[i - 1]);
    t[i] = d.normalized();
  }
  // End tangents: the neighbour's tangent reflected about the end segment,
  // so that the end elements turn as much as their neighbours (a one-sided
  // tangent would give them half the rest curvature).
  if (n >= 3) {
    const Vec3 s0 = (x[1] - x[0]).normalized();
    t[0] = (2.0 * s0.dot(t[1]) * s0 - t[1]).normalized();
    const Vec3 s1 = (x[n - 1] - x[n - 2]).normalized();
    t[n - 1] = (2.0 * s1.dot(t[n - 2]) * s1 - t[n - 2]).normalized();
  }
  // First d1: the axis least aligned with the tangent, made orthogonal.
  Vec3 seed = Vec3::UnitX();
  if (std::abs(t[0].x()) > 0.9) seed = Vec3::UnitY();
  Vec3 d1 = (seed - seed.dot(t[0]) * t[0]).normalized();
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) {
      // Parallel transport: the minimal rotation taking t[i-1] onto t[i].
      d1 = Quat::FromTwoVectors(t[i - 1], t[i]) * d1;
      d1 = (d1 - d1.dot(t[i]) * t[i]).normalized();
    }
    Mat3 r;
    r.col(0) = d1;
    r.col(2) = t[i];
    r.col(1) = t[i].cross(d1);
    frames[i] = Quat(r).normalized();
  }
  return frames;
}

bool MakeRestShape(const RestShapeSpec& spec, RestShape* out, std::string* error) {
  out->positions_m.clear();
  out->frames.clear();
  if (spec.element_count < 2) {
    *error = "a coil needs at least 2 elements, got " + std::to_string(spec.element_count);
    return false;
  }
  if (!(spec.length_m > 0.0) || !std::isfinite(spec.length_m)) {
    *error = "the coil length must be positive";
    return false;
  }
  if (spec.kind != RestShapeKind::kStraight &&
      (!(spec.loop_diameter_m > 0.0) || !std::isfinite(spec.loop_diameter_m))) {
    *error = "the loop diameter must be positive";
    return false;
  }
  if (spec.kind == RestShapeKind::kHelical && (!(spec.pitch_m >= 0.0) || !std::isfinite(spec.pitch_m))) {
    *error = "the helix pitch must be zero or positive";
    return false;
  }
  const double chord = spec.length_m / spec.element_count;
  if (spec.kind != RestShapeKind::kStraight && chord > 0.5 * spec.loop_diameter_m) {
    *error = "elements too long for the loop diameter (L/N must be below D/2)";
    return false;
  }
  const Curve c = CurveOf(spec);
  out->positions_m.reserve(spec.element_count + 1);
  double u = 0.0;
  out->positions_m.push_back(c(u));
  for (int i = 0; i < spec.element_count; ++i) {
    u = NextAtChord(c, u, chord);
    out->positions_m.push_back(c(u));
  }
  out->frames = FramesAlong(out->positions_m);
  return true;
}

}  // namespace coilsim::physics
