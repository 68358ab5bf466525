#pragma once
// The coil-coil broad phase: an FCL dynamic AABB tree over the capsules'
// exact boxes (the active coil's segments, then the detached coils' as fixed
// obstacles), updated each detection; physics/collision.h takes the
// overlapping pairs to the exact segment-segment test.
#include <memory>
#include <utility>
#include <vector>

#include "physics/rotation.h"

namespace coilsim::physics {

// Reusable broad-phase state for coil-coil pairs (allocated by LoadCoil).
class SegmentBroadphase {
 public:
  SegmentBroadphase();
  ~SegmentBroadphase();
  SegmentBroadphase(SegmentBroadphase&&) noexcept;
  SegmentBroadphase& operator=(SegmentBroadphase&&) noexcept;

  // Sizes the tree for `count` segments (outside the step).
  void Resize(int count);
  // Places segment `id` as a capsule (p, q, radius), as its box (the ends'
  // box grown by the radius); `active` = false hides it.
  // Showing a hidden segment registers it with the tree, which allocates
  // (FCL's node and table entry): a step where a segment leaves the
  // catheter does (tests/physics/step_allocation_test.cc).
  void Set(int id, const Vec3& p, const Vec3& q, double radius_m, bool active);
  // All pairs of active segments whose bounding boxes overlap, appended to `pairs`.
  void OverlappingPairs(std::vector<std::pair<int, int>>* pairs);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coilsim::physics
