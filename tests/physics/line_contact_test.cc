// Coil-coil contacts of nearly parallel segments (physics/collision.h): two
// turns of a coil lying side by side touch along a line, so the pair gets a
// contact at each end of the overlap (and at the closest point when the axes
// are skew and come nearest between the ends), with the closed-form gaps;
// crossing segments keep one contact at their closest point. A segment
// pressed into the knee of a detached coil keeps a contact with each arm
// (their normals differ; in the active coil itself they are one); a bounded
// projection pass moves no node
// further than its bound; a contact at nodes the catheter holds is left out.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "physics/collision.h"
#include "physics/contact_response.h"
#include "physics/free_motion.h"
#include "physics/sim.h"

namespace coilsim::physics {
namespace {

constexpr double kD = 0.254e-3;   // m, wire diameter
constexpr double kSeg = 0.5e-3;   // m, segment length

struct Scene {
  SimModel model;
  SimData data;
};

// A straight 10-segment coil, all of it out of the catheter (no held node).
void Make(Scene* s) {
  CoilSpec spec;
  spec.shape.kind = RestShapeKind::kStraight;
  spec.shape.length_m = 10 * kSeg;
  spec.shape.element_count = 10;
  spec.primary_diameter_m = kD;
  CoilModel coil;
  std::string error;
  ASSERT_TRUE(BuildCoilModel(spec, &coil, &error)) << error;
  s->model.coils.push_back(coil);
  s->model.contact.alarm_distance_m = 50e-6;
  CatheterPose tip;
  ASSERT_TRUE(MakeSimData(s->model, tip, &s->data, &error)) << error;
  for (auto& h : s->data.coils[0].held) h = 0;
}

// The two end segments of the coil, 0 (nodes 0-1) and 9 (nodes 9-10), placed
// by hand: segment 0 along x from its free end at the origin to x = 1 mm,
// segment 9 from (-0.2 mm, y, -z) to its free end at (0.8 mm, y, z). Their
// overlap [0, 0.8] mm ends at the two free ends, and the neighbouring
// segments 1 and 8 leave along -y and +y, more than the alarm distance from
// the other end segment: only the pair (0, 9) is in contact.
void Place(Scene* s, double y, double z) {
  CoilPose& pose = s->data.coils[0].pose;
  for (int i = 0; i <= 10; ++i) pose.x_m[i] = Vec3(0.0, 0.0, 1e-2 * (i + 1));  // the middle far away
  pose.x_m[0] = Vec3(0, 0, 0);
  pose.x_m[1] = Vec3(1e-3, 0, 0);
  pose.x_m[2] = Vec3(1e-3, -3e-3, 0);
  pose.x_m[10] = Vec3(0.8e-3, y, z);
  pose.x_m[9] = Vec3(-0.2e-3, y, -z);
  pose.x_m[8] = Vec3(-0.2e-3, y + 3e-3, -z);
}

// The pair's contacts: the x of each point on segment 0 and its gap.
struct LinePoint {
  double x_m, gap_m;
  Vec3 normal;
};
std::vector<LinePoint> PairPoints(const Scene& s) {
  std::vector<LinePoint> out;
  const CoilPose& pose = s.data.coils[0].pose;
  for (const Contact& c : s.data.contacts) {
    EXPECT_EQ(c.kind, ContactKind::kSelf);
    EXPECT_TRUE((c.element == 0 && c.other_element == 9) || (c.element == 9 && c.other_element == 0))
        << c.element << " " << c.other_element;
    const double xi = c.element == 0 ? c.xi : c.other_xi;
    out.push_back({((1.0 - xi) * pose.x_m[0] + xi * pose.x_m[1]).x(), c.gap_m, c.normal});
  }
  return out;
}

bool Has(const std::vector<LinePoint>& points, double x_m, double gap_m) {
  for (const LinePoint& p : points) {
    if (std::abs(p.x_m - x_m) < 1e-9 && std::abs(p.gap_m - gap_m) < 1e-9) return true;
  }
  return false;
}

TEST(LineContact, ParallelTurnsTouchAtBothEndsOfTheirOverlap) {
  Scene s;
  Make(&s);
  // Parallel at centre distance d - 10 um: one closest point would be
  // anywhere along the overlap; the line contact is at x = 0 and 0.8 mm.
  Place(&s, kD - 10e-6, 0.0);
  DetectCollisions(s.model, s.data.coils[0].pose, s.model.contact.alarm_distance_m, &s.data);
  const std::vector<LinePoint> points = PairPoints(s);
  EXPECT_EQ(points.size(), 2u);
  EXPECT_TRUE(Has(points, 0.0, -10e-6));
  EXPECT_TRUE(Has(points, 0.8e-3, -10e-6));
  for (const LinePoint& p : points) EXPECT_NEAR(std::abs(p.normal.y()), 1.0, 1e-9);
}

TEST(LineContact, SkewTurnsAlsoKeepTheirClosestPoint) {
  Scene s;
  Make(&s);
  // Tilted by 2 degrees in z about the middle of the overlap (x = 0.3 mm
  // on segment 9's axis): the axes come closest there, at d - 20 um.
  const double y = kD - 20e-6, z = 0.5e-3 * std::tan(2.0 * M_PI / 180.0);
  Place(&s, y, z);
  DetectCollisions(s.model, s.data.coils[0].pose, s.model.contact.alarm_distance_m, &s.data);
  const std::vector<LinePoint> points = PairPoints(s);
  EXPECT_EQ(points.size(), 3u);
  double deepest = 1.0;
  for (const LinePoint& p : points) deepest = std::min(deepest, p.gap_m);
  EXPECT_NEAR(deepest, -20e-6, 1e-9);
  // The ends: segment 9's axis at x = 0 is 0.2 mm from its node 9, at
  // x = 0.8 mm its free end: heights -z + 2z (0.2 / 1) and z.
  EXPECT_TRUE(Has(points, 0.0, std::hypot(y, -z + 0.4 * z) - kD));
  EXPECT_TRUE(Has(points, 0.8e-3, std::hypot(y, z) - kD));
}

TEST(LineContact, CrossingSegmentsKeepOneContact) {
  Scene s;
  Make(&s);
  // Segment 9 across segment 0 at right angles, above x = 0.5 mm by d - 5 um.
  CoilPose& pose = s.data.coils[0].pose;
  Place(&s, 1e-3, 0.0);
  const double z = kD - 5e-6;
  pose.x_m[9] = Vec3(0.5e-3, -0.3e-3, z);
  pose.x_m[10] = Vec3(0.5e-3, 0.3e-3, z);
  pose.x_m[8] = Vec3(0.5e-3, -3.3e-3, z);
  DetectCollisions(s.model, s.data.coils[0].pose, s.model.contact.alarm_distance_m, &s.data);
  const std::vector<LinePoint> points = PairPoints(s);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_TRUE(Has(points, 0.5e-3, -5e-6));
  EXPECT_NEAR(std::abs(points[0].normal.z()), 1.0, 1e-12);
}

// Segments 8 and 9 of `pose` form a knee at node 9 (the origin) in the
// plane z = 0, their arms at +-phi from the +y axis. Segment 0 of the active
// coil runs along z through (0, y0, 0), inside the knee: its axis is
// y0 sin(phi) from each arm's axis, the closest points y0 cos(phi) along each
// arm from the knee, the normals (+-cos(phi), sin(phi), 0).
void PlaceKneeArms(CoilPose* pose, double phi) {
  for (int i = 0; i <= 10; ++i) pose->x_m[i] = Vec3(0.0, -2e-3, -1e-2 * (i + 1));  // the rest far away
  pose->x_m[9] = Vec3::Zero();
  pose->x_m[8] = kSeg * Vec3(-std::sin(phi), std::cos(phi), 0.0);
  pose->x_m[10] = kSeg * Vec3(std::sin(phi), std::cos(phi), 0.0);
  pose->x_m[7] = pose->x_m[8] + Vec3(-3e-3, 0.0, 0.0);
}
void PlaceThroughKnee(CoilPose* pose, double y0) {
  pose->x_m[0] = Vec3(0.0, y0, -0.25e-3);
  pose->x_m[1] = Vec3(0.0, y0, 0.25e-3);
  for (int i = 2; i <= 6; ++i) pose->x_m[i] = Vec3(0.0, y0 + 3e-3 * (i - 1), 0.25e-3);
}
// The knee in the active coil itself (segments 8 and 9 against segment 0).
void PlaceKnee(Scene* s, double phi, double y0) {
  CoilPose& pose = s->data.coils[0].pose;
  PlaceKneeArms(&pose, phi);
  PlaceThroughKnee(&pose, y0);
}
// The knee in a detached coil (coil 1), the active coil 0 through it.
void PlaceObstacleKnee(Scene* s, double phi, double y0) {
  s->model.coils.push_back(s->model.coils[0]);
  std::string error;
  ASSERT_TRUE(MakeSimData(s->model, CatheterPose{}, &s->data, &error)) << error;
  s->data.coils[1].detached = true;
  PlaceKneeArms(&s->data.coils[1].pose, phi);
  LoadCoil(s->model, 0, &s->data);
  CoilPose& pose = s->data.coils[0].pose;
  for (int i = 0; i <= 10; ++i) pose.x_m[i] = Vec3(0.0, y0 + 3e-3 * i, 0.25e-3);
  PlaceThroughKnee(&pose, y0);
  for (auto& h : s->data.coils[0].held) h = 0;
}

// Detection on the placed pose finds exactly one contact, of `kind`, with gap `gap_m`.
void ExpectOneContact(Scene* s, ContactKind kind, double gap_m) {
  DetectCollisions(s->model, s->data.coils[0].pose, s->model.contact.alarm_distance_m, &s->data);
  ASSERT_EQ(s->data.contacts.size(), 1u);
  EXPECT_EQ(s->data.contacts[0].kind, kind);
  EXPECT_NEAR(s->data.contacts[0].gap_m, gap_m, 1e-9);
}

TEST(KneeContact, ASegmentInTheKneeOfADetachedCoilTouchesBothArms) {
  Scene s;
  Make(&s);
  const double phi = 60.0 * M_PI / 180.0;
  const double overlap = 10e-6;
  PlaceObstacleKnee(&s, phi, (kD - overlap) / std::sin(phi));
  DetectCollisions(s.model, s.data.coils[0].pose, s.model.contact.alarm_distance_m, &s.data);
  ASSERT_EQ(s.data.contacts.size(), 2u);
  bool arm8 = false, arm9 = false;
  for (const Contact& c : s.data.contacts) {
    EXPECT_EQ(c.kind, ContactKind::kObstacle);
    EXPECT_EQ(c.element, 0);
    EXPECT_NEAR(c.gap_m, -overlap, 1e-9);
    EXPECT_NEAR(c.normal.y(), std::sin(phi), 1e-9);
    if (c.other_element == 8) {
      arm8 = true;
      EXPECT_NEAR(c.normal.x(), std::cos(phi), 1e-9);
    }
    if (c.other_element == 9) {
      arm9 = true;
      EXPECT_NEAR(c.normal.x(), -std::cos(phi), 1e-9);
    }
  }
  EXPECT_TRUE(arm8 && arm9);
}

TEST(KneeContact, ANearlyStraightJointOfADetachedCoilGivesOneContact) {
  Scene s;
  Make(&s);
  // A 2 degree bend: both arms' contacts are the same constraint (normals
  // 2 degrees apart), kept once, the deeper.
  const double phi = 89.0 * M_PI / 180.0;
  PlaceObstacleKnee(&s, phi, (kD - 10e-6) / std::sin(phi));
  ExpectOneContact(&s, ContactKind::kObstacle, -10e-6);
}

TEST(KneeContact, AKneeOfTheActiveCoilItselfIsOneContact) {
  Scene s;
  Make(&s);
  const double phi = 60.0 * M_PI / 180.0;
  PlaceKnee(&s, phi, (kD - 10e-6) / std::sin(phi));
  ExpectOneContact(&s, ContactKind::kSelf, -10e-6);
}

TEST(ProjectionPass, NoNodeMovesFurtherThanTheBound) {
  Scene s;
  Make(&s);
  const double phi = 60.0 * M_PI / 180.0;
  PlaceObstacleKnee(&s, phi, (kD - 10e-6) / std::sin(phi));
  const std::vector<Vec3> before = s.data.coils[0].pose.x_m;
  // The step's compliance: the matrix the free motion factorises (then the
  // pose is put back where it was placed).
  ASSERT_EQ(FreeMotion(s.model, &s.data), StepStatus::kOk);
  s.data.coils[0].pose.x_m = before;
  DetectCollisions(s.model, s.data.coils[0].pose, s.model.contact.alarm_distance_m, &s.data);
  ASSERT_EQ(s.data.contacts.size(), 2u);
  const double bound = 2e-6;
  const double moved = ProjectionPass(s.model, &s.data, bound);
  EXPECT_NEAR(moved, bound, 1e-15);  // a 10 um overlap needs more: the bound binds
  double largest = 0.0;
  for (size_t i = 0; i < before.size(); ++i) largest = std::max(largest, (s.data.coils[0].pose.x_m[i] - before[i]).norm());
  EXPECT_LE(largest, bound * (1.0 + 1e-9));
  EXPECT_GT(largest, 0.5 * bound);

  // Unbounded, the same pass removes the overlap (to first order) and moves
  // segment 0 by more than the bound.
  s.data.coils[0].pose.x_m = before;
  DetectCollisions(s.model, s.data.coils[0].pose, s.model.contact.alarm_distance_m, &s.data);
  EXPECT_GT(ProjectionPass(s.model, &s.data, std::numeric_limits<double>::infinity()), bound);
  DetectCollisions(s.model, s.data.coils[0].pose, s.model.contact.alarm_distance_m, &s.data);
  for (const Contact& c : s.data.contacts) EXPECT_GT(c.gap_m, -1e-6);
}

TEST(HeldContact, AContactAtANodeTheCatheterHoldsIsLeftOut) {
  // Coil 1, detached, lies across the end of coil 0's first segment, right
  // at node 1, d - 5 um above it; coil 0's nodes 1.. are held (in the
  // catheter): the contact point has no free weight and is not a contact.
  Scene s;
  Make(&s);
  s.model.coils.push_back(s.model.coils[0]);
  std::string error;
  ASSERT_TRUE(MakeSimData(s.model, CatheterPose{}, &s.data, &error)) << error;
  const double z = kD - 5e-6;
  CoilData& obstacle = s.data.coils[1];
  obstacle.detached = true;
  for (int i = 0; i <= 10; ++i) obstacle.pose.x_m[i] = Vec3(1e-3, -0.3e-3 - 0.5e-3 * (10 - i), z);
  obstacle.pose.x_m[10] = Vec3(1e-3, 0.3e-3, z);
  LoadCoil(s.model, 0, &s.data);
  CoilData& coil = s.data.coils[0];
  for (int i = 0; i <= 10; ++i) coil.pose.x_m[i] = Vec3(1e-3, 0.0, -0.5e-3 * (i - 1));  // from node 1 down -z
  coil.pose.x_m[0] = Vec3(0.0, 0.0, 0.0);                                            // segment 0 along x
  for (int i = 0; i <= 10; ++i) coil.held[i] = i >= 1;
  DetectCollisions(s.model, coil.pose, s.model.contact.alarm_distance_m, &s.data);
  EXPECT_TRUE(s.data.contacts.empty());
  // Free, the same point is a contact with the detached coil, 5 um deep.
  for (auto& h : coil.held) h = 0;
  DetectCollisions(s.model, coil.pose, s.model.contact.alarm_distance_m, &s.data);
  ASSERT_EQ(s.data.contacts.size(), 1u);
  EXPECT_EQ(s.data.contacts[0].kind, ContactKind::kObstacle);
  const Contact& c = s.data.contacts[0];  // at node 1: the end of segment 0 or the start of segment 1
  EXPECT_TRUE((c.element == 0 && std::abs(c.xi - 1.0) < 1e-12) || (c.element == 1 && std::abs(c.xi) < 1e-12))
      << c.element << " " << c.xi;
  EXPECT_NEAR(s.data.contacts[0].gap_m, -5e-6, 1e-9);
}

}  // namespace
}  // namespace coilsim::physics
