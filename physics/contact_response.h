#pragma once
// Contact response and correction (paper section 3.2, eqs. 2-5).
//
// For each contact alpha, H_alpha maps the step's generalised increment dq
// to the relative displacement of its points in its frame [n t s]; with the
// linear shape functions of the element the contact point moves by
// (1 - xi) dx_a + xi dx_b (minus the same for the other segment of a
// self-contact). The coil's compliance in contact space (eq. 4) is
//   W_coil(alpha, beta) = H_alpha C H_beta^T,  C = (M/h^2 + D/h + K)^-1,
// the inverse of the very matrix the free motion factorised (held nodes have
// zero compliance), computed from its factors without forming C H^T
// (physics/contact_compliance.h). The wall adds (eq. 5)
//   W_wall(alpha, beta) = g(d_alpha_beta) / e  F_alpha F_beta^T
// between wall contacts (physics/wall.h). The free displacement is q_alpha =
// (gap, slip_t, slip_s) from the free motion. The Signorini-Coulomb problem is
// solved by block Gauss-Seidel (physics/contact_solver.h) in scaled units
// (lengths by d, forces by d / mean diag W, so its residual is meaningful),
// and the correction dq_c = C H^T f (one solve) is applied to positions
// and velocities.
//
// Departures: the contact normal and points are frozen at the free-motion
// configuration (one linearisation, as in the paper); W is dense, so the
// Gauss-Seidel sweep costs O(m^2) rather than BeamAdapter's O(N + m).
#include "physics/sim.h"

namespace coilsim::physics {

// The step's Signorini-Coulomb response on d.contacts (the main solve).
void ContactResponse(const SimModel& model, SimData* data);

// One projection pass: the normal problem only (W is m x m, scalar
// projected Gauss-Seidel from zero force), which removes
// what the single linearisation left of a penetration; its correction is
// scaled down, when needed, so that no node moves by more than
// `max_displacement_m` (m). Returns the largest node displacement applied (m).
// Where contacts press a segment from opposite sides (a coil squeezed between
// a detached coil and the wall), the normal problem is nearly singular and its
// forces large; a bound keeps such a pass from throwing the rest of the coil
// deep into the wall. step.cc passes no bound (bounding made deployments jam)
// and keeps the passes' best state instead.
double ProjectionPass(const SimModel& model, SimData* data, double max_displacement_m);

// The wall's displacement (m, >= 0, away from the lumen) at `point`, whose
// wall normal towards the lumen is `normal`, under this step's loads
// (data.wall_load_*): sum_b g(|point - p_b|) / e  normal . f_b (eq. 5).
double WallIndentation(const SimModel& model, const SimData& data, const Vec3& point, const Vec3& normal);

// An upper bound (m) of the wall's indentation anywhere along the segment
// (p, q), under this step's loads or the last step's, whichever is larger:
// sum_b g(distance from p_b to the segment) / e |f_b|. How deep behind the
// undeformed wall a segment may lie, for the reach of its wall candidates.
double WallIndentationBound(const SimModel& model, const SimData& data, const Vec3& p, const Vec3& q);

// After the correction: penetrations measured on the geometry again (wall:
// overlap with the wall displaced by its own indentation; self: overlap of
// the two capsules). Fills data->contact_stats' max_*_penetration_m.
void MeasurePenetration(const SimModel& model, SimData* data);

}  // namespace coilsim::physics
