// The wall's broad phase (physics/wall_grid.h) against two references: FCL's
// mesh-capsule collide (an OBBRSS hierarchy and an exact capsule-triangle
// test, a different code base), and the exact segment-triangle distance of
// every triangle. Whatever touches the segment's capsule grown by the reach
// must be among the candidates. Also the wall's indentation field
// (physics/contact_response.h) against the Boussinesq kernel of eq. 5.
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <gtest/gtest.h>

#include "physics/collision.h"
#include "physics/contact_response.h"
#include "physics/geometry.h"
#include "physics/sim.h"
#include "physics/wall.h"
#include "tests/physics/walls.h"

namespace coilsim::physics {
namespace {

using test_walls::BumpySphere;
using test_walls::CoilInWall;

// The mesh as an FCL collision object (OBBRSS hierarchy).
std::unique_ptr<fcl::CollisionObjectd> FclWall(const WallMesh& mesh) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> tris;
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(mesh.vertices_m.size()));
  bvh->addSubModel(mesh.vertices_m, tris);
  bvh->endModel();
  return std::make_unique<fcl::CollisionObjectd>(bvh, fcl::Transform3d::Identity());
}

// FCL's answer: the triangles a capsule of radius `reach` around (p, q) collides with.
std::set<int> FclTriangles(fcl::CollisionObjectd* wall, const Vec3& p, const Vec3& q, double reach) {
  const Vec3 axis = q - p;
  auto capsule = std::make_shared<fcl::Capsuled>(reach, axis.norm());
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), axis.normalized()).toRotationMatrix();
  pose.translation() = 0.5 * (p + q);
  fcl::CollisionObjectd segment(capsule, pose);
  fcl::CollisionRequestd request(1 << 20, false);
  fcl::CollisionResultd result;
  fcl::collide(wall, &segment, request, result);
  std::set<int> out;
  for (size_t i = 0; i < result.numContacts(); ++i) out.insert(result.getContact(i).b1);
  return out;
}

// The wall model of `mesh` with the default compliance (a failure names why it is unusable).
std::shared_ptr<const WallModel> BuildWall(const WallMesh& mesh) {
  std::string error;
  auto wall = WallModel::Build(mesh, WallCompliance{}, &error);
  EXPECT_TRUE(wall) << error;
  return wall;
}

// The nearest distance (m) from the segment (p, q) to the candidates, by brute force.
double BruteNearest(const WallMesh& mesh, const std::vector<int>& candidates, const Vec3& p, const Vec3& q) {
  double brute = std::numeric_limits<double>::infinity();
  for (int f : candidates) {
    const auto& t = mesh.triangles[f];
    brute = std::min(brute, ClosestSegmentTriangle(p, q, mesh.vertices_m[t[0]], mesh.vertices_m[t[1]],
                                                   mesh.vertices_m[t[2]]).distance);
  }
  return brute;
}

TEST(WallGrid, CandidatesHoldEveryTriangleWithinReach) {
  const WallMesh mesh = BumpySphere(3e-3, 4, 0.02, 7);  // 5120 triangles, edges about 0.24 mm
  const auto wall = BuildWall(mesh);
  ASSERT_TRUE(wall);
  EXPECT_GT(wall->grid().cell_count(), 1000);
  WallQuery query;
  const auto fcl_wall = FclWall(mesh);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0, with_candidates = 0;
  size_t candidates_total = 0, within_total = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Segments of 0.5 mm, mostly near the wall (radius 2.5 to 3.1 mm).
    Vec3 dir(unit(rng), unit(rng), unit(rng));
    if (dir.norm() < 1e-3) continue;
    dir.normalize();
    const double rad = 2.5e-3 + 0.6e-3 * (0.5 + 0.5 * unit(rng));
    Vec3 axis(unit(rng), unit(rng), unit(rng));
    axis = 0.25e-3 * axis.normalized();
    const Vec3 p = rad * dir - axis, q = rad * dir + axis;
    const double reach = 0.1e-3 + 0.3e-3 * (0.5 + 0.5 * unit(rng));
    std::vector<int> out;
    query.CandidateTriangles(*wall, p, q, reach, 1 << 20, &out);
    const std::set<int> got(out.begin(), out.end());
    EXPECT_EQ(got.size(), out.size()) << "a triangle was reported twice";
    const std::set<int> fcl_set = FclTriangles(fcl_wall.get(), p, q, reach);
    for (int f : fcl_set) EXPECT_TRUE(got.count(f)) << "FCL finds triangle " << f << " within reach; the grid missed it";
    // Exact distances: every triangle within reach is a candidate.
    int within = 0;
    for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
      const auto& t = mesh.triangles[f];
      const double dist = ClosestSegmentTriangle(p, q, mesh.vertices_m[t[0]], mesh.vertices_m[t[1]],
                                                 mesh.vertices_m[t[2]]).distance;
      if (dist <= reach * (1.0 - 1e-9)) {
        ++within;
        EXPECT_TRUE(got.count(f)) << "triangle " << f << " at " << dist << " m is within reach " << reach;
      }
    }
    within_total += within;
    candidates_total += out.size();
    if (!out.empty()) ++with_candidates;
    ++checked;
  }
  EXPECT_GT(checked, 350);
  EXPECT_GT(with_candidates, 100);  // the test reaches the wall often
  // The broad phase is tight: at most a few times the triangles truly within reach.
  EXPECT_LT(static_cast<double>(candidates_total), 4.0 * static_cast<double>(within_total) + 1.0);
}

