#include "physics/coil_model.h"

#include <cmath>

#include <gtest/gtest.h>

namespace coilsim::physics {
namespace {

CoilModel Build(RestShapeKind kind) {
  CoilSpec spec;
  spec.shape.kind = kind;
  spec.shape.length_m = 0.1;
  spec.shape.loop_diameter_m = 6e-3;
  spec.shape.pitch_m = 0.254e-3;
  spec.shape.element_count = 200;
  CoilModel model;
  std::string error;
  EXPECT_TRUE(BuildCoilModel(spec, &model, &error)) << error;
  return model;
}

TEST(CoilModel, MassIsRhoAL) {
  for (RestShapeKind kind : {RestShapeKind::kStraight, RestShapeKind::kHelical, RestShapeKind::kThreeD}) {
    const CoilModel m = Build(kind);
    const double d = 0.254e-3;
    const double expected = 21450.0 * M_PI * d * d / 4.0 * 0.1;
    EXPECT_NEAR(m.total_mass_kg / expected, 1.0, 1e-12);
    EXPECT_NEAR(m.length_m, 0.1, 1e-13);  // chords found by bisection to ~1e-15 each
  }
}

TEST(CoilModel, SectionConstants) {
  const CoilModel m = Build(RestShapeKind::kStraight);
  const double d = 0.254e-3;
  EXPECT_NEAR(m.bending_stiffness_n_m2.x(), 75e9 * M_PI * std::pow(d, 4) / 64.0, 1e-20);
  EXPECT_NEAR(m.bending_stiffness_n_m2.z(), 75e9 / (2.0 * 1.39) * M_PI * std::pow(d, 4) / 32.0, 1e-20);
}

TEST(CoilModel, HelixGeometry) {
  const CoilModel m = Build(RestShapeKind::kHelical);
  const double r = 3e-3;
  for (int i = 0; i < m.node_count; ++i) {
    const Vec3& x = m.rest_positions_m[i];
    EXPECT_NEAR(std::hypot(x.x(), x.y()), r, 1e-12);
  }
  for (double l : m.rest_length_m) EXPECT_NEAR(l, 0.1 / 200, 1e-13);
  // Axial advance over the coil: pitch times the number of turns; the turn
  // count follows from the arc length of one turn sqrt((2 pi r)^2 + p^2).
  const double turns = 0.1 / std::hypot(2.0 * M_PI * r, 0.254e-3);
  // Chords are slightly shorter than arcs: within 0.2 % for l0 kappa = 0.17.
  EXPECT_NEAR(m.rest_positions_m.back().z() / (turns * 0.254e-3), 1.0, 2e-3);
  // Rest curvature of a helix: kappa = r / (r^2 + c^2), c = p / 2 pi.
  const double c = 0.254e-3 / (2.0 * M_PI);
  const double kappa = r / (r * r + c * c);
  for (const Vec3& k : m.rest_curvature_per_m) EXPECT_NEAR(k.head<2>().norm() / kappa, 1.0, 2e-3);
}

TEST(CoilModel, ThreeDShapeLiesOnTheSphere) {
  const CoilModel m = Build(RestShapeKind::kThreeD);
  for (const Vec3& x : m.rest_positions_m) EXPECT_NEAR(x.norm(), 3e-3, 1e-12);
  for (double l : m.rest_length_m) EXPECT_NEAR(l, 0.1 / 200, 1e-13);
  // The loops turn: the spread of the curve covers the sphere in all three
  // directions (a planar or helical curve would leave one axis short).
  Eigen::Vector3d lo = Vec3::Constant(1.0), hi = Vec3::Constant(-1.0);
  for (const Vec3& x : m.rest_positions_m) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  EXPECT_GT((hi - lo).minCoeff(), 0.8 * 6e-3);
}

TEST(CoilModel, RejectsBadSpecs) {
  CoilSpec spec;
  CoilModel model;
  std::string error;
  spec.primary_diameter_m = -1.0;
  EXPECT_FALSE(BuildCoilModel(spec, &model, &error));
  EXPECT_FALSE(error.empty());
  spec = CoilSpec{};
  spec.shape.element_count = 1;
  EXPECT_FALSE(BuildCoilModel(spec, &model, &error));
  spec = CoilSpec{};
  spec.poisson_ratio = std::nan("");
  EXPECT_FALSE(BuildCoilModel(spec, &model, &error));
  spec = CoilSpec{};
  spec.shape.element_count = 10;  // 10 mm elements on a 6 mm loop
  EXPECT_FALSE(BuildCoilModel(spec, &model, &error));
}

}  // namespace
}  // namespace coilsim::physics
