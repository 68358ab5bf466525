#pragma once
// Collision detection (paper section 3.2, after the free motion): the coil's
// segments are capsules of radius d/2. Wall contacts: the wall's triangle grid
// (physics/wall_grid.h) gives the triangles within reach of each segment (the
// alarm distance, its free displacement and the wall's indentation), and the
// exact closest points of segment and triangle (physics/geometry.h) give the
// contact. Coil-coil contacts: the broad phase (physics/segment_broadphase.h) gives
// the close pairs (adjacent segments excluded), then the exact closest points
// of the two segments (both ends of the overlap for nearly parallel ones). Each
// contact carries its point along the beam (linear shape functions, those of
// the element), its frame [n t s], its free-motion gap and the free-motion
// slip of its points.
#include <vector>

#include "physics/catheter.h"
#include "physics/contact.h"
#include "physics/segment_broadphase.h"
#include "physics/wall_proximity.h"

namespace coilsim::physics {

struct SimModel;
struct CoilPose;
struct SimData;

// Fills data->contacts from the active coil's current pose, with normals and
// closest points taken on `reference` (the start of the step for the main
// pass; the current pose itself for a projection pass).
// Contacts whose free gap exceeds `max_gap_m` are not kept (the alarm
// distance for the main pass; the overlap tolerance for a projection pass).
// Each segment's wall candidates (data->wall_candidates) are taken again
// wherever they are still complete: the segment moved by D since they were
// gathered within reach R, so every triangle within R - D of it is among them
// (a candidate list that hit max_triangles_per_segment is never reused).
// A list whose nearest triangle (and, where the axis reaches the wall, every
// sample's) lies within R - D gives what a fresh list gives. Where it finds
// nothing that near, kRecord (the main detection) still takes it while R - D
// covers d/2 + the alarm distance + the free displacement + the wall's
// indentation, and kReuse (a projection pass) while R - D covers d/2 +
// max_gap_m. Otherwise the candidates are gathered anew, a little farther
// than needed, and kept for the next passes and steps.
enum class CandidateMode { kRecord, kReuse };
void DetectCollisions(const SimModel& model, const CoilPose& reference, double max_gap_m, SimData* data,
                      CandidateMode mode = CandidateMode::kRecord);

// Signed gap (m) between the surface of segment `element` of the active coil
// and the wall near it (largest overlap among the candidate triangles); used
// to measure penetration after the correction. +inf when nothing is near.
// At most `max_triangles` candidates are examined (0: the model's
// max_triangles_per_segment), those within `reach_m` of the axis (0: radius
// plus the alarm distance). `with_indentation`: against the wall displaced by
// this step's loads (WallIndentation) at the segment's deepest point.
double WallGap(const SimModel& model, SimData* data, int element, int max_triangles = 0, double reach_m = 0.0,
               bool with_indentation = false);

// Independent check of a pose (not part of the step): the largest wall and
// coil-coil overlaps (m, >= 0) over every free segment of the active coil and
// every non-adjacent pair of its free segments (and against detached coils
// and the catheter's shaft, CatheterShaftGap in physics/catheter.h),
// whether or not they were contacts. The wall is taken displaced by this
// step's loads (WallIndentation).
struct PenetrationSurvey {
  double max_wall_penetration_m = 0.0;
  double max_self_penetration_m = 0.0;
  double max_catheter_penetration_m = 0.0;  // against the shaft, when it is an obstacle
  int worst_wall_element = -1;
};
PenetrationSurvey SurveyPenetration(const SimModel& model, SimData* data);

// How far behind the mouth a wire end on the axis counts as coming out (m):
// a wire diameter, or the farthest a node released in a step can stand
// there at its start (the push speed's limit times h), whichever is larger.
double CatheterMouthDepth(const SimModel& model, double radius_m);

}  // namespace coilsim::physics
