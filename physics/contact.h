#pragma once
// Contacts found by collision detection and the parameters of the contact
// stages (paper section 3).
#include <cstdint>

#include "physics/contact_solver.h"
#include "physics/rotation.h"

namespace coilsim::physics {

enum class ContactKind : uint8_t {
  kWall,      // active coil against the vessel wall
  kSelf,      // two non-adjacent segments of the active coil
  kObstacle,  // active coil against a detached coil (held fixed)
  kCatheter,  // active coil against the catheter's shaft (SimModel::catheter_shaft)
};

struct Contact {
  ContactKind kind = ContactKind::kWall;
  int element = 0;          // segment of the active coil (nodes element, element + 1)
  double xi = 0.0;          // 1, position of the contact point along it (linear shape functions)
  int other_element = -1;   // kSelf: segment of the active coil; kObstacle: segment of `other_coil`
  double other_xi = 0.0;    // 1, position along the other segment (kCatheter: along the shaft's axis, 1 at the tip)
  int other_coil = -1;      // kObstacle: index of the detached coil
  int triangle = -1;        // kWall: closest wall triangle
  Vec3 normal = Vec3::UnitZ();    // 1, unit: a positive normal force moves `element` along it
  Vec3 tangent1 = Vec3::UnitX();  // 1, unit, completes the frame H = [n t s]
  Vec3 tangent2 = Vec3::UnitY();  // 1
  double gap_m = 0.0;       // m, surface gap at the free-motion configuration (< 0: overlap)
  Vec3 slip_m = Vec3::Zero();  // m, relative displacement of the contact points during the free motion
};

// How the main solve forms W (contact_response.cc): whole (H C H^T for
// every pair), or by parts (every diagonal block, and a block column only
// where the solver asks for it), or whichever its cost model expects to be
// cheaper (kAuto). The answer is the same to round-off.
enum class ComplianceForm { kAuto, kWhole, kByParts };

struct ContactParams {
  bool enabled = true;
  ComplianceForm compliance_form = ComplianceForm::kAuto;
  double alarm_distance_m = 50e-6;  // m, surfaces closer than this become contacts
  double wall_friction = 0.3;       // 1, Coulomb mu against the wall
  double self_friction = 0.2;       // 1, Coulomb mu between coil segments
  double catheter_friction = 0.2;   // 1, Coulomb mu against the catheter's shaft (SimModel::catheter_shaft)
  int max_contacts = 600;           // 1, storage is sized for this many (the closest are kept)
  int max_triangles_per_segment = 256;  // 1, wall candidates examined per segment (all within reach, in practice)
  // After the correction the contacts are detected again on the corrected
  // pose and, while some surface still overlaps by more than this, a
  // frictionless normal correction with the same compliance is applied (at
  // most `projection_passes` times). 0 passes is the paper's single solve.
  double projection_tolerance_m = 1e-6;  // m
  int projection_passes = 60;
  // The passes also end when this many in a row have not reduced the overlap
  // below the best they reached: the step then jams (and is taken again in
  // sub-steps, below). In the five-coil embolization, 102 of 141 jammed
  // steps had reached their best within the first 5 passes and wandered for
  // the remaining 55 (up to 4 mm deep), at about 10 to 20 ms a pass; of the
  // steps that went through after more than 10 passes, 22 of 440 had a run of
  // more than 10 that did not improve.
  int projection_stall_passes = 10;
  // Focused rounds in the passes' sweeps (ContactSolverParams::focus_rounds;
  // the other focus settings are the main solve's). A pass's local solve is
  // scalar, one column update of m entries, so that choosing a round's
  // contacts cost about as much as the round: at 90 mm of the sphere-3d
  // deployment (150 contacts, 40 in a pass) the choice took 0.35 ms of the
  // passes' 0.65 ms of sweeps a step. Without them, over the thirteen
  // first-coil runs, pooled p99 8.2 -> 6.7 ms and the shipped run's 11.8 ->
  // 4.1 ms; the five-coil embolization goes in whole either way, within
  // 1 um (docs/BENCHMARKS.md, fourteenth day).
  int pass_focus_rounds = 0;
  // The main solve's sweeps read W (whole form) held in single precision:
  // half the bytes of W, whose reading bounds a sweep once W outgrows the
  // core's cache (3m x 3m doubles are 1.2 MB at 130 contacts). W in single
  // precision is within 6e-8 of its largest entries; the products are taken
  // in double (docs/BENCHMARKS.md, fifteenth day).
  bool single_precision_w = true;
  // A step whose passes leave an overlap above this jams (taken again in
  // sub-steps; kJammed if one of them jams too): the penetration budget (2 %
  // of a 10 coil's diameter).
  double jam_overlap_m = 5e-6;  // m
  // After a jam the feed holds (no further push; pulling back is allowed)
  // this long, so that the coil relaxes before it is pushed again.
  double jam_hold_s = 0.02;  // s
  // A step that jams is taken again, from the state before it, as this many
  // sub-steps of h / n (1: it is not). In a dense pack the free motion can
  // spring the coil back by 0.6 mm in a 1 ms step, through the wires it
  // rests on, where the frames frozen at the free motion no longer hold and
  // the passes cannot recover (traced); over a tenth of the step they do. In
  // the five-coil embolization every step that jammed went through in 10
  // sub-steps (199 in docs/BENCHMARKS.md's run; before stalled passes ended
  // early, 122 of 123; with 4 sub-steps, 85 of the first 93).
  int jam_substeps = 10;
  // Gauss-Seidel stopping test in scaled units (lengths in wire diameters):
  // 1e-3 d is 0.25 um for a 10 coil, 4 times below the projection tolerance
  // and 20 times below the 5 um penetration budget; warm-started from the
  // last step. Below it, where parallel turns press on each other with
  // nearly redundant contacts, the residual crawls while the force is
  // redistributed among them: at 1e-4 a whole sphere-3d deployment spent 4
  // times the solve time and 575 of its steps stopped at 500 sweeps
  // unconverged, for a CESR within the spread of round-off-level changes
  // (docs/BENCHMARKS.md).
  ContactSolverParams solver{1e-3, 500, false, 8};  // sweeps with 8 focused rounds, not accelerated (ContactSolverParams)
};

}  // namespace coilsim::physics
