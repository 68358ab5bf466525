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
  std::vector<uint8_t> registered;
  fcl::DynamicAABBTreeCollisionManagerd manager;
};

SegmentBroadphase::SegmentBroadphase() : impl_(std::make_unique<Impl>()) {}
SegmentBroadphase::~SegmentBroadphase() = default;
SegmentBroadphase::SegmentBroadphase(SegmentBroadphase&&) noexcept = default;
SegmentBroadphase& SegmentBroadphase::operator=(SegmentBroadphase&&) noexcept = default;

void SegmentBroadphase::Resize(int count) {
  impl_ = std::make_unique<Impl>();
  impl_->shape = std::make_shared<fcl::Sphered>(1e-4);
  impl_->objects.resize(count);
  impl_->registered.assign(count, 0);
  for (int i = 0; i < count; ++i) {
    impl_->objects[i] = std::make_unique<BoxObject>(impl_->shape);
    impl_->objects[i]->setUserData(reinterpret_cast<void*>(static_cast<intptr_t>(i)));
  }
}

void SegmentBroadphase::Set(int id, const Vec3& p, const Vec3& q, double radius_m, bool active) {
  Impl& s = *impl_;
  if (!active) {
    if (s.registered[id]) {
      s.manager.unregisterObject(s.objects[id].get());
      s.registered[id] = 0;
    }
    return;
  }
  s.objects[id]->SetBox(p.cwiseMin(q).array() - radius_m, p.cwiseMax(q).array() + radius_m);
  if (!s.registered[id]) {
    s.manager.registerObject(s.objects[id].get());
    s.registered[id] = 1;
  }
}

namespace {

bool CollectPair(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* pairs = static_cast<std::vector<std::pair<int, int>>*>(data);
  const int i = static_cast<int>(reinterpret_cast<intptr_t>(a->getUserData()));
  const int j = static_cast<int>(reinterpret_cast<intptr_t>(b->getUserData()));
  pairs->emplace_back(std::min(i, j), std::max(i, j));
  return false;  // keep going
}

}  // namespace

void SegmentBroadphase::OverlappingPairs(std::vector<std::pair<int, int>>* pairs) {
  Impl& s = *impl_;
  // update() takes every object's box into its node, refits and balances.
  // (setup() alone, once called, does nothing more: it left the other boxes
  // where the last detection put them in a step where a segment was shown.)
  s.manager.update();
  s.manager.collide(pairs, CollectPair);
}

}  // namespace coilsim::physics
