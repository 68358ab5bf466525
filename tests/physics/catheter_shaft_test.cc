// The catheter's shaft as an obstacle (physics/catheter.h CatheterShaft):
// its gap against closed forms (distance to the axis less both radii, the
// open end, the lumen), a wire leaving the mouth with no contact, and the
// shaft swept through a detached coil's loop: through it when the shaft is no
// obstacle, pushing it along when it is (overlaps measured apart, against the
// closed-form cylinder).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "physics/collision.h"
#include "physics/sim.h"
#include "physics/step.h"

namespace coilsim::physics {
namespace {

constexpr double kWireRadius = 0.127e-3;  // m, a 10 coil
constexpr double kMouth = 2.0 * kWireRadius;  // m, how far behind the mouth a wire end on the axis is coming out

CatheterShaft Shaft() {
  CatheterShaft shaft;
  shaft.obstacle = true;
  shaft.outer_radius_m = 0.3e-3;
  shaft.length_m = 10e-3;
  return shaft;
}

// Tip at the origin, axis +z: the shaft runs from z = -10 mm to 0.
TEST(CatheterShaft, GapIsTheDistanceToTheAxisLessBothRadii) {
  const CatheterShaft shaft = Shaft();
  const CatheterPose tip;  // origin, +z
  const double inf = std::numeric_limits<double>::infinity();
  // Across the shaft at z = -2 mm, 0.5 mm from the axis along y.
  ShaftProximity a = CatheterShaftGap(shaft, tip, Vec3(-1e-3, 0.5e-3, -2e-3), Vec3(1e-3, 0.5e-3, -2e-3), kWireRadius, inf, kMouth);
  ASSERT_TRUE(a.found);
  EXPECT_NEAR(a.gap_m, 0.5e-3 - 0.3e-3 - kWireRadius, 1e-15);
  EXPECT_NEAR(a.s, 0.5, 1e-12);
  EXPECT_NEAR(a.t, 0.8, 1e-12);  // 8 mm of the 10 from the shaft's back end
  EXPECT_LT((a.normal - Vec3::UnitY()).norm(), 1e-12);
  // Into it: an overlap, the normal still out from the axis.
  a = CatheterShaftGap(shaft, tip, Vec3(-1e-3, 0.2e-3, -5e-3), Vec3(1e-3, 0.2e-3, -5e-3), kWireRadius, inf, kMouth);
  ASSERT_TRUE(a.found);
  EXPECT_NEAR(a.gap_m, 0.2e-3 - 0.3e-3 - kWireRadius, 1e-15);
  EXPECT_LT((a.normal - Vec3::UnitY()).norm(), 1e-12);
  // Along it, 0.6 mm off along x.
  a = CatheterShaftGap(shaft, tip, Vec3(0.6e-3, 0.0, -3e-3), Vec3(0.6e-3, 0.0, -2e-3), kWireRadius, inf, kMouth);
  ASSERT_TRUE(a.found);
  EXPECT_NEAR(a.gap_m, 0.6e-3 - 0.3e-3 - kWireRadius, 1e-15);
  EXPECT_LT((a.normal - Vec3::UnitX()).norm(), 1e-12);
  // Beyond the reach: not found.
  EXPECT_FALSE(CatheterShaftGap(shaft, tip, Vec3(0.6e-3, 0.0, -3e-3), Vec3(0.6e-3, 0.0, -2e-3), kWireRadius, 0.1e-3, kMouth)
                   .found);
}

// The coil leaves through the open end: on the axis in front of the mouth,
// or beside the mouth and ahead of its plane, is no contact.
TEST(CatheterShaft, TheMouthIsOpen) {
  const CatheterShaft shaft = Shaft();
  CatheterPose tip;
  tip.tip_position_m = Vec3(1e-3, 2e-3, 3e-3);
  tip.tip_orientation = Quat(Eigen::AngleAxisd(0.7, Vec3(1.0, 1.0, 0.0).normalized()));
  const Vec3 z = CatheterAxis(tip), x = z.unitOrthogonal();
  const Vec3& o = tip.tip_position_m;
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(CatheterShaftGap(shaft, tip, o + 0.05e-3 * z, o + 0.3e-3 * z, kWireRadius, inf, kMouth).found);
  EXPECT_FALSE(CatheterShaftGap(shaft, tip, o + 0.1e-3 * z + 0.2e-3 * x, o + 0.4e-3 * z + 0.2e-3 * x, kWireRadius, inf, kMouth)
                   .found);
  // The same segment moved 0.1 mm behind the mouth's plane is against the shaft.
  const ShaftProximity behind =
      CatheterShaftGap(shaft, tip, o - 0.1e-3 * z + 0.5e-3 * x, o - 0.4e-3 * z + 0.5e-3 * x, kWireRadius, inf, kMouth);
  ASSERT_TRUE(behind.found);
  EXPECT_NEAR(behind.gap_m, 0.5e-3 - 0.3e-3 - kWireRadius, 1e-15);
  EXPECT_LT((behind.normal - x).norm(), 1e-9);
  // Across the mouth's plane beside the rim: the part behind the plane is
  // against the shaft's side (0.35 mm from the axis: 0.077 mm into it).
  const ShaftProximity rim =
      CatheterShaftGap(shaft, tip, o + 0.2e-3 * z + 0.35e-3 * x, o - 0.2e-3 * z + 0.35e-3 * x, kWireRadius, inf, kMouth);
  ASSERT_TRUE(rim.found);
  EXPECT_NEAR(rim.gap_m, 0.35e-3 - 0.3e-3 - kWireRadius, 1e-15);
  EXPECT_GE(rim.s, 0.5 - 1e-12);  // on the part behind the plane
  // A wire coming out: an end on the axis behind the mouth (where a node
  // released in the step stood at its start), the other out and aside.
  EXPECT_FALSE(CatheterShaftGap(shaft, tip, o - 0.005e-3 * z, o + 0.1e-3 * z + 0.2e-3 * x, kWireRadius, inf, kMouth).found);
  // Deeper in, an end on the axis is inside the shaft: measured, R + r deep,
  // pushed out across both the axis and the segment.
  const ShaftProximity inside =
      CatheterShaftGap(shaft, tip, o - 2e-3 * z, o - 2e-3 * z + 0.4e-3 * x, kWireRadius, inf, kMouth);
  ASSERT_TRUE(inside.found);
  EXPECT_NEAR(inside.gap_m, -0.3e-3 - kWireRadius, 1e-12);
  EXPECT_LT(std::abs(inside.normal.dot(z)), 1e-9);
  EXPECT_LT(std::abs(inside.normal.dot(x)), 1e-9);
}

SimModel FreeCoil(RestShapeKind kind, double length_m, bool shaft_obstacle) {
  SimModel model;
  CoilSpec spec;
  spec.shape.kind = kind;
  spec.shape.length_m = length_m;
  spec.shape.loop_diameter_m = 4e-3;
  spec.shape.element_count = static_cast<int>(std::lround(length_m / 0.5e-3));  // 0.5 mm elements: longer than the wire is thick
  spec.rayleigh_stiffness_s = 1e-2;  // as the wall cases
  CoilModel coil;
  std::string error;
  EXPECT_TRUE(BuildCoilModel(spec, &coil, &error)) << error;
  model.coils.push_back(coil);
  model.catheter_shaft = Shaft();
  model.catheter_shaft.obstacle = shaft_obstacle;
  return model;
}

// The largest overlap (m) of the free segments with the shaft where `tip`
// stands, measured apart from the code under test: 17 points along each
// segment against the closed-form tube of the shaft (axis from the tip back
// over its length, outer radius R: a point at depth 0..L behind the mouth and
// rho from the axis overlaps by R + r - rho, unless it is in the lumen at
// the mouth, depth <= 2r and rho <= R - 2r, where the wire comes out).
double SampledOverlap(const CoilData& coil, const CatheterPose& tip) {
  const CatheterShaft shaft = Shaft();
  const Vec3 z = CatheterAxis(tip);
  double worst = 0.0;
  for (size_t k = 0; k + 1 < coil.pose.x_m.size(); ++k) {
    if (coil.held[k] || coil.held[k + 1]) continue;
    for (int i = 0; i <= 16; ++i) {
      const Vec3 x = coil.pose.x_m[k] + (i / 16.0) * (coil.pose.x_m[k + 1] - coil.pose.x_m[k]) - tip.tip_position_m;
      const double depth = -x.dot(z);
      if (depth < 0.0 || depth > shaft.length_m) continue;
      const double rho = (x + depth * z).norm();
      if (depth <= kMouth && rho <= shaft.outer_radius_m - 2.0 * kWireRadius + 1e-7) continue;
      worst = std::max(worst, shaft.outer_radius_m + kWireRadius - rho);
    }
  }
  return worst;
}

// A coil leaves through the open mouth: over its first 3 mm, which curve
// away from the shaft (4 mm loops), no step has a contact with it. A node
// released in a step stands on the axis behind the mouth at the step's
// start; measured there as 0.41 mm deep in the shaft, it had the solve kick
// it sideways at every release (a wire leaving exactly along the axis hid
// this: its closest point came out at the mouth).
TEST(CatheterShaft, ACoilLeavingTheMouthIsNoContact) {
  CatheterPose tip;
  StepInput input;
  input.tip_pose = tip;
  input.push_speed_m_per_s = 17e-3;  // 0.5 mm elements are no whole number of steps: a node is released inside the mouth
  SimData with, without;
  std::string error;
  const SimModel on = FreeCoil(RestShapeKind::kHelical, 16e-3, true);
  const SimModel off = FreeCoil(RestShapeKind::kHelical, 16e-3, false);
  ASSERT_TRUE(MakeSimData(on, tip, &with, &error)) << error;
  ASSERT_TRUE(MakeSimData(off, tip, &without, &error)) << error;
  int contact_steps = 0;
  for (int step = 0; step < 176; ++step) {
    Step(on, input, &with);
    Step(off, input, &without);
    contact_steps += with.contact_stats.catheter > 0;
  }
  EXPECT_NEAR(with.catheter.deployed_length_m, 176 * 17e-6, 1e-9);
  EXPECT_EQ(contact_steps, 0);
  EXPECT_EQ(with.counters.jammed_steps, 0);
  // Nothing touched it: the same coil as without the obstacle, to the bit.
  for (size_t i = 0; i < with.coils[0].pose.x_m.size(); ++i) {
    EXPECT_EQ(with.coils[0].pose.x_m[i], without.coils[0].pose.x_m[i]) << "node " << i;
  }
}

struct SweepResult {
  double deepest_m = 0.0;          // m, SampledOverlap, every step
  double survey_max_m = 0.0;       // m, the survey's, every step
  int contact_steps = 0;           // 1, steps whose main solve had a contact with the shaft
  int64_t jammed_steps = 0;
  double coil_moved_m = 0.0;       // m, how far the coil's centroid moved along x during the sweep
};

// A helical coil (4 mm loops) pushed out whole into free space and detached,
// then the catheter's tip moved 4 mm along -x at 10 mm/s: its shaft sweeps
// through the coil's loops, which lie on that side of it, behind the mouth.
SweepResult Sweep(bool shaft_obstacle) {
  const SimModel model = FreeCoil(RestShapeKind::kHelical, 16e-3, shaft_obstacle);
  CatheterPose tip;
  SimData d;
  std::string error;
  EXPECT_TRUE(MakeSimData(model, tip, &d, &error)) << error;
  StepInput input;
  input.tip_pose = tip;
  input.push_speed_m_per_s = 20e-3;
  SweepResult out;
  auto centroid_x = [&] {
    double sum = 0.0;
    for (const Vec3& x : d.coils[0].pose.x_m) sum += x.x();
    return sum / static_cast<double>(d.coils[0].pose.x_m.size());
  };
  for (int step = 0; step < 1400; ++step) {
    if (step == 900) {  // deployed whole at 800: released from the pusher
      EXPECT_NEAR(d.catheter.deployed_length_m, 16e-3, 1e-9);
      d.coils[0].detached = true;
      input.push_speed_m_per_s = 0.0;
      out.coil_moved_m = -centroid_x();
    }
    if (step >= 900) input.tip_pose.tip_position_m.x() = -std::min(4e-3, 10e-3 * 1e-3 * (step - 899));
    Step(model, input, &d);
    out.deepest_m = std::max(out.deepest_m, SampledOverlap(d.coils[0], d.catheter.pose));
    out.survey_max_m = std::max(out.survey_max_m, SurveyPenetration(model, &d).max_catheter_penetration_m);
    out.contact_steps += d.contact_stats.catheter > 0;
  }
  out.coil_moved_m += centroid_x();
  out.jammed_steps = d.counters.jammed_steps;
  return out;
}

TEST(CatheterShaft, AShaftSweptThroughACoilPushesItAside) {
  const SweepResult off = Sweep(false);
  const SweepResult on = Sweep(true);
  // No obstacle: the shaft passes through the loop, and the coil stays.
  EXPECT_GT(off.deepest_m, 0.2e-3) << off.deepest_m;
  EXPECT_EQ(off.contact_steps, 0);
  EXPECT_EQ(off.survey_max_m, 0.0);  // the survey measures the shaft only where it is an obstacle
  EXPECT_LT(std::abs(off.coil_moved_m), 0.05e-3) << off.coil_moved_m;
  // The obstacle: the coil is pushed along, within the projection tolerance.
  EXPECT_GT(on.contact_steps, 50);
  EXPECT_LE(on.deepest_m, 1.5e-6) << on.deepest_m;
  EXPECT_LE(on.survey_max_m, 1.5e-6);
  EXPECT_EQ(on.jammed_steps, 0);
  EXPECT_LT(on.coil_moved_m, -1e-3) << on.coil_moved_m;  // along with the shaft, -x
}

}  // namespace
}  // namespace coilsim::physics
