#pragma once
// SO(3) helpers for the beams: exponential and logarithm as unit quaternions,
// and the right Jacobian of SO(3) with its inverse (used to linearise the
// relative rotation between two beam nodes). Angles in rad.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace coilsim::physics {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// [v]x, the cross-product matrix: Skew(a) * b == a.cross(b).
Mat3 Skew(const Vec3& v);

// Exp(phi): the rotation by |phi| rad about phi / |phi|.
Quat ExpQuat(const Vec3& phi);

// Log(q): the rotation vector phi (|phi| <= pi) with ExpQuat(phi) == +-q.
Vec3 LogQuat(const Quat& q);

// Right Jacobian J_r(phi): Exp(phi + d) ~= Exp(phi) Exp(J_r(phi) d).
Mat3 RightJacobian(const Vec3& phi);

// Inverse of the right Jacobian, valid for |phi| < 2 pi.
Mat3 RightJacobianInverse(const Vec3& phi);

}  // namespace coilsim::physics
