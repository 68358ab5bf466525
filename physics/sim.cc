#include "physics/sim.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  // Reset the session state; the workspace is (re)sized by LoadCoil.
  d.time_s = 0.0;
  d.step = 0;
  d.substep_s = model.time_step_s;
  d.active_coil = 0;
  d.catheter = CatheterState{};
  d.catheter.pose = tip;
  d.stats = StepStats{};
  d.contact_stats = ContactStepStats{};
  d.counters = SimCounters{};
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
  d.node_inertia_world_kg_m2.assign(n, Mat3::Zero());
  d.potential_node.assign(n, 0);
  d.force.setZero(6 * n);
  d.rhs.setZero(6 * n);
  d.target_x_m.assign(n, Vec3::Zero());
  d.target_q.assign(n, Quat::Identity());
  d.last_good = coil;

  // Contacts: storage for max_contacts, the broad phase over this coil's
  // segments plus every detached coil's segments (fixed obstacles).
  const int cap = std::max(model.contact.max_contacts, 1);
  d.contacts.clear();
  d.contacts.reserve(cap);
  d.candidate_triangles.clear();
  // A projection pass's wall query is uncapped (collision.cc): room for every triangle.
  d.candidate_triangles.reserve(std::max<size_t>(4 * model.contact.max_triangles_per_segment + 16,
                                                 model.wall ? model.wall->mesh().triangles.size() : 0));
  d.candidate_bounds_m.clear();
  d.candidate_bounds_m.reserve(d.candidate_triangles.capacity());
  d.wall_query.Reserve(d.candidate_triangles.capacity());
  d.pairs.clear();
  d.obstacle_segments.clear();
  for (int c = 0; c < static_cast<int>(d.coils.size()); ++c) {
    if (c == index || !d.coils[c].detached) continue;
    for (int k = 0; k + 1 < static_cast<int>(d.coils[c].pose.x_m.size()); ++k) d.obstacle_segments.emplace_back(c, k);
  }
  const int segments = cm.element_count;
  d.broadphase.Resize(segments, static_cast<int>(d.obstacle_segments.size()));
  // Room for 64 overlapping boxes a segment, so that the broad phase's list
  // does not grow in a step (past that it still works, and allocates).
  d.pairs.reserve(64 * (static_cast<size_t>(segments) + d.obstacle_segments.size()) + 64);
  d.main_pairs.clear();
  d.main_pairs.reserve(d.pairs.capacity());
  d.main_pair_x_m.assign(2 * static_cast<size_t>(segments), Vec3::Zero());
  d.main_pair_grow_m.assign(segments, -1.0);
  d.main_pairs_valid = false;
  const double radius = 0.5 * cm.spec.primary_diameter_m + 0.5 * model.contact.alarm_distance_m;
  for (size_t s = 0; s < d.obstacle_segments.size(); ++s) {
    const auto& [c, k] = d.obstacle_segments[s];
    d.broadphase.Set(segments + static_cast<int>(s), d.coils[c].pose.x_m[k], d.coils[c].pose.x_m[k + 1], radius,
                     true);
  }
  d.compliance.Resize(n, cap);
  d.compliance_current = false;
  d.contact_frames.assign(cap, Mat3::Identity());
  d.contact_diagonal.assign(cap, Mat3::Zero());
  d.contact_point_m.assign(cap, Vec3::Zero());
  d.contact_column_slot.assign(cap, -1);
  d.contact_match.assign(cap, -1);
  d.solver.Reserve(cap);
  d.contact_w.setZero(3 * cap, 3 * cap);
  d.contact_w_single.setZero(static_cast<Eigen::Index>(3 * cap) * (3 * cap));
  d.contact_q.setZero(3 * cap);
  d.contact_r.setZero(3 * cap);
  d.contact_u.setZero(3 * cap);
  d.contact_mu.setZero(cap);
  d.correction.setZero(6 * n);
  d.wall_load_point_m.clear();
  d.wall_load_point_m.reserve(static_cast<size_t>(cap) * (model.contact.projection_passes + 1));
  d.wall_load_force_n.clear();
  d.wall_load_force_n.reserve(static_cast<size_t>(cap) * (model.contact.projection_passes + 1));
  d.previous_wall_load_point_m.clear();
  d.previous_wall_load_point_m.reserve(d.wall_load_point_m.capacity());
  d.previous_wall_load_force_n.clear();
  d.previous_wall_load_force_n.reserve(d.wall_load_force_n.capacity());
  d.wall_indentation_max_m = 0.0;
  d.wall_candidates.assign(static_cast<size_t>(cm.element_count) * model.contact.max_triangles_per_segment, -1);
  d.wall_candidate_bound_m.assign(d.wall_candidates.size(), 0.0);
  d.wall_candidate_count.assign(cm.element_count, 0);
  d.wall_candidate_reach_m.assign(cm.element_count, 0.0);
  d.wall_candidate_x_m.assign(2 * static_cast<size_t>(cm.element_count), Vec3::Zero());
  d.wall_clearance_m.assign(cm.element_count, -std::numeric_limits<double>::infinity());
  d.wall_clearance_x_m.assign(2 * static_cast<size_t>(cm.element_count), Vec3::Zero());
  d.wall_nearest_triangle.assign(cm.element_count, -1);
  d.segment_moved_m.assign(cm.element_count, 0.0);
  d.previous_contacts.clear();
  d.previous_contacts.reserve(cap);
  d.previous_first_of_element.assign(cm.element_count, -1);
  d.previous_next_of_element.clear();
  d.previous_next_of_element.reserve(cap);
  d.previous_forces_n.clear();
  d.previous_forces_n.reserve(cap);
  d.contact_stats = ContactStepStats{};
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
