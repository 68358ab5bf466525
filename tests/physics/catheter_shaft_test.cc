// The catheter's shaft as an obstacle (physics/catheter.h CatheterShaft):
// its gap against closed forms (distance to the axis less both radii, the
// open end), the contacts the detection forms with it, and a helical coil
// whose first turn comes back across the shaft behind the mouth (a circle
// tangent to the axis at the mouth returns to it from behind): through the
// shaft when it is no obstacle, outside it when it is.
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
  ShaftProximity a = CatheterShaftGap(shaft, tip, Vec3(-1e-3, 0.5e-3, -2e-3), Vec3(1e-3, 0.5e-3, -2e-3), kWireRadius, inf);
  ASSERT_TRUE(a.found);
  EXPECT_NEAR(a.gap_m, 0.5e-3 - 0.3e-3 - kWireRadius, 1e-15);
  EXPECT_NEAR(a.s, 0.5, 1e-12);
  EXPECT_NEAR(a.t, 0.8, 1e-12);  // 8 mm of the 10 from the shaft's back end
  EXPECT_LT((a.normal - Vec3::UnitY()).norm(), 1e-12);
  // Into it: an overlap, the normal still out from the axis.
  a = CatheterShaftGap(shaft, tip, Vec3(-1e-3, 0.2e-3, -5e-3), Vec3(1e-3, 0.2e-3, -5e-3), kWireRadius, inf);
  ASSERT_TRUE(a.found);
  EXPECT_NEAR(a.gap_m, 0.2e-3 - 0.3e-3 - kWireRadius, 1e-15);
  EXPECT_LT((a.normal - Vec3::UnitY()).norm(), 1e-12);
  // Along it, 0.6 mm off along x.
  a = CatheterShaftGap(shaft, tip, Vec3(0.6e-3, 0.0, -3e-3), Vec3(0.6e-3, 0.0, -2e-3), kWireRadius, inf);
  ASSERT_TRUE(a.found);
  EXPECT_NEAR(a.gap_m, 0.6e-3 - 0.3e-3 - kWireRadius, 1e-15);
  EXPECT_LT((a.normal - Vec3::UnitX()).norm(), 1e-12);
  // Beyond the reach: not found.
  EXPECT_FALSE(CatheterShaftGap(shaft, tip, Vec3(0.6e-3, 0.0, -3e-3), Vec3(0.6e-3, 0.0, -2e-3), kWireRadius, 0.1e-3)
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
  EXPECT_FALSE(CatheterShaftGap(shaft, tip, o + 0.05e-3 * z, o + 0.3e-3 * z, kWireRadius, inf).found);
  EXPECT_FALSE(CatheterShaftGap(shaft, tip, o + 0.1e-3 * z + 0.2e-3 * x, o + 0.4e-3 * z + 0.2e-3 * x, kWireRadius, inf)
                   .found);
  // The same segment moved 0.1 mm behind the mouth's plane is against the shaft.
  const ShaftProximity behind =
      CatheterShaftGap(shaft, tip, o - 0.1e-3 * z + 0.5e-3 * x, o - 0.4e-3 * z + 0.5e-3 * x, kWireRadius, inf);
  ASSERT_TRUE(behind.found);
  EXPECT_NEAR(behind.gap_m, 0.5e-3 - 0.3e-3 - kWireRadius, 1e-15);
  EXPECT_LT((behind.normal - x).norm(), 1e-9);
}

// A helical coil (4 mm loops, close-wound) pushed out into free space.
SimModel CurlingCoil(bool shaft_obstacle) {
  SimModel model;
  CoilSpec spec;
  spec.shape.kind = RestShapeKind::kHelical;
  spec.shape.length_m = 16e-3;
  spec.shape.loop_diameter_m = 4e-3;
  spec.shape.element_count = 64;
  spec.rayleigh_stiffness_s = 1e-2;  // as the wall cases
  CoilModel coil;
  std::string error;
  EXPECT_TRUE(BuildCoilModel(spec, &coil, &error)) << error;
  model.coils.push_back(coil);
  model.catheter_shaft = Shaft();
  model.catheter_shaft.obstacle = shaft_obstacle;
  return model;
}

struct CurlResult {
  double deepest_in_shaft_m = 0.0;  // m, largest overlap with the shaft (measured directly)
  double survey_max_m = 0.0;        // m, the survey's, every step
  int catheter_contact_steps = 0;   // 1, steps whose main solve had a contact with the shaft
  int64_t jammed_steps = 0;
  double deployed_m = 0.0;
};

CurlResult Curl(bool shaft_obstacle) {
  const SimModel model = CurlingCoil(shaft_obstacle);
  CatheterPose tip;
  SimData d;
  std::string error;
  EXPECT_TRUE(MakeSimData(model, tip, &d, &error)) << error;
  StepInput input;
  input.tip_pose = tip;
  input.push_speed_m_per_s = 20e-3;
  CurlResult out;
  const CatheterShaft measure = Shaft();
  const double inf = std::numeric_limits<double>::infinity();
  for (int step = 0; step < 900; ++step) {
    Step(model, input, &d);
    const CoilData& coil = d.coils[0];
    for (int k = 0; k + 1 < model.coils[0].node_count; ++k) {
      if (coil.held[k] || coil.held[k + 1]) continue;
      const ShaftProximity near =
          CatheterShaftGap(measure, d.catheter.pose, coil.pose.x_m[k], coil.pose.x_m[k + 1], kWireRadius, inf);
      if (near.found) out.deepest_in_shaft_m = std::max(out.deepest_in_shaft_m, -near.gap_m);
    }
    out.survey_max_m = std::max(out.survey_max_m, SurveyPenetration(model, &d).max_catheter_penetration_m);
    out.catheter_contact_steps += d.contact_stats.catheter > 0;
  }
  out.jammed_steps = d.counters.jammed_steps;
  out.deployed_m = d.catheter.deployed_length_m;
  return out;
}

TEST(CatheterShaft, ACoilCurlingBackStaysOutsideTheShaft) {
  const CurlResult off = Curl(false);
  const CurlResult on = Curl(true);
  // Without the obstacle the first turn comes back through the shaft.
  EXPECT_GT(off.deepest_in_shaft_m, 50e-6) << off.deepest_in_shaft_m;
  EXPECT_EQ(off.catheter_contact_steps, 0);
  EXPECT_EQ(off.survey_max_m, 0.0);  // the survey measures the shaft only where it is an obstacle
  // With it the coil goes round the shaft, within the projection tolerance.
  EXPECT_GT(on.catheter_contact_steps, 20);
  EXPECT_LE(on.deepest_in_shaft_m, 1.5e-6) << on.deepest_in_shaft_m;
  EXPECT_LE(on.survey_max_m, 1.5e-6);
  EXPECT_EQ(on.jammed_steps, 0);
  EXPECT_NEAR(on.deployed_m, 16e-3, 1e-9);
}

}  // namespace
}  // namespace coilsim::physics
