// The command gate: each kind of bad command is rejected with its reason;
// roles follow the rules in server/command_gate.h.
#include "server/command_gate.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace coilsim::server {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class GateTest : public ::testing::Test {
 protected:
  GateTest() : gate_("s", Limits(), {}) { context_.active_coil_length_m = 0.1; }

  static GateLimits Limits() {
    GateLimits limits;
    limits.max_push_speed_m_per_s = 0.05;
    limits.max_rotation_rate_rad_per_s = 6.0;
    limits.tip_box_min_m = physics::Vec3::Constant(-0.02);
    limits.tip_box_max_m = physics::Vec3::Constant(0.02);
    return limits;
  }

  IncomingCommand Make(const std::string& client, WireKind kind, double value = 0.0) {
    IncomingCommand c;
    c.session = "s";
    c.client_id = client;
    c.sequence_number = ++sequence_;
    c.kind = static_cast<int32_t>(kind);
    c.value = value;
    return c;
  }

  Verdict Send(const IncomingCommand& c) { return gate_.Check(c, context_); }
  Verdict Send(const std::string& client, WireKind kind, double value = 0.0) { return Send(Make(client, kind, value)); }

  CommandGate gate_;
  GateContext context_;
  uint64_t sequence_ = 0;
};

TEST_F(GateTest, OperatorGetsControlAndPushes) {
  EXPECT_TRUE(Send("a", WireKind::kRequestControl, 1).accepted);
  EXPECT_EQ(gate_.controller(), "a");
  const Verdict v = Send("a", WireKind::kPushSpeed, 0.01);
  ASSERT_TRUE(v.accepted);
  ASSERT_TRUE(v.has_control);
  EXPECT_EQ(v.control.kind, ControlKind::kPushSpeed);
  EXPECT_DOUBLE_EQ(v.control.value_si, 0.01);
}

TEST_F(GateTest, ClientWithoutControlIsRejected) {
  Verdict v = Send("a", WireKind::kPushSpeed, 0.01);
  EXPECT_FALSE(v.accepted);
  EXPECT_EQ(v.reason, RejectReason::kNotInControl);
  ASSERT_TRUE(Send("a", WireKind::kRequestControl, 1).accepted);
  v = Send("b", WireKind::kPushSpeed, 0.01);
  EXPECT_EQ(v.reason, RejectReason::kNotInControl);
  EXPECT_NE(v.text.find("'a'"), std::string::npos) << v.text;  // names the holder
  EXPECT_EQ(Send("b", WireKind::kRequestControl, 1).reason, RejectReason::kNotInControl);
  EXPECT_EQ(Send("b", WireKind::kPause).reason, RejectReason::kNotInControl);  // observers cannot pause
}

TEST_F(GateTest, NonFiniteValuesAreRejectedWhateverTheKind) {
  ASSERT_TRUE(Send("a", WireKind::kRequestControl, 1).accepted);
  EXPECT_EQ(Send("a", WireKind::kPushSpeed, kNan).reason, RejectReason::kNonFinite);
  EXPECT_EQ(Send("a", WireKind::kPushSpeed, kInf).reason, RejectReason::kNonFinite);
  EXPECT_EQ(Send("a", WireKind::kPause, -kInf).reason, RejectReason::kNonFinite);
  IncomingCommand tip = Make("a", WireKind::kTipPose);
  tip.tip_position_m.y() = kNan;
  EXPECT_EQ(Send(tip).reason, RejectReason::kNonFinite);
  tip = Make("a", WireKind::kTipPose);
  tip.tip_orientation_wxyz[2] = kInf;
  EXPECT_EQ(Send(tip).reason, RejectReason::kNonFinite);
}

