// A jammed step taken again in sub-steps (ContactParams::jam_substeps,
// TakeSubsteps): its sub-steps are steps of h / n in every stage.
#include <cmath>

#include <gtest/gtest.h>

#include "physics/step.h"
#include "tests/physics/walls.h"

namespace coilsim::physics {
namespace {

using test_walls::BumpySphere;
using test_walls::CoilInWall;

// A helical coil pushed 15 mm into a 5 mm sphere at 10 mm/s (contacts on the
// wall and between its turns), then one step taken as 5 sub-steps while the
// tip moves and rolls: the same state, to round-off, as 5 steps of a model
// whose time step is h / 5 with the tip at the same intermediate poses. So the
// feed, the roll, the free motion (inertia, damping) and the contact
// correction's velocities all take the sub-step's length.
TEST(Substeps, AreStepsOfAFractionOfTheTimeStep) {
  const SimModel model = CoilInWall(RestShapeKind::kHelical, 0.04, 80, 2.5e-3, BumpySphere(2.5e-3, 3, 0.05, 7));
  CatheterPose tip;
  tip.tip_position_m = Vec3(0, 0, -1.5e-3);
  // Two runs to the same state (deterministic), one for each way.
  SimData sub, ref;
  for (SimData* d : {&sub, &ref}) {
    std::string error;
    ASSERT_TRUE(MakeSimData(model, tip, d, &error)) << error;
    StepInput input;
    input.tip_pose = tip;
    input.push_speed_m_per_s = 0.01;
    for (int i = 0; i < 1500; ++i) Step(model, input, d);
    ASSERT_EQ(d->counters.jammed_steps, 0);
    ASSERT_GT(d->contact_stats.count, 10);
  }
  const CoilData before = sub.coils[0];
  const CatheterState catheter_before = sub.catheter;

  StepInput input;
  input.push_speed_m_per_s = 0.01;
  input.rotation_rate_rad_per_s = 3.0;
  input.tip_pose.tip_position_m = tip.tip_position_m + Vec3(40e-6, -20e-6, 10e-6);
  input.tip_pose.tip_orientation = Quat(Eigen::AngleAxisd(0.02, Vec3(1, 1, 0).normalized())) * tip.tip_orientation;
  const int n = 5;
  const int64_t step = sub.step;
  ASSERT_EQ(TakeSubsteps(model, input, n, &sub), StepStatus::kOk);
  EXPECT_EQ(sub.step, step);  // not counted: Step counts
  EXPECT_DOUBLE_EQ(sub.substep_s, model.time_step_s);

  SimModel fine = model;
  fine.time_step_s = model.time_step_s / n;
  for (int i = 0; i < n; ++i) {
    StepInput part = input;
    const double s = static_cast<double>(i + 1) / n;
    part.tip_pose.tip_position_m = (1.0 - s) * tip.tip_position_m + s * input.tip_pose.tip_position_m;
    part.tip_pose.tip_orientation = tip.tip_orientation.slerp(s, input.tip_pose.tip_orientation);
    Step(fine, part, &ref);
    ASSERT_EQ(ref.stats.status, StepStatus::kOk);
    ASSERT_EQ(ref.stats.substeps, 0);
  }
  EXPECT_GT(ref.contact_stats.count, 10);
  EXPECT_NEAR(sub.catheter.deployed_length_m, catheter_before.deployed_length_m + 0.01 * model.time_step_s, 1e-15);
  EXPECT_NEAR(sub.catheter.roll_rad, catheter_before.roll_rad + 3.0 * model.time_step_s, 1e-15);
  EXPECT_LT((sub.catheter.pose.tip_position_m - input.tip_pose.tip_position_m).norm(), 1e-15);
  const CoilData& a = sub.coils[0];
  const CoilData& b = ref.coils[0];
  double dx = 0.0, dv = 0.0, moved = 0.0, v = 0.0;
  for (size_t i = 0; i < a.pose.x_m.size(); ++i) {
    dx = std::max(dx, (a.pose.x_m[i] - b.pose.x_m[i]).norm());
    dv = std::max(dv, (a.v_m_per_s[i] - b.v_m_per_s[i]).norm() + (a.w_rad_per_s[i] - b.w_rad_per_s[i]).norm());
    moved = std::max(moved, (a.pose.x_m[i] - before.pose.x_m[i]).norm());
    v = std::max(v, b.v_m_per_s[i].norm());
  }
  EXPECT_GT(moved, 5e-6);  // m: the step moved the coil (the tip alone by 46 um)
  EXPECT_GT(v, 1e-3);      // m/s
  EXPECT_LT(dx, 1e-12);    // m
  EXPECT_LT(dv, 1e-8);     // m/s + rad/s
}

// A step that jams in its sub-steps too: with no projection pass, the
// deployment into a 5 mm sphere jams where the coil meets the wall, at h and
// at h / 10. Each such step ends at the state before the sub-step that jammed,
// at rest; the time goes on by h, the feed holds, and both are counted.
TEST(Substeps, AStepThatJamsInItsSubstepsTooStopsThereAtRest) {
  SimModel model = CoilInWall(RestShapeKind::kHelical, 0.04, 80, 2.5e-3, BumpySphere(2.5e-3, 3, 0.05, 7));
  model.contact.projection_passes = 0;
  SimData data;
  std::string error;
  CatheterPose tip;
  tip.tip_position_m = Vec3(0, 0, -1.5e-3);
  ASSERT_TRUE(MakeSimData(model, tip, &data, &error)) << error;
  StepInput input;
  input.tip_pose = tip;
  input.push_speed_m_per_s = 0.01;
  int jammed = 0;
  for (int i = 0; i < 1500 && jammed < 20; ++i) {
    const double before_m = data.catheter.deployed_length_m;
    const int64_t step = data.step;
    Step(model, input, &data);
    EXPECT_EQ(data.step, step + 1);
    EXPECT_NEAR(data.time_s, data.step * model.time_step_s, 1e-12);
    if (data.stats.status != StepStatus::kJammed) continue;
    ++jammed;
    EXPECT_EQ(data.stats.substeps, model.contact.jam_substeps);
    EXPECT_GT(data.feed_hold_steps, 0);
    // At most the sub-steps before the one that jammed fed the coil out.
    EXPECT_LE(data.catheter.deployed_length_m, before_m + 0.01 * model.time_step_s * (1.0 - 1.0 / 10) + 1e-15);
    double speed = 0.0;
    for (const Vec3& v : data.coils[0].v_m_per_s) speed = std::max(speed, v.norm());
    EXPECT_EQ(speed, 0.0);
  }
  ASSERT_GT(jammed, 0);
  EXPECT_EQ(data.counters.jammed_steps, jammed);
  EXPECT_EQ(data.counters.substepped_steps, jammed);
}

}  // namespace
}  // namespace coilsim::physics
