#pragma once
// The micro-catheter: a straight tube ending at a tip pose T. The part of the
// coil not yet deployed is held straight on the catheter axis behind the tip.
// Arc length s runs from the coil's distal end (node 0, which leaves first) to
// its proximal end (node N, held by the pusher until detached). A node with
// s_i >= s_deployed is inside: it sits at p_T + (s_deployed - s_i) z_T with
// its frame d3 = -z_T (the wire runs back into the tube), rolled by the
// catheter's roll angle about the axis.
#include "physics/rotation.h"

namespace coilsim::physics {

struct CatheterPose {
  Vec3 tip_position_m = Vec3::Zero();      // m, tip position in W
  Quat tip_orientation = Quat::Identity();  // 1, tip frame to W; local z points out of the tip
};

// The catheter's shaft as an obstacle for the deployed coil: a rigid
// cylinder of radius `outer_radius_m` about the axis, from the tip back over
// `length_m`, open at the tip (the coil leaves through the mouth; its end face
// is no obstacle). It stands where the tip pose puts it at the end of each
// step; its motion within the step is not in the contacts' slip (friction
// acts on the coil's own motion). Off by default (SimModel::catheter_shaft).
struct CatheterShaft {
  bool obstacle = false;
  double outer_radius_m = 0.285e-3;  // m, a 1.7 F (0.57 mm) distal shaft, the size of a 10-system microcatheter's
  double length_m = 10e-3;           // m, of the shaft behind the tip
};

struct CatheterState {
  CatheterPose pose;
  double roll_rad = 0.0;           // rad, rotation of the held coil about the axis
  double deployed_length_m = 0.0;  // m, coil arc length outside the tip
};

Vec3 CatheterAxis(const CatheterPose& pose);
// Position of the coil point of arc length s held in the catheter.
Vec3 HeldPosition(const CatheterState& c, double arc_m);
// Material frame of a coil node held in the catheter.
Quat HeldFrame(const CatheterState& c);

// Closest approach of the segment p-q (a capsule of radius `radius_m`) to the
// catheter's shaft where `catheter` stands: the surface gap (m, < 0: overlap),
// the segment's parameter there and the shaft's (1 at the tip), the unit
// normal from the shaft's axis to the segment. Only the part of the segment
// behind the mouth's plane is measured (the open end is no obstacle).
// `found` is false where the segment lies wholly in front of the mouth, where
// an end of it lies in the lumen at the mouth (no more than `mouth_m` behind
// it, within outer radius - 2 radius_m of the axis: the wire coming out), or
// beyond `reach_m` of the surface.
struct ShaftProximity {
  bool found = false;
  double gap_m = 0.0;
  double s = 0.0, t = 0.0;
  Vec3 normal = Vec3::UnitX();
};
ShaftProximity CatheterShaftGap(const CatheterShaft& shaft, const CatheterPose& catheter, const Vec3& p,
                                const Vec3& q, double radius_m, double reach_m, double mouth_m);

}  // namespace coilsim::physics
