// The catheter drives the held part of the coil: held nodes sit on the tip's
// axis at their arc distance behind the tip, with d3 = -axis, rolled by the
// integrated rotation rate, wherever the tip moves.
#include <cmath>

#include <gtest/gtest.h>

#include "physics/step.h"
#include "tests/physics/coil_models.h"

namespace coilsim::physics {
namespace {

SimModel MakeModel() { return test_coils::HelicalCoilWithoutContacts(); }

void ExpectHeldOnAxis(const SimModel& model, const SimData& data, double roll_rad) {
  const CoilModel& cm = model.coils[0];
  const CoilData& coil = data.coils[0];
  const Vec3 axis = data.catheter.pose.tip_orientation * Vec3::UnitZ();
  const Vec3 tip_x = data.catheter.pose.tip_orientation * Vec3::UnitX();
  int held = 0;
  for (int i = 0; i < cm.node_count; ++i) {
    if (!coil.held[i]) continue;
    ++held;
    const Vec3 expected = data.catheter.pose.tip_position_m +
                          (data.catheter.deployed_length_m - cm.arc_position_m[i]) * axis;
    EXPECT_LT((coil.pose.x_m[i] - expected).norm(), 1e-12) << "node " << i;
    EXPECT_LT((coil.pose.q[i] * Vec3::UnitZ() + axis).norm(), 1e-12) << "node " << i;
    // d1 is the tip's x axis turned by the roll about the axis.
    const Vec3 d1 = coil.pose.q[i] * Vec3::UnitX();
    EXPECT_NEAR(std::atan2(axis.dot(tip_x.cross(d1)), tip_x.dot(d1)), roll_rad, 1e-9) << "node " << i;
  }
  EXPECT_GT(held, 0);
}

TEST(Catheter, RotationRollsTheHeldCoil) {
  const SimModel model = MakeModel();
  SimData data;
  std::string error;
  ASSERT_TRUE(MakeSimData(model, CatheterPose{}, &data, &error)) << error;
  StepInput input;
  input.rotation_rate_rad_per_s = 1.0;
  for (int i = 0; i < 500; ++i) Step(model, input, &data);
  EXPECT_NEAR(data.catheter.roll_rad, 0.5, 1e-12);
  ExpectHeldOnAxis(model, data, 0.5);
}

TEST(Catheter, TipPoseMovesTheHeldCoilAndTheDeployedPartFollows) {
  const SimModel model = MakeModel();
  SimData data;
  std::string error;
  ASSERT_TRUE(MakeSimData(model, CatheterPose{}, &data, &error)) << error;
  StepInput input;
  input.push_speed_m_per_s = 0.01;
  for (int i = 0; i < 1000; ++i) Step(model, input, &data);  // 10 mm out
  const Vec3 before = data.coils[0].pose.x_m[0];
  // Move the tip 2 mm sideways and tilt it by 0.2 rad over 0.2 s, not pushing.
  input.push_speed_m_per_s = 0.0;
  const Vec3 shift(2e-3, 0.0, 0.0);
  const Quat tilt(Eigen::AngleAxisd(0.2, Vec3::UnitY()));
  for (int i = 1; i <= 200; ++i) {
    const double f = i / 200.0;
    input.tip_pose.tip_position_m = f * shift;
    input.tip_pose.tip_orientation = Quat::Identity().slerp(f, tilt);
    Step(model, input, &data);
    ASSERT_EQ(data.stats.status, StepStatus::kOk);
  }
  for (int i = 0; i < 200; ++i) Step(model, input, &data);
  EXPECT_NEAR(data.catheter.deployed_length_m, 0.01, 1e-12);
  ExpectHeldOnAxis(model, data, 0.0);
  // The free distal end moved with the catheter (a rigid motion of the
  // deployed part about the tip, which is what a stress-free coil does).
  const Vec3 expected = shift + tilt * before;
  EXPECT_LT((data.coils[0].pose.x_m[0] - expected).norm(), 1e-6);
}

TEST(Catheter, TargetLengthIsReachedAtTheGivenSpeed) {
  const SimModel model = MakeModel();
  SimData data;
  std::string error;
  ASSERT_TRUE(MakeSimData(model, CatheterPose{}, &data, &error)) << error;
  StepInput input;
  input.feed = FeedMode::kTargetLength;
  input.target_length_m = 0.005;
  input.push_speed_m_per_s = 0.002;  // approach speed
  for (int i = 0; i < 1000; ++i) Step(model, input, &data);
  EXPECT_NEAR(data.catheter.deployed_length_m, 0.002, 1e-12);  // 2 mm/s for 1 s
  for (int i = 0; i < 2000; ++i) Step(model, input, &data);
  EXPECT_NEAR(data.catheter.deployed_length_m, 0.005, 1e-12);  // reached, then held
  input.target_length_m = 0.0;                                 // pull all the way back
  for (int i = 0; i < 3000; ++i) Step(model, input, &data);
  EXPECT_NEAR(data.catheter.deployed_length_m, 0.0, 1e-12);
  for (uint8_t held : data.coils[0].held) EXPECT_EQ(held, 1);
}

TEST(Catheter, PushSpeedIsClampedToTheModelLimit) {
  SimModel model = MakeModel();
  model.max_push_speed_m_per_s = 0.02;
  SimData data;
  std::string error;
  ASSERT_TRUE(MakeSimData(model, CatheterPose{}, &data, &error)) << error;
  StepInput input;
  input.push_speed_m_per_s = 1.0;
  for (int i = 0; i < 100; ++i) Step(model, input, &data);
  EXPECT_NEAR(data.catheter.deployed_length_m, 0.002, 1e-12);
}

}  // namespace
}  // namespace coilsim::physics
