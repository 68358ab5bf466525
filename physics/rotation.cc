#include "physics/rotation.h"

#include <cmath>

namespace coilsim::physics {

Mat3 Skew(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

Quat ExpQuat(const Vec3& phi) {
  const double theta = phi.norm();
  const double half = 0.5 * theta;
  // sin(theta/2)/theta, with its series below 1e-4 rad (error < 1e-18).
  const double s = theta < 1e-4 ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  return Quat(std::cos(half), s * phi.x(), s * phi.y(), s * phi.z());
}

Vec3 LogQuat(const Quat& q_in) {
  Quat q = q_in;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double n = v.norm();
  const double w = q.w();
  if (n < 1e-6) {
    // theta / n = 2 atan2(n, w) / n ~= (2 / w) (1 - n^2 / (3 w^2)).
    return (2.0 / w) * (1.0 - n * n / (3.0 * w * w)) * v;
  }
  return (2.0 * std::atan2(n, w) / n) * v;
}

Mat3 RightJacobian(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  const Mat3 k = Skew(phi);
  double a;  // (1 - cos t) / t^2
  double b;  // (t - sin t) / t^3
  if (t2 < 1e-8) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Mat3::Identity() - a * k + b * k * k;
}

Mat3 RightJacobianInverse(const Vec3& phi) {
  const double t2 = phi.squaredNorm();
  const Mat3 k = Skew(phi);
  double c;  // 1/t^2 - (1 + cos t) / (2 t sin t)
  if (t2 < 1e-8) {
    c = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    c = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  }
  return Mat3::Identity() + 0.5 * k + c * k * k;
}

}  // namespace coilsim::physics
