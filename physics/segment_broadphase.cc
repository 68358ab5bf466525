#include "physics/segment_broadphase.h"

#include <algorithm>
#include <cmath>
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
  // The pairs' counting sort: a count per segment and a copy of the pairs.
  std::vector<int> count;
  std::vector<std::pair<int, int>> sorted;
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

namespace {

// A hidden segment's box: a point of its own, 1 km away and 1 cm from every
// other hidden segment's, so that it overlaps no box of a coil nor another
// hidden segment's.
void Park(BoxObject* object, int id) {
  const Vec3 far(1e3 + 1e-2 * id, 1e3, 1e3);  // m
  object->SetBox(far, far);
}

}  // namespace

void SegmentBroadphase::Resize(int active_count, int obstacle_count) {
  impl_ = std::make_unique<Impl>();
  Impl& s = *impl_;
  s.shape = std::make_shared<fcl::Sphered>(1e-4);
  s.active_count = active_count;
  const int count = active_count + obstacle_count;
  s.objects.resize(count);
  s.shown.assign(count, 0);
  s.count.assign(count + 1, 0);
  s.sorted.reserve(64 * static_cast<size_t>(count) + 64);  // as the caller's list (sim.cc)
  for (int i = 0; i < count; ++i) {
    s.objects[i] = std::make_unique<BoxObject>(s.shape);
    s.objects[i]->setUserData(reinterpret_cast<void*>(static_cast<intptr_t>(i)));
    Park(s.objects[i].get(), i);
  }
}

void SegmentBroadphase::Set(int id, const Vec3& p, const Vec3& q, double radius_m, bool shown) {
  Impl& s = *impl_;
  BoxObject* object = s.objects[id].get();
  // A box with a NaN would overlap every box (FCL's test is on > and <):
  // a segment whose ends are not finite is hidden.
  shown = shown && p.allFinite() && q.allFinite() && std::isfinite(radius_m);
  if (shown) {
    object->SetBox(p.cwiseMin(q).array() - radius_m, p.cwiseMax(q).array() + radius_m);
  } else {
    Park(object, id);
  }
  const bool was_shown = s.shown[id] != 0;
  s.shown[id] = shown ? 1 : 0;
  if (id >= s.active_count) s.obstacles_moved = true;
  // A segment shown or hidden moves far: its leaf is taken out and put back
  // where its new box fits best (FCL reuses the freed node: no allocation),
  // as registering it there would (the whole update() refits the tree and
  // moves only a few leaves to balance it).
  if (s.built && was_shown != shown) (id < s.active_count ? s.active : s.obstacles).update(object);
}

namespace {

struct Collected {
  std::vector<std::pair<int, int>>* pairs;
  int active_count;
};

bool CollectPair(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  const auto* out = static_cast<const Collected*>(data);
  const int x = static_cast<int>(reinterpret_cast<intptr_t>(a->getUserData()));
  const int y = static_cast<int>(reinterpret_cast<intptr_t>(b->getUserData()));
  const int i = std::min(x, y), j = std::max(x, y);
  if (j < out->active_count && j - i < 2) return false;  // neighbours along the active coil share a node
  out->pairs->emplace_back(i, j);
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
  Collected out{pairs, s.active_count};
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
  // In increasing order, whatever the trees' shape: the contacts, and so the
  // sweeps, follow the coil. Two stable counting passes, by j then by i
  // (O(pairs + segments); a comparison sort cost a few per cent of a step).
  const size_t n = pairs->size() - first;
  if (n > 1) {
    s.sorted.resize(n);  // within its capacity unless the caller's list grew past it too
    std::pair<int, int>* in = pairs->data() + first;
    auto pass = [&](const std::pair<int, int>* from, std::pair<int, int>* to, bool by_first) {
      std::fill(s.count.begin(), s.count.end(), 0);
      for (size_t k = 0; k < n; ++k) ++s.count[(by_first ? from[k].first : from[k].second) + 1];
      for (size_t k = 1; k < s.count.size(); ++k) s.count[k] += s.count[k - 1];
      for (size_t k = 0; k < n; ++k) to[s.count[by_first ? from[k].first : from[k].second]++] = from[k];
    };
    pass(in, s.sorted.data(), false);
    pass(s.sorted.data(), in, true);
  }
}

}  // namespace coilsim::physics
