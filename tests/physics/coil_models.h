#pragma once
// Coils for the physics tests: a helical coil built from its spec, and a model
// of it alone without contacts (the mechanics alone).
#include <string>

#include <gtest/gtest.h>

#include "physics/sim.h"

namespace coilsim::physics::test_coils {

// A helical coil of `length_m` (m) in `element_count` beams, the spec's other defaults.
inline CoilModel HelicalCoil(double length_m, int element_count) {
  CoilSpec spec;
  spec.shape.kind = RestShapeKind::kHelical;
  spec.shape.length_m = length_m;
  spec.shape.element_count = element_count;
  CoilModel coil;
  std::string error;
  EXPECT_TRUE(BuildCoilModel(spec, &coil, &error)) << error;
  return coil;
}

// The 40 mm, 80-beam helical coil alone, contacts disabled.
inline SimModel HelicalCoilWithoutContacts() {
  SimModel model;
  model.coils.push_back(HelicalCoil(0.04, 80));
  model.contact.enabled = false;
  return model;
}

}  // namespace coilsim::physics::test_coils
