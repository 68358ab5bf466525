// The free motion leaves out the held part of the coil where it can: the
// elements between two held nodes add their energy alone to the assembly,
// and the line search's potential skips the terms that every trial shares.
// Checked against the whole assembly and against the whole incremental
// potential of backward Euler, formed here from its definition.
#include <cmath>

#include <gtest/gtest.h>

#include "physics/chain_assembly.h"
#include "physics/free_motion.h"
#include "physics/step.h"
#include "tests/physics/coil_models.h"

namespace coilsim::physics {
namespace {

SimModel MakeModel() { return test_coils::HelicalCoilWithoutContacts(); }

// The coil half out of the catheter, still moving.
void Deploy(const SimModel& model, SimData* data) {
  std::string error;
  ASSERT_TRUE(MakeSimData(model, CatheterPose{}, data, &error)) << error;
  StepInput input;
  input.push_speed_m_per_s = 0.02;
  const int steps = static_cast<int>(std::lround(0.02 / (input.push_speed_m_per_s * model.time_step_s)));
  for (int i = 0; i < steps; ++i) Step(model, input, data);
  int held = 0;
  for (uint8_t h : data->coils[0].held) held += h;
  ASSERT_GT(held, 10);
  ASSERT_LT(held, model.coils[0].node_count - 10);
}

TEST(FreeMotion, HeldElementsAddTheirEnergyAlone) {
  const SimModel model = MakeModel();
  SimData data;
  Deploy(model, &data);
  const CoilModel& cm = model.coils[0];
  const CoilData& coil = data.coils[0];
  const int n = cm.node_count;
  Eigen::VectorXd whole_force, part_force;
  BlockTridiagonal whole, part;
  whole.Resize(n);
  part.Resize(n);
  whole.SetZero();
  part.SetZero();
  const double whole_energy = AssembleChain(cm, coil.pose, &whole_force, &whole);
  const double part_energy = AssembleChain(cm, coil.pose, &part_force, &part, &coil.held);
  EXPECT_NEAR(part_energy, whole_energy, 1e-12 * whole_energy);
  EXPECT_GT(whole_energy, 0.0);
  for (int i = 0; i < n; ++i) {
    const bool held_pair_after = i + 1 < n && coil.held[i] && coil.held[i + 1];
    if (!coil.held[i]) {  // a free node's rows: exactly those of the whole assembly
      EXPECT_EQ(part_force.segment<6>(6 * i), whole_force.segment<6>(6 * i)) << "node " << i;
      EXPECT_EQ(part.diag(i), whole.diag(i)) << "node " << i;
    }
    if (i + 1 < n && !held_pair_after) {
      EXPECT_EQ(part.upper(i), whole.upper(i)) << "element " << i;
    }
    if (held_pair_after) {
      EXPECT_TRUE(part.upper(i).isZero(0.0)) << "element " << i;
    }
  }
  // The energy of the elements with a free node, and that of the others.
  double held_energy = 0.0;
  for (int k = 0; k < cm.element_count; ++k) {
    if (coil.held[k] && coil.held[k + 1]) {
      held_energy += ElementEnergy(cm, k, coil.pose.x_m[k], coil.pose.q[k], coil.pose.x_m[k + 1], coil.pose.q[k + 1]);
    }
  }
  EXPECT_GT(held_energy, 0.0);  // the helix is straightened in the catheter
  EXPECT_NEAR(ChainEnergy(cm, coil.pose, &coil.held) + held_energy, ChainEnergy(cm, coil.pose), 1e-12 * whole_energy);
}

// Backward Euler's incremental potential (free_motion.h), whole:
// Phi(dq) = 1/2 dq^T (m_scale M + beta/h K) dq - (M v / h + M g) . dq + U(q (+) dq).
double WholePotential(const SimModel& model, const CoilData& start, const BlockTridiagonal& k,
                      const Eigen::VectorXd& dq) {
  const CoilModel& cm = model.coils[0];
  const double h = model.time_step_s;
  const double m_scale = 1.0 / (h * h) + cm.spec.rayleigh_mass_per_s / h;
  const double k_scale = cm.spec.rayleigh_stiffness_s / h;
  Eigen::VectorXd k_dq;
  k.Multiply(dq, &k_dq);
  double phi = 0.5 * k_scale * dq.dot(k_dq);
  for (int i = 0; i < cm.node_count; ++i) {
    const Mat3 r = start.pose.q[i].toRotationMatrix();
    const Mat3 inertia = r * cm.node_inertia_kg_m2[i].asDiagonal() * r.transpose();
    const double mass = cm.node_mass_kg[i];
    const Vec3 dx = dq.segment<3>(6 * i), dth = dq.segment<3>(6 * i + 3);
    phi += 0.5 * m_scale * (mass * dx.squaredNorm() + dth.dot(inertia * dth));
    phi -= mass * dx.dot(start.v_m_per_s[i] / h + model.gravity_m_per_s2) + dth.dot(inertia * start.w_rad_per_s[i]) / h;
  }
  CoilPose moved = start.pose;
  ApplyIncrement(dq, 1.0, &moved);
  return phi + ChainEnergy(cm, moved);
}

// A whirl of the deployed part (angular velocity `scale` times a fixed
// pattern) taken by one free motion, from the same deployed state; the
// increment taken (v = dq / h) and the one first tried (its free part
// 2^halvings times longer).
struct Whirl {
  CoilData start;
  int halvings = 0;
  Eigen::VectorXd taken, tried, held_only;
  double elastic_energy_j = 0.0;
};
struct Deployed {
  SimData data;
  CoilData coil;  // the state every whirl starts from
  CatheterState catheter;
};
Whirl TakeWhirl(const SimModel& model, Deployed* deployed, double scale) {
  SimData& data = deployed->data;
  data.coils[0] = deployed->coil;
  data.catheter = deployed->catheter;
  const int n = model.coils[0].node_count;
  CoilData& coil = data.coils[0];
  for (int i = 0; i < n; ++i) {
    if (!coil.held[i]) coil.w_rad_per_s[i] += scale * Vec3(3.0, -2.0, 1.0) * (1.0 + 0.1 * std::sin(i));
  }
  StepInput input;
  input.push_speed_m_per_s = 0.02;
  AdvanceCatheter(model, input, &data);
  Whirl out;
  out.start = coil;
  EXPECT_EQ(FreeMotion(model, &data), StepStatus::kOk);
  out.halvings = data.stats.line_search_halvings;
  out.elastic_energy_j = data.stats.elastic_energy_j;
  out.taken.resize(6 * n);
  out.tried.resize(6 * n);
  out.held_only.resize(6 * n);
  const double stretch = std::ldexp(1.0, out.halvings);
  for (int i = 0; i < n; ++i) {
    out.taken.segment<3>(6 * i) = model.time_step_s * coil.v_m_per_s[i];
    out.taken.segment<3>(6 * i + 3) = model.time_step_s * coil.w_rad_per_s[i];
    const Vec6 dq = out.taken.segment<6>(6 * i);
    out.held_only.segment<6>(6 * i) = out.start.held[i] ? dq : Vec6::Zero();
    out.tried.segment<6>(6 * i) = out.start.held[i] ? dq : Vec6(stretch * dq);
  }
  return out;
}

// The line search keeps the whole first increment while it lowers the
// potential and shortens it once it does not. Found by bisection on the whirl's
// speed, the speed at which the free motion starts shortening is the one
// at which the whole potential (formed here) stops decreasing: the terms
// the line search leaves out are the same at every trial.
TEST(FreeMotion, LineSearchShortensWhereTheWholePotentialRises) {
  const SimModel model = MakeModel();
  Deployed deployed;
  Deploy(model, &deployed.data);
  // On to a state whose next step the line search leaves whole (about 2 %
  // of this deployment's steps are shortened).
  StepInput push;
  push.push_speed_m_per_s = 0.02;
  for (int extra = 0; extra < 100; ++extra) {
    deployed.coil = deployed.data.coils[0];
    deployed.catheter = deployed.data.catheter;
    if (TakeWhirl(model, &deployed, 0.0).halvings == 0) break;
    deployed.data.coils[0] = deployed.coil;
    deployed.data.catheter = deployed.catheter;
    Step(model, push, &deployed.data);
  }
  const CoilModel& cm = model.coils[0];
  double lo = 0.0, hi = 1000.0;  // rad/s
  ASSERT_EQ(TakeWhirl(model, &deployed, lo).halvings, 0);
  for (int it = 0; it < 20 && TakeWhirl(model, &deployed, hi).halvings == 0; ++it) hi *= 2.0;
  ASSERT_GT(TakeWhirl(model, &deployed, hi).halvings, 0);
  for (int it = 0; it < 60 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (TakeWhirl(model, &deployed, mid).halvings == 0 ? lo : hi) = mid;
  }
  // The potential's change by the first increment, just below and just above.
  auto rise = [&](double speed, double* scale) {
    const Whirl w = TakeWhirl(model, &deployed, speed);
    BlockTridiagonal k;
    k.Resize(cm.node_count);
    k.SetZero();
    Eigen::VectorXd force;
    AssembleChain(cm, w.start.pose, &force, &k);
    const double phi_held = WholePotential(model, w.start, k, w.held_only);
    *scale = std::abs(phi_held) + w.elastic_energy_j;
    return WholePotential(model, w.start, k, w.tried) - phi_held;
  };
  double scale_lo = 0.0, scale_hi = 0.0;
  const double rise_lo = rise(lo, &scale_lo);
  const double rise_hi = rise(hi, &scale_hi);
  // Away from the boundary the rise is of the order of the kinetic energy.
  double scale_far = 0.0;
  const double rise_far = rise(4.0 * hi, &scale_far);
  ASSERT_GT(rise_far, 1e-6 * scale_far);
  // At the boundary both sides rise by the allowance (1e-12 of the scale)
  // and the round-off of the sums.
  EXPECT_LT(std::abs(rise_lo), 1e-10 * scale_lo) << "rise far " << rise_far;
  EXPECT_LT(std::abs(rise_hi), 1e-10 * scale_hi) << "rise far " << rise_far;
}

}  // namespace
}  // namespace coilsim::physics
