#include "physics/rotation.h"

#include <gtest/gtest.h>

namespace coilsim::physics {
namespace {

TEST(Rotation, ExpMatchesAngleAxis) {
  const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
  for (double angle : {1e-9, 1e-5, 0.3, 1.0, 3.0}) {
    const Quat expected(Eigen::AngleAxisd(angle, axis));
    EXPECT_TRUE(ExpQuat(angle * axis).isApprox(expected, 1e-14)) << angle;
  }
}

TEST(Rotation, LogInvertsExp) {
  const Vec3 axis = Vec3(0.3, 0.4, -1.0).normalized();
  for (double angle : {0.0, 1e-10, 1e-7, 1e-3, 0.5, 2.0, 3.1}) {
    const Vec3 phi = angle * axis;
    EXPECT_LT((LogQuat(ExpQuat(phi)) - phi).norm(), 1e-14 + 1e-14 * angle) << angle;
  }
}

// J_r is defined by Exp(phi + d) = Exp(phi) Exp(J_r d) to first order: check
// it against central differences of that definition.
TEST(Rotation, RightJacobianMatchesDefinition) {
  for (double angle : {1e-6, 0.2, 1.5, 2.8}) {
    const Vec3 phi = angle * Vec3(0.2, -0.9, 0.4).normalized();
    const Mat3 jr = RightJacobian(phi);
    const double eps = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Vec3 dk = eps * Vec3::Unit(k);
      const Vec3 plus = LogQuat(ExpQuat(phi).conjugate() * ExpQuat(phi + dk));
      const Vec3 minus = LogQuat(ExpQuat(phi).conjugate() * ExpQuat(phi - dk));
      const Vec3 column = (plus - minus) / (2.0 * eps);
      EXPECT_LT((column - jr.col(k)).norm(), 1e-8) << angle << " col " << k;
    }
    EXPECT_LT((RightJacobianInverse(phi) * jr - Mat3::Identity()).norm(), 1e-12) << angle;
  }
}

TEST(Rotation, SkewIsCrossProduct) {
  const Vec3 a(1.0, 2.0, 3.0);
  const Vec3 b(-0.5, 0.25, 4.0);
  EXPECT_TRUE((Skew(a) * b).isApprox(a.cross(b)));
}

}  // namespace
}  // namespace coilsim::physics
