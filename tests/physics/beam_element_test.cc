#include "physics/beam_element.h"

#include <gtest/gtest.h>

#include "tests/physics/coil_models.h"

namespace coilsim::physics {
namespace {

CoilModel HelicalModel() { return test_coils::HelicalCoil(0.02, 40); }

struct ElementPoses {
  Vec3 xa, xb;
  Quat qa, qb;
};

ElementPoses Perturbed(const CoilModel& m, int k) {
  ElementPoses p{m.rest_positions_m[k], m.rest_positions_m[k + 1], m.rest_frames[k], m.rest_frames[k + 1]};
  const double l0 = m.rest_length_m[k];
  p.xb += l0 * Vec3(0.05, -0.08, 0.02);
  p.qa = ExpQuat(Vec3(0.1, 0.2, -0.05)) * p.qa;
  p.qb = ExpQuat(Vec3(-0.2, 0.1, 0.3)) * p.qb;
  return p;
}

TEST(BeamElement, RestShapeIsStressFree) {
  const CoilModel m = HelicalModel();
  ElementForces ef;
  for (int k = 0; k < m.element_count; ++k) {
    ComputeElementForces(m, k, m.rest_positions_m[k], m.rest_frames[k], m.rest_positions_m[k + 1],
                         m.rest_frames[k + 1], &ef);
    // Round-off only: strains are zero to ~1e-15, times the axial stiffness EA.
    EXPECT_NEAR(ef.energy_j, 0.0, 1e-24);
    EXPECT_LT(ef.force.norm(), 1e-14 * m.shear_stiffness_n[k].z());
  }
}

// The force must be the exact derivative of the energy along world-frame
// spins and translations (the beam's equilibria are only right if it is).
TEST(BeamElement, ForceIsGradientOfEnergy) {
  const CoilModel m = HelicalModel();
  const int k = 7;
  const ElementPoses p = Perturbed(m, k);
  ElementForces ef;
  ComputeElementForces(m, k, p.xa, p.qa, p.xb, p.qb, &ef);
  const double l0 = m.rest_length_m[k];
  for (int j = 0; j < 12; ++j) {
    const double eps = (j % 6) < 3 ? 1e-7 * l0 : 1e-7;
    auto energy_at = [&](double t) {
      ElementPoses q = p;
      Vec3 d = Vec3::Zero();
      d[j % 3] = t;
      if (j < 3) q.xa += d;
      else if (j < 6) q.qa = ExpQuat(d) * q.qa;
      else if (j < 9) q.xb += d;
      else q.qb = ExpQuat(d) * q.qb;
      return ElementEnergy(m, k, q.xa, q.qa, q.xb, q.qb);
    };
    const double numeric = (energy_at(eps) - energy_at(-eps)) / (2.0 * eps);
    EXPECT_NEAR(ef.force[j], numeric, 1e-6 * ef.force.norm()) << "dof " << j;
  }
}

// A rigid motion changes neither energy nor the magnitude of the forces, and
// the forces balance (zero net force and zero net moment about the origin).
TEST(BeamElement, ObjectiveAndBalanced) {
  const CoilModel m = HelicalModel();
  const int k = 3;
  const ElementPoses p = Perturbed(m, k);
  ElementForces ef;
  ComputeElementForces(m, k, p.xa, p.qa, p.xb, p.qb, &ef);
  const Quat r = ExpQuat(Vec3(0.7, -1.1, 0.4));
  const Vec3 t(0.01, -0.02, 0.03);
  ElementForces moved;
  ComputeElementForces(m, k, r * p.xa + t, r * p.qa, r * p.xb + t, r * p.qb, &moved);
  EXPECT_NEAR(moved.energy_j, ef.energy_j, 1e-12 * ef.energy_j);
  EXPECT_NEAR(moved.force.norm(), ef.force.norm(), 1e-9 * ef.force.norm());

  const Vec3 net_force = ef.force.segment<3>(0) + ef.force.segment<3>(6);
  const Vec3 net_moment = ef.force.segment<3>(3) + ef.force.segment<3>(9) + p.xa.cross(ef.force.segment<3>(0)) +
                          p.xb.cross(ef.force.segment<3>(6));
  EXPECT_LT(net_force.norm(), 1e-9 * ef.force.head<3>().norm());
  EXPECT_LT(net_moment.norm(), 1e-9 * (ef.force.segment<3>(3).norm() + p.xb.norm() * ef.force.segment<3>(6).norm()));
}

}  // namespace
}  // namespace coilsim::physics
