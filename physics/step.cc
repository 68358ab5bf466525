#include "physics/step.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "physics/contact_response.h"
#include "physics/free_motion.h"
#include "physics/stopwatch.h"

namespace coilsim::physics {

void AdvanceCatheter(const SimModel& model, const StepInput& input, SimData* data) {
  SimData& d = *data;
  const CoilModel& cm = model.coils[d.active_coil];
  CoilData& coil = d.coils[d.active_coil];
  const double h = d.substep_s;
  const double vmax = model.max_push_speed_m_per_s;
  CatheterState& c = d.catheter;

  if (!coil.detached) {
    double s = c.deployed_length_m;
    if (input.feed == FeedMode::kSpeed) {
      s += std::clamp(input.push_speed_m_per_s, -vmax, vmax) * h;
    } else {
      const double speed = input.push_speed_m_per_s != 0.0 ? std::min(std::abs(input.push_speed_m_per_s), vmax) : vmax;
      s += std::clamp(input.target_length_m - s, -speed * h, speed * h);
    }
    if (d.feed_hold_steps > 0) s = std::min(s, c.deployed_length_m);  // held after a jam
    c.deployed_length_m = std::clamp(s, 0.0, cm.length_m);
  }
  const double rmax = model.max_rotation_rate_rad_per_s;
  c.roll_rad += std::clamp(input.rotation_rate_rad_per_s, -rmax, rmax) * h;
  c.pose = input.tip_pose;
  c.pose.tip_orientation.normalize();

  const Quat frame = HeldFrame(c);
  // The round-off allowance keeps the proximal node (s = L) held at full deployment.
  const double release = c.deployed_length_m - 1e-12;
  for (int i = 0; i < cm.node_count; ++i) {
    coil.held[i] = !coil.detached && cm.arc_position_m[i] >= release;
    if (coil.held[i]) {
      d.target_x_m[i] = HeldPosition(c, cm.arc_position_m[i]);
      d.target_q[i] = frame;
    }
  }
}

namespace {

bool IsFinite(const CoilData& coil) {
  for (size_t i = 0; i < coil.pose.x_m.size(); ++i) {
    if (!coil.pose.x_m[i].allFinite() || !coil.pose.q[i].coeffs().allFinite() || !coil.v_m_per_s[i].allFinite() ||
        !coil.w_rad_per_s[i].allFinite()) {
      return false;
    }
  }
  return true;
}

}  // namespace

int FeedHoldSteps(const SimModel& model) {
  return std::max(1, static_cast<int>(std::lround(model.contact.jam_hold_s / model.time_step_s)));
}

const char* StepStatusName(StepStatus status) {
  switch (status) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kJammed: return "jammed";
    case StepStatus::kFactorizationFailed: return "factorization-failed";
    case StepStatus::kNonFinite: return "non-finite";
  }
  return "?";
}