// NearestWall measures only the candidates whose lower bound (sphere and
// plane, WallGrid::LowerBound) comes nearer than the nearest so far: it must
// still find the nearest of all (brute force over the same candidates). The
// same with the bounds taken where the segment was before it moved by up to
// 60 um, less that slack (a list taken again in a later step or pass).
TEST(NearestWall, PruningFindsTheNearestCandidate) {
  const WallMesh mesh = BumpySphere(3e-3, 4, 0.02, 7);
  const auto wall = BuildWall(mesh);
  ASSERT_TRUE(wall);
  WallQuery query;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double radius = 0.127e-3;
  int checked = 0, seeded_by_nearest = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Vec3 dir(unit(rng), unit(rng), unit(rng));
    if (dir.norm() < 1e-3) continue;
    dir.normalize();
    const double rad = 2.55e-3 + 0.25e-3 * (0.5 + 0.5 * unit(rng));  // inside, 0.15 to 0.4 mm from the wall
    Vec3 axis(unit(rng), unit(rng), unit(rng));
    axis -= axis.dot(dir) * dir;  // across the radius: the whole segment stays inside
    if (axis.norm() < 1e-3) continue;
    axis = 0.25e-3 * axis.normalized();
    const Vec3 p = rad * dir - axis, q = rad * dir + axis;
    const double reach = 0.6e-3;
    std::vector<int> candidates;
    std::vector<double> bounds;
    query.CandidateTriangles(*wall, p, q, reach, 1 << 20, &candidates, &bounds);
    ASSERT_EQ(candidates.size(), bounds.size());
    if (candidates.empty()) continue;
    const double brute = BruteNearest(mesh, candidates, p, q);
    const WallProximity near = NearestWall(*wall, candidates, p, q, radius, reach);
    ASSERT_TRUE(near.found);
    EXPECT_NEAR(near.gap_m + radius, brute, 1e-15) << "trial " << trial;
    const auto& t = mesh.triangles[near.triangle];
    EXPECT_EQ(ClosestSegmentTriangle(p, q, mesh.vertices_m[t[0]], mesh.vertices_m[t[1]], mesh.vertices_m[t[2]]).distance,
              brute);  // exact: the same distance function, the nearest triangle (or one tied with it)
    // Moved since: each end by up to 60 um, the slack the larger move.
    const Vec3 dp = 60e-6 * 0.577 * Vec3(unit(rng), unit(rng), unit(rng));
    const Vec3 dq = 60e-6 * 0.577 * Vec3(unit(rng), unit(rng), unit(rng));
    WallCandidates stale;
    stale.triangle = candidates.data();
    stale.bound_m = bounds.data();
    stale.count = static_cast<int>(candidates.size());
    stale.slack_m = std::max(dp.norm(), dq.norm());
    const WallProximity moved = NearestWall(*wall, stale, p + dp, q + dq, radius, reach - stale.slack_m);
    ASSERT_TRUE(moved.found);
    const double moved_brute = BruteNearest(mesh, candidates, p + dp, q + dq);
    EXPECT_NEAR(moved.gap_m + radius, moved_brute, 1e-15) << "trial " << trial;
    // Seeded with the nearest before the move, or with any triangle of the
    // mesh (in the list or not, near or far): the same nearest.
    for (const int seed : {near.triangle, static_cast<int>(rng() % mesh.triangles.size())}) {
      stale.seed = seed;
      const WallProximity seeded = NearestWall(*wall, stale, p + dp, q + dq, radius, reach - stale.slack_m);
      ASSERT_TRUE(seeded.found);
      const auto& s = mesh.triangles[seed];
      const double seed_distance = ClosestSegmentTriangle(p + dp, q + dq, mesh.vertices_m[s[0]], mesh.vertices_m[s[1]],
                                                          mesh.vertices_m[s[2]]).distance;
      EXPECT_NEAR(seeded.gap_m + radius, std::min(moved_brute, seed_distance), 1e-15) << "trial " << trial;
      EXPECT_LT((seeded.normal - moved.normal).norm(), 1e-9) << "trial " << trial;
      if (seed == near.triangle) seeded_by_nearest += seeded.triangle == seed;
    }
    ++checked;
  }
  EXPECT_GT(checked, 250);
  EXPECT_GT(seeded_by_nearest, 100);  // the nearest before a 60 um move is often the nearest after it
}

