#include "physics/free_motion.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace coilsim::physics {

StepStatus FreeMotion(const SimModel& model, SimData* data) {
  SimData& d = *data;
  const CoilModel& cm = model.coils[d.active_coil];
  CoilData& coil = d.coils[d.active_coil];
  const int n = cm.node_count;
  const double h = d.substep_s;
  const double alpha = cm.spec.rayleigh_mass_per_s;
  const double beta = cm.spec.rayleigh_stiffness_s;

  // The nodes whose terms the line search's potential takes (below): the
  // free ones and their held neighbours. The other held nodes and the
  // elements between two of them move by the same prescribed increment at
  // every trial, so their terms are the same at each: they are left out of
  // the potential, and their rows (replaced below) are not formed.
  std::vector<uint8_t>& in_potential = d.potential_node;
  for (int i = 0; i < n; ++i) {
    in_potential[i] = !coil.held[i] || (i > 0 && !coil.held[i - 1]) || (i + 1 < n && !coil.held[i + 1]);
  }

  // K and F at the start of the step (the one linearisation).
  BlockTridiagonal& a = d.system;
  // Cleared where the assembly adds or the potential reads: the blocks of
  // the potential's nodes (the other held rows are set below).
  for (int i = 0; i < n; ++i) {
    if (in_potential[i]) a.diag(i).setZero();
    if (i + 1 < n && (in_potential[i] || in_potential[i + 1])) a.upper(i).setZero();
  }
  d.stats.elastic_energy_j = AssembleChain(cm, coil.pose, &d.force, &a, &coil.held);

  // A = M (1/h^2 + alpha/h) + K (1 + beta/h);  b = p - F + M v / h.
  const double k_scale = 1.0 + beta / h;
  const double m_scale = 1.0 / (h * h) + alpha / h;
  Eigen::VectorXd& b = d.rhs;
  for (int i = 0; i < n; ++i) {
    if (!in_potential[i]) continue;  // a held node between held ones: its row is replaced below
    a.diag(i) *= k_scale;
    if (i + 1 < n) a.upper(i) *= k_scale;
    const Mat3 r = coil.pose.q[i].toRotationMatrix();
    const Mat3& inertia = d.node_inertia_world_kg_m2[i] = r * cm.node_inertia_kg_m2[i].asDiagonal() * r.transpose();
    const double mass = cm.node_mass_kg[i];
    a.diag(i).block<3, 3>(0, 0).diagonal().array() += m_scale * mass;
    a.diag(i).block<3, 3>(3, 3) += m_scale * inertia;
    b.segment<3>(6 * i) = mass * model.gravity_m_per_s2 - d.force.segment<3>(6 * i) + mass * coil.v_m_per_s[i] / h;
    b.segment<3>(6 * i + 3) = -d.force.segment<3>(6 * i + 3) + inertia * coil.w_rad_per_s[i] / h;
  }

  // The blocks the potential reads (those of its nodes, the ones cleared
  // above), before the held rows are set.
  for (int i = 0; i < n; ++i) {
    if (in_potential[i]) d.system_unconstrained.diag(i) = a.diag(i);
    if (i + 1 < n && (in_potential[i] || in_potential[i + 1])) d.system_unconstrained.upper(i) = a.upper(i);
  }

  // Held nodes: prescribed increments, moved to the right-hand side.
  int free_nodes = 0;
  for (int i = 0; i < n; ++i) {
    if (!coil.held[i]) {
      ++free_nodes;
      continue;
    }
    Vec6 dq;
    dq.head<3>() = d.target_x_m[i] - coil.pose.x_m[i];
    dq.tail<3>() = LogQuat(d.target_q[i] * coil.pose.q[i].conjugate());
    if (i > 0 && !coil.held[i - 1]) b.segment<6>(6 * (i - 1)).noalias() -= a.upper(i - 1) * dq;
    if (i + 1 < n && !coil.held[i + 1]) b.segment<6>(6 * (i + 1)).noalias() -= a.upper(i).transpose() * dq;
    a.diag(i).setIdentity();
    if (i > 0) a.upper(i - 1).setZero();
    if (i + 1 < n) a.upper(i).setZero();
    b.segment<6>(6 * i) = dq;
  }
  d.stats.free_nodes = free_nodes;

  d.compliance_current = false;
  if (!a.Factorize()) return StepStatus::kFactorizationFailed;
  a.Solve(&b);
  if (!b.allFinite()) return StepStatus::kNonFinite;

  // Incremental potential Phi(dq) (up to a constant), with
  // 1/(2h^2) dq^T M dq + 1/(2h) dq^T D dq = 1/2 dq^T (A0 - K) dq, A0 = m_scale M + k_scale K,
  // over the nodes in_potential and the elements with a free node: the
  // terms left out are the same at every trial (see in_potential), so the
  // differences the line search compares are those of the whole potential.
  // `first`: the trial pose is written whole (the held nodes' increments
  // are those of every later trial, which rewrite the free nodes only).
  const BlockTridiagonal& a0 = d.system_unconstrained;
  auto phi = [&](const Eigen::VectorXd& dq, bool first) {
    double quadratic = 0.0;
    double linear = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!in_potential[i]) continue;
      Vec6 product = a0.diag(i) * dq.segment<6>(6 * i);  // (A0 dq)_i
      if (i + 1 < n) product.noalias() += a0.upper(i) * dq.segment<6>(6 * i + 6);
      if (i > 0) product.noalias() += a0.upper(i - 1).transpose() * dq.segment<6>(6 * i - 6);
      const Mat3& inertia = d.node_inertia_world_kg_m2[i];
      const double mass = cm.node_mass_kg[i];
      const Vec3 dx = dq.segment<3>(6 * i);
      const Vec3 dth = dq.segment<3>(6 * i + 3);
      const Vec3 m_dx = mass * dx;
      const Vec3 j_dth = inertia * dth;
      // K dq = (A0 dq - m_scale M dq) / k_scale
      const double dq_k_dq =
          (dx.dot(product.head<3>() - m_scale * m_dx) + dth.dot(product.tail<3>() - m_scale * j_dth)) / k_scale;
      quadratic += 0.5 * (dx.dot(product.head<3>()) + dth.dot(product.tail<3>())) - 0.5 * dq_k_dq;
      linear += m_dx.dot(coil.v_m_per_s[i]) / h + j_dth.dot(coil.w_rad_per_s[i]) / h +
                m_dx.dot(model.gravity_m_per_s2);
    }
    for (int i = 0; i < n; ++i) {  // ApplyIncrement(dq, 1, pose) into the trial pose
      if (!first && coil.held[i]) continue;
      d.trial_pose.x_m[i] = coil.pose.x_m[i] + dq.segment<3>(6 * i);
      d.trial_pose.q[i] = (ExpQuat(dq.segment<3>(6 * i + 3)) * coil.pose.q[i]).normalized();
    }
    return quadratic - linear + ChainEnergy(cm, d.trial_pose, &coil.held);
  };
  // Reference: only the held nodes moved.
  d.trial_dq = b;
  for (int i = 0; i < n; ++i) {
    if (!coil.held[i]) d.trial_dq.segment<6>(6 * i).setZero();
  }
  const double phi_held = phi(d.trial_dq, true);
  double phi_full = phi(b, false);
  int halvings = 0;
  const double allowance = 1e-12 * (std::abs(phi_held) + d.stats.elastic_energy_j);
  while (phi_full > phi_held + allowance && halvings < 10) {
    ++halvings;
    for (int i = 0; i < n; ++i) {
      if (!coil.held[i]) b.segment<6>(6 * i) *= 0.5;
    }
    phi_full = phi(b, false);
  }
  d.stats.line_search_halvings = halvings;
  if (halvings > 0) ++d.counters.line_searches;

  // The last evaluation of phi was at the accepted increment b: its trial
  // pose is the new pose (swapped in, no copy; the trial pose is rewritten
  // before it is read again).
  std::swap(coil.pose, d.trial_pose);
  for (int i = 0; i < n; ++i) {
    coil.v_m_per_s[i] = b.segment<3>(6 * i) / h;
    coil.w_rad_per_s[i] = b.segment<3>(6 * i + 3) / h;
  }
  return StepStatus::kOk;
}

}  // namespace coilsim::physics
