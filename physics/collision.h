#pragma once
// Collision detection (paper section 3.2, after the free motion): the coil's
// segments are capsules of radius d/2. Wall contacts: FCL's OBBRSS hierarchy
// of the wall mesh gives the triangles within the alarm distance of each
// segment (a capsule inflated by it), and the exact closest points of segment
// and triangle (physics/geometry.h) give the contact. Coil-coil contacts: an
// FCL dynamic AABB tree over the segments gives the close pairs (adjacent
// segments excluded), then the exact closest points of the two segments. Each
// contact carries its point along the beam (linear shape functions, those of
// the element), its frame [n t s], its free-motion gap and the free-motion
// slip of its points.
#include <memory>
#include <vector>

#include "physics/contact.h"

namespace coilsim::physics {

struct SimModel;
struct CoilPose;
struct SimData;

// Reusable broad-phase state for coil-coil pairs (allocated by LoadCoil).
class SegmentBroadphase {
 public:
  SegmentBroadphase();
  ~SegmentBroadphase();
  SegmentBroadphase(SegmentBroadphase&&) noexcept;
  SegmentBroadphase& operator=(SegmentBroadphase&&) noexcept;

  // Sizes the tree for `count` segments (outside the step).
  void Resize(int count);
  // Places segment `id` as a capsule (p, q, radius); `active` = false hides it.
  void Set(int id, const Vec3& p, const Vec3& q, double radius_m, bool active);
  // All pairs of active segments whose bounding boxes overlap, appended to `pairs`.
  void OverlappingPairs(std::vector<std::pair<int, int>>* pairs);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Fills data->contacts from the active coil's current pose, with normals and
// closest points taken on `reference` (the start of the step for the main
// pass; the current pose itself for a projection pass).
// Contacts whose free gap exceeds `max_gap_m` are not kept (the alarm
// distance for the main pass; the overlap tolerance for a projection pass).
void DetectCollisions(const SimModel& model, const CoilPose& reference, double max_gap_m, SimData* data);

// Signed gap (m) between the surface of segment `element` of the active coil
// and the wall near it (largest overlap among the candidate triangles); used
// to measure penetration after the correction. +inf when nothing is near.
double WallGap(const SimModel& model, SimData* data, int element);

}  // namespace coilsim::physics
