// The coil-coil broad phase (physics/segment_broadphase.h) against brute
// force: the pairs it reports are exactly those whose capsule boxes overlap,
// after the tree is built, after every segment moved (the tree's update) and
// after segments were hidden and shown again, with no pair of two obstacle
// segments (detached coils') or of neighbours, in increasing order; and
// every pair of non-neighbouring capsules that truly touch (axis distance
// below the sum of radii, geometry.h) is among them.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "physics/geometry.h"
#include "physics/segment_broadphase.h"

namespace coilsim::physics {
namespace {

struct Capsule {
  Vec3 p, q;
  double radius_m;
  bool active;
};

// Segments from this index on are obstacles.
constexpr int kActiveCount = 160;

std::set<std::pair<int, int>> BruteBoxPairs(const std::vector<Capsule>& c) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < static_cast<int>(c.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(c.size()); ++j) {
      if (!c[i].active || !c[j].active) continue;
      if (i >= kActiveCount && j >= kActiveCount) continue;  // two obstacle segments
      if (j < kActiveCount && j == i + 1) continue;           // neighbours share a node
      const Vec3 lo_i = c[i].p.cwiseMin(c[i].q).array() - c[i].radius_m;
      const Vec3 hi_i = c[i].p.cwiseMax(c[i].q).array() + c[i].radius_m;
      const Vec3 lo_j = c[j].p.cwiseMin(c[j].q).array() - c[j].radius_m;
      const Vec3 hi_j = c[j].p.cwiseMax(c[j].q).array() + c[j].radius_m;
      if ((lo_i.array() <= hi_j.array()).all() && (lo_j.array() <= hi_i.array()).all()) out.insert({i, j});
    }
  }
  return out;
}

std::set<std::pair<int, int>> Reported(SegmentBroadphase* b, const std::vector<Capsule>& c) {
  for (int i = 0; i < static_cast<int>(c.size()); ++i) b->Set(i, c[i].p, c[i].q, c[i].radius_m, c[i].active);
  std::vector<std::pair<int, int>> pairs;
  b->OverlappingPairs(&pairs);
  std::set<std::pair<int, int>> out(pairs.begin(), pairs.end());
  EXPECT_EQ(out.size(), pairs.size()) << "a pair was reported twice";
  EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end())) << "the pairs are not in increasing order";
  for (const auto& [i, j] : pairs) EXPECT_LT(i, j);
  return out;
}

TEST(SegmentBroadphase, PairsAreTheOverlappingCapsuleBoxes) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int n = 240;
  std::vector<Capsule> c(n);
  // A random walk of 0.5 mm segments folded into a 3 mm box (a deployed
  // coil's segments, many crossing at every angle).
  Vec3 x = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    Vec3 step(unit(rng), unit(rng), unit(rng));
    step = 0.5e-3 * step.normalized();
    Vec3 y = x + step;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(y[k]) > 1.5e-3) y[k] = x[k] - step[k];  // reflect at the box
    }
    c[i] = {x, y, 0.127e-3 + 25e-6 * (0.5 + 0.5 * unit(rng)), i % 17 != 0};
    x = y;
  }
  SegmentBroadphase b;
  b.Resize(kActiveCount, n - kActiveCount);
  size_t touching = 0;
  for (int round = 0; round < 4; ++round) {
    const std::set<std::pair<int, int>> got = Reported(&b, c);
    const std::set<std::pair<int, int>> want = BruteBoxPairs(c);
    EXPECT_EQ(got, want) << "round " << round;
    EXPECT_GT(want.size(), 300u);  // the test is dense enough to mean something
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (!c[i].active || !c[j].active || i >= kActiveCount || j == i + 1) continue;
        if (ClosestSegmentSegment(c[i].p, c[i].q, c[j].p, c[j].q).distance < c[i].radius_m + c[j].radius_m) {
          ++touching;
          EXPECT_TRUE(got.count({i, j})) << "capsules " << i << " and " << j << " touch; the pair was missed";
        }
      }
    }
    // Every segment moves by up to 0.2 mm; the hidden set changes.
    for (int i = 0; i < n; ++i) {
      const Vec3 shift = 0.2e-3 * 0.577 * Vec3(unit(rng), unit(rng), unit(rng));
      c[i].p += shift;
      c[i].q += shift + 20e-6 * Vec3(unit(rng), unit(rng), unit(rng));
      c[i].active = (i + round) % 13 != 0;
    }
  }
  EXPECT_GT(touching, 200u);
}

}  // namespace
}  // namespace coilsim::physics
