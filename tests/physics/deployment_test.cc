// A coil pushed out of the catheter into free space, and an undriven coil.
#include <cmath>

#include <gtest/gtest.h>

#include "physics/shape_compare.h"
#include "physics/step.h"

namespace coilsim::physics {
namespace {

SimModel MakeModel(RestShapeKind kind) {
  SimModel model;
  CoilSpec spec;
  spec.shape.kind = kind;
  spec.shape.length_m = 0.1;
  spec.shape.loop_diameter_m = 6e-3;
  spec.shape.pitch_m = 0.254e-3;
  spec.shape.element_count = 200;
  CoilModel coil;
  std::string error;
  EXPECT_TRUE(BuildCoilModel(spec, &coil, &error)) << error;
  model.coils.push_back(coil);
  model.time_step_s = 1e-3;
  model.contact.enabled = false;  // the mechanics alone (the 3D rest shape crosses itself)
  return model;
}

bool AllFinite(const CoilData& coil) {
  for (size_t i = 0; i < coil.pose.x_m.size(); ++i) {
    if (!coil.pose.x_m[i].allFinite() || !coil.pose.q[i].coeffs().allFinite()) return false;
  }
  return true;
}

class FreeDeployment : public ::testing::TestWithParam<RestShapeKind> {};

// Pushed out at 10 mm/s until fully deployed, then left to settle for 1 s:
// the coil takes back its rest shape (up to a rigid motion).
TEST_P(FreeDeployment, RecoversRestShape) {
  const SimModel model = MakeModel(GetParam());
  SimData data;
  std::string error;
  ASSERT_TRUE(MakeSimData(model, CatheterPose{}, &data, &error)) << error;
  StepInput input;
  input.push_speed_m_per_s = 0.01;
  const double d_loop = model.coils[0].spec.shape.loop_diameter_m;
  int steps = 0;
  while (data.catheter.deployed_length_m < model.coils[0].length_m && steps < 20000) {
    Step(model, input, &data);
    ASSERT_EQ(data.stats.status, StepStatus::kOk) << "step " << data.step;
    ++steps;
  }
  EXPECT_NEAR(data.catheter.deployed_length_m, 0.1, 1e-12);
  EXPECT_NEAR(data.time_s, 10.0, 2e-3);
  input.push_speed_m_per_s = 0.0;
  for (int i = 0; i < 1000; ++i) Step(model, input, &data);
  ASSERT_TRUE(AllFinite(data.coils[0]));
  EXPECT_EQ(data.counters.recoveries, 0);
  const double rms = RigidAlignedRms(model.coils[0].rest_positions_m, data.coils[0].pose.x_m);
  EXPECT_LT(rms, 0.01 * d_loop) << "RMS " << rms * 1e6 << " um";
}

INSTANTIATE_TEST_SUITE_P(Shapes, FreeDeployment, ::testing::Values(RestShapeKind::kHelical, RestShapeKind::kThreeD),
                         [](const ::testing::TestParamInfo<RestShapeKind>& param_info) {
                           return param_info.param == RestShapeKind::kHelical ? std::string("Helical")
                                                                         : std::string("ThreeD");
                         });

// A fully deployed coil released straight, held only at its proximal end and
// left alone: 1e4 steps of 1 ms, no non-finite value, total energy never grows.
TEST(UndrivenCoil, EnergyNeverGrows) {
  const SimModel model = MakeModel(RestShapeKind::kHelical);
  SimData data;
  std::string error;
  ASSERT_TRUE(MakeSimData(model, CatheterPose{}, &data, &error)) << error;
  // Everything outside the tip, still straight: large elastic energy.
  data.catheter.deployed_length_m = model.coils[0].length_m;
  CoilData& coil = data.coils[0];
  for (int i = 0; i < model.coils[0].node_count; ++i) {
    coil.pose.x_m[i] = HeldPosition(data.catheter, model.coils[0].arc_position_m[i]);
  }
  StepInput input;  // no push, no rotation, tip fixed
  double previous = ActiveCoilEnergy(model, data);
  const double initial = previous;
  double worst_rise = 0.0;
  for (int i = 0; i < 10000; ++i) {
    Step(model, input, &data);
    ASSERT_EQ(data.stats.status, StepStatus::kOk) << "step " << i;
    ASSERT_TRUE(AllFinite(coil)) << "step " << i;
    const double energy = ActiveCoilEnergy(model, data);
    worst_rise = std::max(worst_rise, energy - previous);
    previous = energy;
  }
  // Round-off allowance: 1e-12 of the initial energy.
  EXPECT_LE(worst_rise, 1e-12 * initial) << "initial " << initial << " J";
  EXPECT_LT(previous, 1e-6 * initial);
}

}  // namespace
}  // namespace coilsim::physics