namespace {

// One step of length d.substep_s from the active coil's state: the catheter,
// the free motion, the contacts and their passes. A step that fails is undone
// (the state before it restored, at rest); the caller counts jams.
StepStatus TakeStep(const SimModel& model, const StepInput& input, SimData* data) {
  SimData& d = *data;
  CoilData& coil = d.coils[d.active_coil];
  d.last_good = coil;  // same sizes every step: no allocation
  d.last_good_catheter = d.catheter;
  AdvanceCatheter(model, input, data);
  Stopwatch clock;
  StepStatus status = FreeMotion(model, data);
  d.timings.free_motion_s += clock.Lap();
  d.contact_stats = ContactStepStats{};
  if (status == StepStatus::kOk && model.contact.enabled) {
    d.wall_indentation_max_m = 0.0;
    d.previous_wall_load_point_m.swap(d.wall_load_point_m);  // buffers swapped: no allocation
    d.previous_wall_load_force_n.swap(d.wall_load_force_n);
    d.wall_load_point_m.clear();
    d.wall_load_force_n.clear();
    DetectCollisions(model, d.last_good.pose, model.contact.alarm_distance_m, data);
    d.timings.detection_s += clock.Lap();
    ContactResponse(model, data);
    clock.Lap();  // the response times its own parts
    const ContactStepStats main = d.contact_stats;
    // Projection passes on what the linearised correction left over: the
    // whole coil is checked again on the corrected pose (a pass can push a
    // segment that was clear into the wall); while something overlaps by more
    // than the tolerance, whatever is within the tolerance of touching takes
    // part in the next frictionless pass (what touches keeps touching: taking
    // only the overlaps would push their neighbours in, pass after pass).
    // The passes end at the best state they reached (the smallest overlap):
    // where contacts press a segment from opposite sides the normal problem
    // is nearly singular, and passes that throw the coil deeper (up to 1 mm
    // into the wall, seen in the five-coil embolization) are not kept.
    int passes = 0;
    int since_best = 0;  // passes in a row that did not improve on the best state
    double worst = 0.0;
    double best_worst = std::numeric_limits<double>::infinity();  // m, smallest overlap the passes reached
    size_t best_loads = 0;
    double best_indentation_m = 0.0;
    const double tolerance = model.contact.projection_tolerance_m;
    for (;;) {
      DetectCollisions(model, coil.pose, tolerance, data, CandidateMode::kReuse);
      worst = 0.0;
      for (const Contact& c : d.contacts) worst = std::max(worst, -c.gap_m);
      const bool improved = worst < best_worst;
      since_best = improved ? 0 : since_best + 1;
      const bool last = worst <= tolerance || passes >= model.contact.projection_passes ||
                        since_best >= model.contact.projection_stall_passes;
      if (improved) {
        best_worst = worst;
        if (last) break;  // the state is the best: nothing to keep aside
        d.pass_best = coil;  // same sizes: no allocation after the first pass
        best_loads = d.wall_load_point_m.size();
        best_indentation_m = d.wall_indentation_max_m;
      }
      if (last) break;
      ProjectionPass(model, data, std::numeric_limits<double>::infinity());
      ++passes;
    }
    if (worst > best_worst) {  // the last passes did not improve on the best state
      coil = d.pass_best;
      d.wall_load_point_m.resize(best_loads);
      d.wall_load_force_n.resize(best_loads);
      d.wall_indentation_max_m = best_indentation_m;
      ++d.counters.rejected_passes;
      worst = best_worst;
    }
    d.timings.passes_s += clock.Lap();
    // Report the main solve's statistics (stick / slip, iterations).
    d.contact_stats = main;
    d.contact_stats.projection_passes = passes;
    d.contact_stats.max_overlap_after_passes_m = worst;
    if (worst > model.contact.jam_overlap_m) status = StepStatus::kJammed;
    if (d.contact_overflow > 0) d.stats.contact_overflow = true;
  }
  if (status == StepStatus::kOk && !IsFinite(coil)) status = StepStatus::kNonFinite;
  if (status != StepStatus::kOk) {
    if (status == StepStatus::kFactorizationFailed) ++d.counters.factorization_failures;
    if (status == StepStatus::kNonFinite) ++d.counters.non_finite_states;
    if (status != StepStatus::kJammed) ++d.counters.recoveries;
    coil = d.last_good;
    d.catheter = d.last_good_catheter;
    // The wall as the last good step left it (copies within capacity).
    d.wall_load_point_m.assign(d.previous_wall_load_point_m.begin(), d.previous_wall_load_point_m.end());
    d.wall_load_force_n.assign(d.previous_wall_load_force_n.begin(), d.previous_wall_load_force_n.end());
    for (auto& v : coil.v_m_per_s) v.setZero();
    for (auto& w : coil.w_rad_per_s) w.setZero();
  }
  return status;
}

CatheterPose Between(const CatheterPose& a, const CatheterPose& b, double s) {
  CatheterPose p;
  p.tip_position_m = (1.0 - s) * a.tip_position_m + s * b.tip_position_m;
  p.tip_orientation = a.tip_orientation.slerp(s, b.tip_orientation);
  return p;
}

}  // namespace

StepStatus TakeSubsteps(const SimModel& model, const StepInput& input, int n, SimData* data) {
  SimData& d = *data;
  n = std::max(n, 1);
  const CatheterPose tip_before = d.catheter.pose;
  d.substep_s = model.time_step_s / n;
  StepInput part = input;
  StepStatus status = StepStatus::kOk;
  for (int i = 0; i < n; ++i) {
    part.tip_pose = Between(tip_before, input.tip_pose, static_cast<double>(i + 1) / n);
    status = TakeStep(model, part, data);
    if (status != StepStatus::kOk) break;
  }
  d.substep_s = model.time_step_s;
  return status;
}

void Step(const SimModel& model, const StepInput& input, SimData* data) {
  SimData& d = *data;
  d.timings = StepTimings{};
  d.stats.substeps = 0;
  d.stats.contact_overflow = false;
  d.substep_s = model.time_step_s;
  StepStatus status = TakeStep(model, input, data);
  const int n = model.contact.jam_substeps;
  if (status == StepStatus::kJammed && n > 1) {  // taken again from the state before it (TakeStep undid it)
    ++d.counters.substepped_steps;
    d.stats.substeps = n;
    status = TakeSubsteps(model, input, n, data);
  }
  if (d.feed_hold_steps > 0) --d.feed_hold_steps;
  if (status == StepStatus::kJammed) {
    ++d.counters.jammed_steps;
    d.feed_hold_steps = FeedHoldSteps(model);
  }
  // Once per step, from the contacts the step reports (its last sub-step
  // when it was taken again), so that the timeline's rows sum to them: a
  // failed attempt and each sub-step are not counted on their own.
  const ContactStepStats& cs = d.contact_stats;
  if (cs.count > 0 && cs.solver_status != ContactSolverStatus::kConverged) ++d.counters.contact_not_converged;
  if (d.stats.contact_overflow) ++d.counters.contact_overflows;
  d.counters.stick_contact_steps += cs.sticking;
  d.counters.slip_contact_steps += cs.sliding;
  d.stats.status = status;
  ++d.step;
  d.time_s = static_cast<double>(d.step) * model.time_step_s;  // no drift from summing h
}

}  // namespace coilsim::physics