// The plane-and-sphere bound never exceeds the distance it bounds (every
// triangle against random segments near and across the wall), and for a
// segment lying along the wall it rules out far more triangles than the
// sphere's alone (those whose bound is not below the nearest distance: what
// NearestWall skips).
TEST(WallGrid, LowerBoundNeverExceedsTheDistance) {
  const WallMesh mesh = BumpySphere(3e-3, 4, 0.005, 3);  // bumps of up to 15 um
  const auto wall = BuildWall(mesh);
  ASSERT_TRUE(wall);
  const WallGrid& grid = wall->grid();
  const int nf = static_cast<int>(mesh.triangles.size());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int left_by_both = 0, left_by_sphere = 0, along_trials = 0;
  std::vector<double> exact(nf), bound(nf), sphere(nf);
  for (int trial = 0; trial < 60; ++trial) {
    Vec3 dir(unit(rng), unit(rng), unit(rng));
    if (dir.norm() < 1e-3) continue;
    dir.normalize();
    // Odd trials: any direction, from 0.6 mm inside to 0.2 mm outside. Even
    // trials: along the wall, 0.15 to 0.35 mm inside it, as a coil lies.
    const bool along = trial % 2 == 0;
    const Vec3 mid = (along ? 2.75e-3 + 0.1e-3 * unit(rng) : 2.8e-3 + 0.4e-3 * unit(rng)) * dir;
    Vec3 half = Vec3(unit(rng), unit(rng), unit(rng));
    if (along) half -= half.dot(dir) * dir;
    if (half.norm() < 1e-3) continue;
    half = 0.25e-3 * half.normalized();
    const Vec3 p = mid - half, q = mid + half;
    double nearest = std::numeric_limits<double>::infinity();
    for (int f = 0; f < nf; ++f) {
      const auto& t = mesh.triangles[f];
      exact[f] = ClosestSegmentTriangle(p, q, mesh.vertices_m[t[0]], mesh.vertices_m[t[1]], mesh.vertices_m[t[2]]).distance;
      const double center_d2 = SquaredDistanceToSegment(grid.sphere_center(f), p, q);
      bound[f] = grid.LowerBound(f, p, q, center_d2);
      sphere[f] = std::sqrt(center_d2) - grid.sphere_radius(f);
      ASSERT_LE(bound[f], exact[f] + 1e-15) << "trial " << trial << " triangle " << f;
      ASSERT_GE(bound[f], sphere[f]);
      const Vec3 y = ClosestPointOnTriangle(p, mesh.vertices_m[t[0]], mesh.vertices_m[t[1]], mesh.vertices_m[t[2]]);
      ASSERT_LE(grid.PlaneDistance(f, p), (p - y).norm() + 1e-15);
      nearest = std::min(nearest, exact[f]);
    }
    if (!along) continue;
    ++along_trials;
    for (int f = 0; f < nf; ++f) {
      left_by_both += bound[f] < nearest;
      left_by_sphere += sphere[f] < nearest;
    }
  }
  ASSERT_GT(along_trials, 25);
  EXPECT_LT(3 * left_by_both, left_by_sphere) << left_by_both << " against " << left_by_sphere;
}

