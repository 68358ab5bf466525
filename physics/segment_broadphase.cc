#include "physics/segment_broadphase.h"

#include <algorithm>
#include <cstdint>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision_object.h>

namespace coilsim::physics {

struct SegmentBroadphase::Impl {
  std::vector<std::shared_ptr<fcl::Capsuled>> shapes;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<uint8_t> registered;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  bool dirty = true;
};

SegmentBroadphase::SegmentBroadphase() : impl_(std::make_unique<Impl>()) {}
SegmentBroadphase::~SegmentBroadphase() = default;
SegmentBroadphase::SegmentBroadphase(SegmentBroadphase&&) noexcept = default;
SegmentBroadphase& SegmentBroadphase::operator=(SegmentBroadphase&&) noexcept = default;

void SegmentBroadphase::Resize(int count) {
  impl_ = std::make_unique<Impl>();
  impl_->shapes.resize(count);
  impl_->objects.resize(count);
  impl_->registered.assign(count, 0);
  for (int i = 0; i < count; ++i) {
    impl_->shapes[i] = std::make_shared<fcl::Capsuled>(1e-4, 1e-4);
    impl_->objects[i] = std::make_unique<fcl::CollisionObjectd>(impl_->shapes[i], fcl::Transform3d::Identity());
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
  const Vec3 axis = q - p;
  const double length = std::max(axis.norm(), 1e-12);
  s.shapes[id]->radius = radius_m;
  s.shapes[id]->lz = length;
  s.shapes[id]->computeLocalAABB();
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), axis / length).toRotationMatrix();
  pose.translation() = 0.5 * (p + q);
  s.objects[id]->setTransform(pose);
  s.objects[id]->computeAABB();
  if (!s.registered[id]) {
    s.manager.registerObject(s.objects[id].get());
    s.registered[id] = 1;
    s.dirty = true;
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
  if (s.dirty) {
    s.manager.setup();
    s.dirty = false;
  } else {
    s.manager.update();
  }
  s.manager.collide(pairs, CollectPair);
}

}  // namespace coilsim::physics
