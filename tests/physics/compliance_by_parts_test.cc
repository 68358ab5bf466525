// The main solve with W formed by parts (ContactParams::compliance_form;
// every diagonal block, a block column only where the solver asks for it)
// against W formed whole: the same step to round-off.
#include <cmath>

#include <gtest/gtest.h>

#include "physics/step.h"
#include "tests/physics/walls.h"

namespace coilsim::physics {
namespace {

using test_walls::BumpySphere;
using test_walls::CoilInWall;

// A helical coil pushed into a 5 mm sphere at 20 mm/s (contacts with the
// wall and between its turns); at three stages, one step taken both ways
// from the same state. (Over several steps the two ways part by up to
// 0.6 um: the round-off of one step, 1e-16 m, tips discrete choices of later
// ones, such as which contacts a projection pass takes, as any change of
// round-off does.) The whole W in double, as by parts; and the same step
// with the whole W's sweeps in single precision (the default) is within
// 1 nm of it (1.7e-11 m when written).
TEST(ComplianceByParts, GivesTheStepOfTheWholeW) {
  SimModel whole = CoilInWall(RestShapeKind::kHelical, 0.04, 80, 2.5e-3, BumpySphere(2.5e-3, 3, 0.05, 7));
  whole.contact.compliance_form = ComplianceForm::kWhole;
  SimModel single = whole;
  whole.contact.single_precision_w = false;
  SimModel parts = whole;
  parts.contact.compliance_form = ComplianceForm::kByParts;
  CatheterPose tip;
  tip.tip_position_m = Vec3(0, 0, -1.5e-3);
  StepInput input;
  input.tip_pose = tip;
  input.push_speed_m_per_s = 0.02;
  for (const int stage : {600, 1250, 1700}) {
    // Two runs to the same state (deterministic), one for each way.
    SimData a, b, c;
    for (SimData* d : {&a, &b, &c}) {
      std::string error;
      ASSERT_TRUE(MakeSimData(whole, tip, d, &error)) << error;
      for (int i = 0; i < stage; ++i) Step(whole, input, d);
    }
    Step(whole, input, &a);
    Step(parts, input, &b);
    Step(single, input, &c);
    ASSERT_EQ(a.stats.status, StepStatus::kOk);
    ASSERT_EQ(c.stats.status, StepStatus::kOk);
    ASSERT_EQ(b.stats.status, StepStatus::kOk);
    const ContactStepStats& sa = a.contact_stats;
    const ContactStepStats& sb = b.contact_stats;
    EXPECT_GE(sa.count, 10) << "stage " << stage;
    EXPECT_EQ(sb.count, sa.count);
    EXPECT_EQ(sb.iterations, sa.iterations);
    EXPECT_EQ(sb.sticking, sa.sticking);
    EXPECT_EQ(sb.sliding, sa.sliding);
    EXPECT_GT(sa.sticking + sa.sliding, 0);
    // Only the columns of contacts that carried a force at some sweep.
    EXPECT_EQ(sa.w_columns, sa.count);
    EXPECT_GE(sb.w_columns, sb.sticking + sb.sliding);
    EXPECT_LT(sb.w_columns, sb.count);
    double largest = 0.0;         // m, largest node distance between the two ways
    double largest_single = 0.0;  // m, the same between W in double and in single precision
    for (size_t k = 0; k < a.coils[0].pose.x_m.size(); ++k) {
      largest = std::max(largest, (a.coils[0].pose.x_m[k] - b.coils[0].pose.x_m[k]).norm());
      largest_single = std::max(largest_single, (a.coils[0].pose.x_m[k] - c.coils[0].pose.x_m[k]).norm());
    }
    EXPECT_LT(largest, 1e-12) << "stage " << stage;
    EXPECT_LT(largest_single, 1e-9) << "stage " << stage;
  }
}

}  // namespace
}  // namespace coilsim::physics