TEST(WallGrid, CountCapAndFarSegments) {
  const WallMesh mesh = BumpySphere(3e-3, 3, 0.0, 1);
  const auto wall = BuildWall(mesh);
  ASSERT_TRUE(wall);
  WallQuery query;
  std::vector<int> out;
  // Far outside the mesh's box, and at the centre of the sphere: nothing.
  query.CandidateTriangles(*wall, Vec3(1, 1, 1), Vec3(1.001, 1, 1), 1e-4, 100, &out);
  EXPECT_TRUE(out.empty());
  query.CandidateTriangles(*wall, Vec3(-1e-4, 0, 0), Vec3(1e-4, 0, 0), 1e-3, 100, &out);
  EXPECT_TRUE(out.empty());
  // A reach larger than the sphere: every triangle, capped at the count.
  query.CandidateTriangles(*wall, Vec3(-1e-4, 0, 0), Vec3(1e-4, 0, 0), 1e-2, 50, &out);
  EXPECT_EQ(out.size(), 50u);
  out.clear();
  query.CandidateTriangles(*wall, Vec3(-1e-4, 0, 0), Vec3(1e-4, 0, 0), 1e-2, 1 << 20, &out);
  EXPECT_EQ(out.size(), mesh.triangles.size());
}

TEST(WallIndentation, OneLoadFollowsTheBoussinesqKernel) {
  SimModel model;
  std::string error;
  const WallMesh mesh = BumpySphere(3e-3, 2, 0.0, 1);
  WallCompliance compliance;
  compliance.elasticity_pa = 2e6;
  compliance.falloff_m = 0.4e-3;
  model.wall = WallModel::Build(mesh, compliance, &error);
  ASSERT_TRUE(model.wall) << error;
  SimData data;
  const Vec3 n(0, 0, -1);  // towards the lumen at the north pole
  const Vec3 at(0, 0, 3e-3);
  data.wall_load_point_m = {at};
  data.wall_load_force_n = {0.01 * n + Vec3(0.002, 0, 0)};  // 10 mN normal, some friction
  const double peak = 0.01 / (M_PI * compliance.falloff_m * compliance.elasticity_pa);  // f / (pi sigma e)
  EXPECT_NEAR(WallIndentation(model, data, at, n), peak, 1e-12 * peak);
  // At one sigma along the wall: exp(-1/2) of the peak.
  const Vec3 aside = at + Vec3(compliance.falloff_m, 0, 0);
  EXPECT_NEAR(WallIndentation(model, data, aside, n), std::exp(-0.5) * peak, 1e-9 * peak);
  // Two loads add; a normal pointing away gives no (negative) indentation.
  data.wall_load_point_m.push_back(aside);
  data.wall_load_force_n.push_back(0.005 * n);
  EXPECT_NEAR(WallIndentation(model, data, at, n), peak * (1.0 + 0.5 * std::exp(-0.5)), 1e-9 * peak);
  EXPECT_EQ(WallIndentation(model, data, at, -n), 0.0);
  // The bound along a segment: at least the indentation at any of its points,
  // and exactly kernel x |f| summed for loads lying on it.
  const Vec3 p = at - Vec3(0.3e-3, 0, 0), q = at + Vec3(0.7e-3, 0, 0);
  const double bound = WallIndentationBound(model, data, p, q);
  for (int i = 0; i <= 20; ++i) {
    const Vec3 x = p + (q - p) * (i / 20.0);
    EXPECT_LE(WallIndentation(model, data, x, n), bound * (1.0 + 1e-12));
  }
  const double f0 = data.wall_load_force_n[0].norm(), f1 = data.wall_load_force_n[1].norm();
  EXPECT_NEAR(bound, (f0 + f1) / (M_PI * compliance.falloff_m * compliance.elasticity_pa), 1e-9 * peak);
  // The last step's loads count too (the wall is still pushed where they were).
  data.previous_wall_load_point_m = data.wall_load_point_m;
  data.previous_wall_load_force_n = data.wall_load_force_n;
  data.wall_load_point_m.clear();
  data.wall_load_force_n.clear();
  EXPECT_EQ(WallIndentation(model, data, at, n), 0.0);
  EXPECT_NEAR(WallIndentationBound(model, data, p, q), bound, 1e-12 * bound);
}



}  // namespace
}  // namespace coilsim::physics
