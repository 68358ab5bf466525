#pragma once
// Model / data / input of a coil deployment (see ../shared/STYLE.md):
//   SimModel  immutable, compiled once from a case: the coil sequence, time step, gravity;
//   SimData   mutable, sized once: node states, catheter state, workspace, statistics;
//   StepInput filled by the caller (server) before each step: push/pull, rotation, tip pose.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <memory>
#include <utility>

#include "physics/block_tridiagonal.h"
#include "physics/catheter.h"
#include "physics/chain_assembly.h"
#include "physics/coil_model.h"
#include "physics/collision.h"
#include "physics/contact.h"
#include "physics/contact_compliance.h"
#include "physics/contact_solver.h"
#include "physics/wall.h"

namespace coilsim::physics {

struct SimModel {
  std::vector<CoilModel> coils;                  // the case's coil sequence, deployed in order
  double time_step_s = 1e-3;                     // s, h
  Vec3 gravity_m_per_s2 = Vec3::Zero();          // m/s^2, in W
  double max_push_speed_m_per_s = 0.05;          // m/s, limit of |push speed|
  double max_rotation_rate_rad_per_s = 2.0 * M_PI;  // rad/s, limit of |rotation rate|
  std::shared_ptr<const WallModel> wall;         // null: free space
  ContactParams contact;
  CatheterShaft catheter_shaft;                  // the shaft as an obstacle (off by default)
};

enum class FeedMode { kSpeed, kTargetLength };

struct StepInput {
  FeedMode feed = FeedMode::kSpeed;
  double push_speed_m_per_s = 0.0;        // m/s, > 0 pushes the coil out, < 0 pulls it back
  double target_length_m = 0.0;           // m, deployed length to reach (FeedMode::kTargetLength)
  double rotation_rate_rad_per_s = 0.0;   // rad/s, about the catheter axis
  CatheterPose tip_pose;                  // catheter tip pose at the end of the step
};

struct CoilData {
  CoilPose pose;                  // node positions (m) and frames
  std::vector<Vec3> v_m_per_s;    // m/s, node velocities in W
  std::vector<Vec3> w_rad_per_s;  // rad/s, node angular velocities in W
  std::vector<uint8_t> held;      // 1 where the node is held in the catheter
  bool detached = false;          // released from the pusher
};

// kJammed: the projection passes could not bring the overlap under
// ContactParams::jam_overlap_m, at h nor in the sub-steps it was taken again
// in; the step ends at the state before the sub-step that jammed (the coil
// cannot move that way without crossing the wall or another coil), with the
// catheter's feed as it was there.
enum class StepStatus { kOk, kFactorizationFailed, kNonFinite, kJammed };

struct StepStats {
  double elastic_energy_j = 0.0;  // J, at the start of the step
  int free_nodes = 0;             // 1
  int line_search_halvings = 0;   // 1, times the free-motion increment was halved this step
  int substeps = 0;               // 1, sub-steps the step was taken again in after it jammed (0: none)
  bool contact_overflow = false;  // an attempt of the step found more contacts than storage (deepest kept)
  StepStatus status = StepStatus::kOk;
};

struct ContactStepStats {
  int count = 0;                  // 1, contacts in the step
  int wall = 0, self = 0, obstacle = 0, catheter = 0;
  int iterations = 0;             // 1, Gauss-Seidel sweeps
  double residual = 0.0;          // 1, natural-map residual (scaled problem)
  ContactSolverStatus solver_status = ContactSolverStatus::kConverged;
  int sticking = 0, sliding = 0;  // 1, contacts in each state at the solution
  double max_wall_indentation_m = 0.0;  // m, largest wall displacement (W_wall f)_n
  double max_wall_penetration_m = 0.0;  // m, after the correction (MeasurePenetration)
  double max_self_penetration_m = 0.0;  // m, after the correction
  double max_catheter_penetration_m = 0.0;  // m, after the correction (SimModel::catheter_shaft)
  int worst_wall_element = -1;          // 1, the segment with the largest wall penetration (-1: none)
  int projection_passes = 0;            // 1, frictionless passes applied after the main solve
  int w_columns = 0;                    // 1, block columns of W the main solve formed (all m when W is formed whole)
  double max_overlap_after_passes_m = 0.0;  // m, largest overlap (wall or coil) the last check found
};

// Wall-clock time of the step's stages (s), for profiling (steady clock; a
// few clock reads per step), summed over its sub-steps when it was taken
// again. The projection passes' detection and response are counted in
// `passes_s`, not in the other fields.
struct StepTimings {
  double free_motion_s = 0.0;  // s, assembly, factorisation, solve, line search
  double detection_s = 0.0;    // s, the main collision detection
  double compliance_s = 0.0;   // s, W = H C H^T from the factors (+ wall), main response
  double solve_s = 0.0;        // s, Gauss-Seidel, main response
  double correction_s = 0.0;   // s, applying C H^T f and the wall indentation, main response
  double passes_s = 0.0;       // s, the projection passes (detection and response)
};

struct SimCounters {
  // The first four and rejected_passes / line_searches count attempts: a
  // step taken again in sub-steps adds those of its first attempt and of
  // each sub-step. The others count each step once (Step).
  int64_t factorization_failures = 0;  // attempts whose tangent was not positive definite
  int64_t non_finite_states = 0;       // attempts that produced NaN or infinity
  int64_t recoveries = 0;              // failed attempts undone (last good state restored)
  int64_t jammed_steps = 0;            // steps that jammed in their sub-steps too (StepStatus::kJammed)
  int64_t substepped_steps = 0;        // steps that jammed and were taken again in sub-steps (ContactParams::jam_substeps)
  int64_t rejected_passes = 0;         // attempts whose last projection passes were discarded for an earlier, better state
  int64_t line_searches = 0;           // attempts whose increment had to be shortened
  int64_t contact_not_converged = 0;   // steps whose contact solve stopped at max iterations
  int64_t contact_overflows = 0;       // steps with more contacts than storage (deepest kept)
  int64_t stick_contact_steps = 0;     // sum over steps of the main solve's contacts sticking (the timeline's column)
  int64_t slip_contact_steps = 0;      // sum over steps of the main solve's contacts sliding
};

struct SimData {
  double time_s = 0.0;      // s
  int64_t step = 0;         // 1, steps taken
  double substep_s = 0.0;   // s, length of the step being taken: SimModel::time_step_s, or a fraction of it while a jammed step is taken again (step.cc)
  int feed_hold_steps = 0;  // 1, steps left in which the feed does not push further (after a jam)
  int active_coil = 0;      // index into SimModel::coils
  CatheterState catheter;   // at the end of the last step
  std::vector<CoilData> coils;  // one per coil of the sequence
  StepStats stats;
  ContactStepStats contact_stats;
  StepTimings timings;
  SimCounters counters;

