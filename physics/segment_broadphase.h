#pragma once
// The coil-coil broad phase: FCL dynamic AABB trees over the capsules' exact
// boxes, one of the active coil's segments (updated each detection) and one
// of the detached coils' (fixed obstacles); physics/collision.h takes the
// overlapping pairs to the exact segment-segment test. Pairs of two
// obstacle segments are never formed (the two trees are collided, not the
// obstacles with themselves).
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

  // Sizes the trees for `active_count` segments of the active coil (ids 0 ..
  // active_count - 1) and `obstacle_count` of detached coils (the ids after
  // them), hidden until Set; the first OverlappingPairs builds the trees
  // (and allocates). Later calls allocate nothing, unless FCL rebalances a
  // tree top-down (when its height exceeds log2(leaves) + 10; its
  // incremental balancing at each update has kept it below in the runs
  // measured) or the pairs outgrow the reserve.
  void Resize(int active_count, int obstacle_count);
  // Places segment `id` as a capsule (p, q, radius), as its box (the ends'
  // box grown by the radius); `shown` = false (or ends that are not finite)
  // hides it. A hidden segment stays in its tree, its box parked far away,
  // so that showing it (a segment leaving the catheter) allocates nothing
  // (tests/physics/step_allocation_test.cc).
  void Set(int id, const Vec3& p, const Vec3& q, double radius_m, bool shown);
  // All pairs (i < j) of shown segments whose boxes overlap, but pairs of
  // two obstacle segments and of neighbouring active segments (j = i + 1:
  // they share a node), appended to `pairs` in increasing order (the order
  // does not depend on the trees' shape).
  void OverlappingPairs(std::vector<std::pair<int, int>>* pairs);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coilsim::physics
