// The beam against closed forms: linear cantilever (Euler-Bernoulli), the
// large-deflection cantilever of Mattiasson (1981, elliptic integrals) and a
// pure end moment rolling a straight beam into a circle.
#include <cmath>

#include <gtest/gtest.h>

#include "physics/statics.h"

namespace coilsim::physics {
namespace {

// A straight steel-like rod along +x (the rest shape runs along z; the pose
// is turned so that the rod lies on x and bends in the x-z plane).
struct Cantilever {
  CoilModel model;
  CoilPose pose;
  std::vector<uint8_t> clamped;
  StaticLoad load;
  double ei = 0.0;
  double length = 0.0;
};

Cantilever MakeCantilever(int elements, double length_m) {
  Cantilever c;
  CoilSpec spec;
  spec.shape.kind = RestShapeKind::kStraight;
  spec.shape.length_m = length_m;
  spec.shape.element_count = elements;
  spec.primary_diameter_m = 1e-3;  // slender: L/d = 1000 for L = 1 m
  spec.young_modulus_pa = 200e9;
  spec.poisson_ratio = 0.3;
  std::string error;
  EXPECT_TRUE(BuildCoilModel(spec, &c.model, &error)) << error;
  const Quat turn = Quat::FromTwoVectors(Vec3::UnitZ(), Vec3::UnitX());
  for (int i = 0; i < c.model.node_count; ++i) {
    c.pose.x_m.push_back(turn * c.model.rest_positions_m[i]);
    c.pose.q.push_back(turn * c.model.rest_frames[i]);
  }
  c.clamped.assign(c.model.node_count, 0);
  c.clamped[0] = 1;
  c.load.force_n.assign(c.model.node_count, Vec3::Zero());
  c.load.torque_n_m.assign(c.model.node_count, Vec3::Zero());
  c.ei = c.model.bending_stiffness_n_m2.x();
  c.length = c.model.length_m;
  return c;
}

double TipAngleAboutY(const Cantilever& c) {
  const Vec3 tangent = c.pose.q.back() * Vec3::UnitZ();
  return std::atan2(-tangent.z(), tangent.x());
}

TEST(Cantilever, LinearTipDeflectionAndRotation) {
  Cantilever c = MakeCantilever(20, 1.0);
  // A load small enough for linear theory: PL^2/EI = 1e-5.
  const double p = 1e-5 * c.ei / (c.length * c.length);
  c.load.force_n.back() = Vec3(0.0, 0.0, -p);
  StaticOptions options;
  options.load_increments = 1;
  const StaticResult r = SolveStatic(c.model, c.clamped, c.load, options, &c.pose);
  ASSERT_TRUE(r.converged) << r.residual;
  const double w = -c.pose.x_m.back().z();
  const double w_exact = p * std::pow(c.length, 3) / (3.0 * c.ei);
  const double theta_exact = p * c.length * c.length / (2.0 * c.ei);
  EXPECT_NEAR(w / w_exact, 1.0, 0.005);
  EXPECT_NEAR(TipAngleAboutY(c) / theta_exact, 1.0, 0.005);
}

// Mattiasson (1981), tip deflection w/L of a cantilever under a dead tip load.
TEST(Cantilever, LargeDeflectionMattiasson) {
  const double load_parameter[] = {1.0, 2.0, 5.0, 10.0};
  const double w_over_l[] = {0.30172, 0.49346, 0.71379, 0.81061};
  for (int j = 0; j < 4; ++j) {
    Cantilever c = MakeCantilever(40, 1.0);
    const double p = load_parameter[j] * c.ei / (c.length * c.length);
    c.load.force_n.back() = Vec3(0.0, 0.0, -p);
    StaticOptions options;
    options.load_increments = 10;
    const StaticResult r = SolveStatic(c.model, c.clamped, c.load, options, &c.pose);
    ASSERT_TRUE(r.converged) << "PL^2/EI = " << load_parameter[j] << " residual " << r.residual;
    const double w = -c.pose.x_m.back().z() / c.length;
    EXPECT_NEAR(w / w_over_l[j], 1.0, 0.01) << "PL^2/EI = " << load_parameter[j] << ": w/L = " << w;
  }
}

// M = 2 pi EI / L rolls a straight beam into one closed circle of radius L / 2 pi.
TEST(Cantilever, PureMomentMakesACircle) {
  Cantilever c = MakeCantilever(40, 1.0);
  c.load.torque_n_m.back() = Vec3(0.0, 2.0 * M_PI * c.ei / c.length, 0.0);
  StaticOptions options;
  options.load_increments = 20;
  const StaticResult r = SolveStatic(c.model, c.clamped, c.load, options, &c.pose);
  ASSERT_TRUE(r.converged) << r.residual;
  const double gap = (c.pose.x_m.back() - c.pose.x_m.front()).norm();
  EXPECT_LT(gap, 0.01 * c.length);
  // Every node lies on the circle of radius L / (2 pi) centred at (0, 0, -R).
  const double radius = c.length / (2.0 * M_PI);
  for (const Vec3& x : c.pose.x_m) {
    EXPECT_NEAR((x - Vec3(0.0, 0.0, -radius)).norm(), radius, 0.005 * radius);
  }
}

}  // namespace
}  // namespace coilsim::physics
