#include "physics/sim.h"

#include <cmath>

namespace coilsim::physics {

bool MakeSimData(const SimModel& model, const CatheterPose& tip, SimData* data, std::string* error) {
  if (model.coils.empty()) {
    *error = "the case has no coil";
    return false;
  }
  if (!(model.time_step_s > 0.0) || !std::isfinite(model.time_step_s)) {
    *error = "the time step must be positive";
    return false;
  }
  if (!model.gravity_m_per_s2.allFinite()) {
    *error = "gravity must be finite";
    return false;
  }
  if (!tip.tip_position_m.allFinite() || !tip.tip_orientation.coeffs().allFinite() ||
      std::abs(tip.tip_orientation.norm() - 1.0) > 1e-6) {
    *error = "the catheter tip pose must be finite with a unit quaternion";
    return false;
  }
  SimData& d = *data;
  d = SimData{};
  d.catheter.pose = tip;
  int max_nodes = 0;
  d.coils.resize(model.coils.size());
  for (size_t c = 0; c < model.coils.size(); ++c) {
    const int n = model.coils[c].node_count;
    max_nodes = std::max(max_nodes, n);
    CoilData& coil = d.coils[c];
    coil.pose.x_m.assign(n, Vec3::Zero());
    coil.pose.q.assign(n, Quat::Identity());
    coil.v_m_per_s.assign(n, Vec3::Zero());
    coil.w_rad_per_s.assign(n, Vec3::Zero());
    coil.held.assign(n, 1);
  }
  (void)max_nodes;
  LoadCoil(model, 0, &d);
  return true;
}

void LoadCoil(const SimModel& model, int index, SimData* data) {
  SimData& d = *data;
  const CoilModel& cm = model.coils[index];
  const int n = cm.node_count;
  d.active_coil = index;
  d.catheter.deployed_length_m = 0.0;
  CoilData& coil = d.coils[index];
  const Quat frame = HeldFrame(d.catheter);
  for (int i = 0; i < n; ++i) {
    coil.pose.x_m[i] = HeldPosition(d.catheter, cm.arc_position_m[i]);
    coil.pose.q[i] = frame;
    coil.v_m_per_s[i].setZero();
    coil.w_rad_per_s[i].setZero();
    coil.held[i] = 1;
  }
  coil.detached = false;
  // Workspace for this coil's size (sized here, once per coil, not per step).
  d.system.Resize(n);
  d.system_unconstrained.Resize(n);
  d.trial_pose = coil.pose;
  d.trial_dq.setZero(6 * n);
  d.product.setZero(6 * n);
  d.force.setZero(6 * n);
  d.rhs.setZero(6 * n);
  d.target_x_m.assign(n, Vec3::Zero());
  d.target_q.assign(n, Quat::Identity());
  d.last_good = coil;
}

double ActiveCoilEnergy(const SimModel& model, const SimData& data) {
  const CoilModel& cm = model.coils[data.active_coil];
  const CoilData& coil = data.coils[data.active_coil];
  double energy = ChainEnergy(cm, coil.pose);
  for (int i = 0; i < cm.node_count; ++i) {
    const Mat3 r = coil.pose.q[i].toRotationMatrix();
    const Mat3 inertia = r * cm.node_inertia_kg_m2[i].asDiagonal() * r.transpose();
    energy += 0.5 * cm.node_mass_kg[i] * coil.v_m_per_s[i].squaredNorm() +
              0.5 * coil.w_rad_per_s[i].dot(inertia * coil.w_rad_per_s[i]);
  }
  return energy;
}

}  // namespace coilsim::physics
