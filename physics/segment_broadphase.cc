#include "physics/segment_broadphase.h"

#include <algorithm>
#include <cstdint>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>

namespace coilsim::physics {

namespace {

// A collision object whose world box is set directly: a capsule's exact box
// (its end points' box grown by the radius) is cheaper to form and tighter
// than the box FCL derives from a capsule shape and a rotation (a rotated
// local box, up to the radius too wide on each side for a skew segment), and
// the tree reads nothing else of it (no narrow phase runs on it).
class BoxObject : public fcl::CollisionObjectd {
 public:
  explicit BoxObject(const std::shared_ptr<fcl::CollisionGeometryd>& shape) : fcl::CollisionObjectd(shape) {}
  void SetBox(const Vec3& lo, const Vec3& hi) {
    aabb.min_ = lo;
    aabb.max_ = hi;
  }
};

}  // namespace

struct SegmentBroadphase::Impl {
  std::shared_ptr<fcl::Sphered> shape;  // a placeholder: the boxes are set directly
  std::vector<std::unique_ptr<BoxObject>> objects;
  std::vector<uint8_t> shown;
  int active_count = 0;
  bool built = false;            // the trees hold their objects
  bool obstacles_moved = false;  // an obstacle's box changed since the obstacle tree's last update
  fcl::DynamicAABBTreeCollisionManagerd active;
  fcl::DynamicAABBTreeCollisionManagerd obstacles;
};

SegmentBroadphase::SegmentBroadphase() : impl_(std::make_unique<Impl>()) {}
SegmentBroadphase::~SegmentBroadphase() = default;
SegmentBroadphase::SegmentBroadphase(SegmentBroadphase&&) noexcept = default;
SegmentBroadphase& SegmentBroadphase::operator=(SegmentBroadphase&&) noexcept = default;

void SegmentBroadphase::Resize(int active_count, int obstacle_count) {
  impl_ = std::make_unique<Impl>();
  Impl& s = *impl_;
  s.shape = std::make_shared<fcl::Sphered>(1e-4);
  s.active_count = active_count;
  const int count = active_count + obstacle_count;
  s.objects.resize(count);
  s.shown.assign(count, 0);
  for (int i = 0; i < count; ++i) {
    s.objects[i] = std::make_unique<BoxObject>(s.shape);
    s.objects[i]->setUserData(reinterpret_cast<void*>(static_cast<intptr_t>(i)));
  }
}

void SegmentBroadphase::Set(int id, const Vec3& p, const Vec3& q, double radius_m, bool shown) {
  Impl& s = *impl_;
  s.objects[id]->SetBox(p.cwiseMin(q).array() - radius_m, p.cwiseMax(q).array() + radius_m);
  s.shown[id] = shown ? 1 : 0;
  if (id >= s.active_count) s.obstacles_moved = true;
}

namespace {

struct Collected {
  std::vector<std::pair<int, int>>* pairs;
  const uint8_t* shown;
};

bool CollectPair(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  const auto* out = static_cast<const Collected*>(data);
  const int i = static_cast<int>(reinterpret_cast<intptr_t>(a->getUserData()));
  const int j = static_cast<int>(reinterpret_cast<intptr_t>(b->getUserData()));
  if (out->shown[i] && out->shown[j]) out->pairs->emplace_back(std::min(i, j), std::max(i, j));
  return false;  // keep going
}

}  // namespace

void SegmentBroadphase::OverlappingPairs(std::vector<std::pair<int, int>>* pairs) {
  Impl& s = *impl_;
  if (!s.built) {
    // Built top-down on the boxes set since Resize (it allocates: the first
    // detection after a coil is loaded does).
    std::vector<fcl::CollisionObjectd*> active, obstacles;
    for (int i = 0; i < static_cast<int>(s.objects.size()); ++i) {
      (i < s.active_count ? active : obstacles).push_back(s.objects[i].get());
    }
    s.active.registerObjects(active);
    s.obstacles.registerObjects(obstacles);
    s.active.setup();
    s.obstacles.setup();
    s.built = true;
    s.obstacles_moved = false;
  }
  const size_t first = pairs->size();
  Collected out{pairs, s.shown.data()};
  // update() takes every object's box into its node, refits and balances.
  s.active.update();
  s.active.collide(&out, CollectPair);
  if (!s.obstacles.empty()) {
    if (s.obstacles_moved) {
      s.obstacles.update();
      s.obstacles_moved = false;
    }
    s.active.collide(&s.obstacles, &out, CollectPair);
  }
  std::sort(pairs->begin() + static_cast<std::ptrdiff_t>(first), pairs->end());
}

}  // namespace coilsim::physics
