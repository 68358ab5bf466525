#pragma once
// Distance between two node sets once rigid motion is removed (Kabsch / Horn:
// the rotation and translation minimising the RMS distance, by SVD).
#include <vector>

#include "physics/rotation.h"

namespace coilsim::physics {

// RMS distance (m) between `a` and the best rigid placement of `b` onto `a`.
double RigidAlignedRms(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

}  // namespace coilsim::physics