  // Workspace, sized once by MakeSimData.
  BlockTridiagonal system;
  BlockTridiagonal system_unconstrained;  // the step's matrix before the held-node rows are set (the blocks of the line search's nodes, potential_node)
  CoilPose trial_pose;      // line-search workspace
  Eigen::VectorXd trial_dq; // line-search workspace
  std::vector<Mat3> node_inertia_world_kg_m2;  // kg m^2, each node's inertia in W at the start of the step
  std::vector<uint8_t> potential_node;          // 1 where the line search's potential takes the node (FreeMotion)
  Eigen::VectorXd force;    // generalised internal force (6 (N + 1))
  Eigen::VectorXd rhs;      // right-hand side, then the solution dq
  CoilData last_good;       // the active coil before the step (for recovery)
  CoilData pass_best;       // the active coil at the best state the projection passes reached (step.cc)
  CatheterState last_good_catheter;
  std::vector<Vec3> target_x_m;  // m, held node targets at the end of the step
  std::vector<Quat> target_q;

  // Contact workspace, sized once per coil by LoadCoil.
  std::vector<Contact> contacts;
  int contact_overflow = 0;
  std::vector<int> candidate_triangles;
  std::vector<double> candidate_bounds_m;  // m, a lower bound of each one's distance (WallGrid::LowerBound)
  std::vector<std::pair<int, int>> pairs;
  // The main detection's broad-phase pairs, with each active segment's box
  // there: its nodes (m, 2k and 2k + 1), how far it was grown (m, -1: the
  // segment was hidden). A pass whose boxes all lie within those takes the
  // pairs again (collision.cc); none are kept while `main_pairs_valid` is false.
  std::vector<std::pair<int, int>> main_pairs;
  std::vector<Vec3> main_pair_x_m;
  std::vector<double> main_pair_grow_m;
  bool main_pairs_valid = false;
  std::vector<std::pair<int, int>> obstacle_segments;  // (coil, element) of detached coils
  WallQuery wall_query;
  SegmentBroadphase broadphase;
  ContactSpaceCompliance compliance;   // W = H C H^T from the factorised system (physics/contact_compliance.h)
  bool compliance_current = false;     // compliance updated for the last factorisation (FreeMotion clears it)
  std::vector<Mat3> contact_frames;    // rows n, t, s of each contact's frame
  std::vector<Mat3> contact_diagonal;  // W_cc of each contact, scaled (W formed by parts, contact_response.cc)
  std::vector<Vec3> contact_point_m;   // m, each wall contact's point on the coil (the wall's blocks of W)
  std::vector<int> contact_column_slot;  // where contact c's block column of W is kept, -1: not formed
  std::vector<int> contact_match;        // contact c's index in previous_contacts (warm start), -1: none
  // The contact solves' scratch (cap contacts): the main solve's, and the
  // projection passes' focused rounds (their changes and choices).
  ContactSolverWorkspace solver;
  Eigen::MatrixXd contact_w;           // 3 max x 3 max
  Eigen::VectorXf contact_w_single;    // (3 max)^2: the main solve's W in single precision, 3m x 3m packed
  Eigen::VectorXd contact_q, contact_r, contact_u, contact_mu, correction;
  // The loads the coil put on the wall this step (main solve and passes):
  // the contact points (m) and the forces the coil received there (N). The
  // wall's displacement anywhere follows from them (WallIndentation,
  // physics/contact_response.h), so a later pass or check measures a gap
  // against the wall where it was pushed, wherever along the coil it looks.
  std::vector<Vec3> wall_load_point_m;
  std::vector<Vec3> wall_load_force_n;
  std::vector<Vec3> previous_wall_load_point_m;  // m, the last step's loads (how deep the wall still is)
  std::vector<Vec3> previous_wall_load_force_n;  // N
  double wall_indentation_max_m = 0.0;           // m, largest indentation at a load point this step
  // Each segment's wall candidates, taken again by later detections while
  // still complete (collision.h): per segment, max_triangles_per_segment
  // slots, how many are used, the reach they were gathered with (m, 0: none
  // gathered), and the segment's ends where they were gathered
  // (wall_candidate_x_m[2k], [2k + 1], m); with each
  // candidate the lower bound of its distance there (m).
  std::vector<int> wall_candidates;
  std::vector<double> wall_candidate_bound_m;
  std::vector<int> wall_candidate_count;
  std::vector<double> wall_candidate_reach_m;
  std::vector<Vec3> wall_candidate_x_m;
  // A lower bound of each segment's surface gap to the undeformed wall (m),
  // measured with its nodes at wall_clearance_x_m[2k], [2k + 1] (m); -inf:
  // not measured. The distance to the wall is 1-Lipschitz, so a segment
  // whose nodes moved by D since has a gap of at least clearance - D, and is
  // not examined again while that exceeds what a detection keeps.
  std::vector<double> wall_clearance_m;
  std::vector<Vec3> wall_clearance_x_m;
  // Per segment, its nearest triangle when last measured (-1: none), the
  // first one its next search measures.
  std::vector<int> wall_nearest_triangle;
  // m, per segment of the active coil: the larger displacement of its two
  // nodes from the detection's reference pose (collision.cc, each detection).
  std::vector<double> segment_moved_m;
  std::vector<Contact> previous_contacts;       // last step's contacts, for the warm start
  std::vector<Vec3> previous_forces_n;          // N, their forces in W (on `element`)
  // previous_contacts chained by element (contact_response.cc): the first of
  // each element's, and each one's next of the same element (-1: none).
  std::vector<int> previous_first_of_element, previous_next_of_element;
};

// Validates and sizes `data` for `model`, the coil held in the catheter at `tip`.
bool MakeSimData(const SimModel& model, const CatheterPose& tip, SimData* data, std::string* error);

// Places coil `index` in the catheter (nothing deployed) and makes it active.
void LoadCoil(const SimModel& model, int index, SimData* data);

// Total energy of the active coil (elastic + kinetic), J.
double ActiveCoilEnergy(const SimModel& model, const SimData& data);

}  // namespace coilsim::physics