TEST_F(GateTest, OutOfRangeValuesAreRejected) {
  ASSERT_TRUE(Send("a", WireKind::kRequestControl, 1).accepted);
  EXPECT_TRUE(Send("a", WireKind::kPushSpeed, -0.05).accepted);  // the limit itself is allowed
  EXPECT_EQ(Send("a", WireKind::kPushSpeed, 0.0501).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(Send("a", WireKind::kPushSpeed, -0.2).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(Send("a", WireKind::kTargetLength, -1e-3).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(Send("a", WireKind::kTargetLength, 0.1001).reason, RejectReason::kOutOfRange);
  EXPECT_TRUE(Send("a", WireKind::kTargetLength, 0.1).accepted);
  EXPECT_EQ(Send("a", WireKind::kRotationRate, 6.5).reason, RejectReason::kOutOfRange);
  IncomingCommand tip = Make("a", WireKind::kTipPose);
  tip.tip_position_m = physics::Vec3(0.0, 0.0, 0.5);  // 0.5 m away: far outside the scene
  EXPECT_EQ(Send(tip).reason, RejectReason::kOutOfRange);
  tip = Make("a", WireKind::kTipPose);
  tip.tip_orientation_wxyz[0] = 2.0;  // not a unit quaternion
  EXPECT_EQ(Send(tip).reason, RejectReason::kOutOfRange);
  tip = Make("a", WireKind::kTipPose);
  tip.tip_position_m = physics::Vec3(0.01, -0.01, 0.019);
  const Verdict v = Send(tip);
  ASSERT_TRUE(v.accepted);
  EXPECT_TRUE(v.control.tip.tip_position_m.isApprox(tip.tip_position_m));
  EXPECT_EQ(Send("a", WireKind::kRequestControl, 3).reason, RejectReason::kOutOfRange);
}

TEST_F(GateTest, StaleAndDuplicateSequenceNumbersAreRejected) {
  IncomingCommand c = Make("a", WireKind::kRequestControl, 1);
  EXPECT_TRUE(Send(c).accepted);
  EXPECT_EQ(Send(c).reason, RejectReason::kStaleSequence);  // duplicate
  c.sequence_number -= 1;
  EXPECT_EQ(Send(c).reason, RejectReason::kStaleSequence);  // older
  // Sequence numbers are per client: another client may use any number.
  IncomingCommand other = Make("b", WireKind::kRequestControl, 0);
  other.sequence_number = 1;
  EXPECT_TRUE(Send(other).accepted);
  // A rejected command consumes its number.
  IncomingCommand bad = Make("a", WireKind::kPushSpeed, kNan);
  EXPECT_EQ(Send(bad).reason, RejectReason::kNonFinite);
  bad.value = 0.01;
  EXPECT_EQ(Send(bad).reason, RejectReason::kStaleSequence);
}

TEST_F(GateTest, UnknownKindAndWrongSessionAreRejected) {
  IncomingCommand c = Make("a", WireKind::kPause);
  c.kind = 42;
  EXPECT_EQ(Send(c).reason, RejectReason::kUnknownKind);
  c = Make("a", WireKind::kPause);
  c.kind = -1;
  EXPECT_EQ(Send(c).reason, RejectReason::kUnknownKind);
  c = Make("a", WireKind::kPause);
  c.session = "other";
  EXPECT_EQ(Send(c).reason, RejectReason::kWrongSession);
  c = Make("", WireKind::kPause);
  EXPECT_EQ(Send(c).reason, RejectReason::kOutOfRange);
}

TEST_F(GateTest, InstructorTakesControlAndLeadsWithoutIt) {
  ASSERT_TRUE(Send("op", WireKind::kRequestControl, 1).accepted);
  const Verdict take = Send("teacher", WireKind::kRequestControl, 2);
  ASSERT_TRUE(take.accepted);
  EXPECT_EQ(take.revoked, "op");
  EXPECT_TRUE(take.stop_motion);
  EXPECT_EQ(gate_.controller(), "teacher");
  EXPECT_EQ(Send("op", WireKind::kPushSpeed, 0.01).reason, RejectReason::kNotInControl);
  EXPECT_EQ(Send("op", WireKind::kRequestControl, 1).reason, RejectReason::kNotInControl);
  // The instructor hands control to the operator and still leads the rehearsal.
  ASSERT_TRUE(Send("teacher", WireKind::kReleaseControl).accepted);
  EXPECT_EQ(gate_.RoleOf("teacher"), Role::kInstructor);
  ASSERT_TRUE(Send("op", WireKind::kRequestControl, 1).accepted);
  EXPECT_TRUE(Send("op", WireKind::kPushSpeed, 0.01).accepted);
  EXPECT_TRUE(Send("teacher", WireKind::kPause).accepted);
  EXPECT_TRUE(Send("teacher", WireKind::kResume).accepted);
  EXPECT_TRUE(Send("teacher", WireKind::kReset).accepted);
  EXPECT_EQ(Send("teacher", WireKind::kPushSpeed, 0.01).reason, RejectReason::kNotInControl);  // not driving
  // Back to observer: no more pause.
  ASSERT_TRUE(Send("teacher", WireKind::kRequestControl, 0).accepted);
  EXPECT_EQ(Send("teacher", WireKind::kPause).reason, RejectReason::kNotInControl);
}

TEST_F(GateTest, InstructorListRestrictsTheRole) {
  CommandGate gate("s", Limits(), {"teacher"});
  IncomingCommand c = Make("intruder", WireKind::kRequestControl, 2);
  EXPECT_EQ(gate.Check(c, context_).reason, RejectReason::kNotInControl);
  c = Make("teacher", WireKind::kRequestControl, 2);
  EXPECT_TRUE(gate.Check(c, context_).accepted);
  EXPECT_EQ(gate.controller(), "teacher");
}

TEST_F(GateTest, LostClientLosesControl) {
  ASSERT_TRUE(Send("a", WireKind::kRequestControl, 1).accepted);
  EXPECT_FALSE(gate_.ClientLost("b"));
  EXPECT_TRUE(gate_.ClientLost("a"));
  EXPECT_TRUE(gate_.controller().empty());
  EXPECT_TRUE(Send("b", WireKind::kRequestControl, 1).accepted);
}

TEST_F(GateTest, ReleaseStopsTheMotionOfTheController) {
  ASSERT_TRUE(Send("a", WireKind::kRequestControl, 1).accepted);
  const Verdict v = Send("a", WireKind::kReleaseControl);
  EXPECT_TRUE(v.accepted);
  EXPECT_TRUE(v.stop_motion);
  EXPECT_FALSE(Send("b", WireKind::kReleaseControl).stop_motion);  // an observer releasing changes nothing
}

// The tip follows a commanded pose at the limited speed: after n steps it has
// moved min(n v h, d) along the straight line.
TEST(TipLimiter, MovesAtTheLimitedSpeedAndStopsOnTheTarget) {
  physics::CatheterPose start;
  Controls controls = InitialControls(start);
  controls.tip_target.tip_position_m = physics::Vec3(0.003, 0.004, 0.0);  // 5 mm away
  TipLimits limits;
  limits.max_speed_m_per_s = 0.02;
  const double h = 1e-3;
  for (int n = 1; n <= 300; ++n) {
    AdvanceControls(limits, h, &controls);
    const double expected = std::min(n * 0.02 * h, 0.005);
    ASSERT_NEAR(controls.input.tip_pose.tip_position_m.norm(), expected, 1e-15) << n;
  }
  EXPECT_EQ(controls.input.tip_pose.tip_position_m, controls.tip_target.tip_position_m);
  EXPECT_FALSE(ControlsMoving(controls, 0.0));
}

TEST(TipLimiter, TurnsAtTheLimitedRate) {
  Controls controls = InitialControls(physics::CatheterPose{});
  controls.tip_target.tip_orientation = physics::Quat(Eigen::AngleAxisd(0.5, physics::Vec3::UnitX()));
  TipLimits limits;
  limits.max_rate_rad_per_s = 1.0;
  const double h = 1e-3;
  for (int n = 1; n <= 600; ++n) {
    AdvanceControls(limits, h, &controls);
    const double angle = controls.input.tip_pose.tip_orientation.angularDistance(physics::Quat::Identity());
    ASSERT_NEAR(angle, std::min(n * h, 0.5), 1e-9) << n;
  }
}

}  // namespace
}  // namespace coilsim::server
