#pragma once
// Static equilibrium of one coil under dead loads: minimises the total
// potential U(q) - sum f_i . x_i - sum tau_i . phi_i by Newton steps on the
// SPD material tangent with an Armijo backtracking line search on that
// potential. Used to check the beam against closed forms (cantilevers, pure
// moment). phi_i is the accumulated rotation of node i (the sum of its spin
// increments), which is the exact potential of a constant torque only when
// the node rotates about a fixed axis (planar problems).
#include <cstdint>
#include <vector>

#include "physics/chain_assembly.h"

namespace coilsim::physics {

struct StaticLoad {
  std::vector<Vec3> force_n;     // N, dead force per node, in W (N + 1)
  std::vector<Vec3> torque_n_m;  // N m, constant torque per node, in W (N + 1)
};

struct StaticOptions {
  int max_iterations = 20000;
  double tolerance = 1e-10;  // 1, residual norm relative to (|load| + internal force scale)
  int load_increments = 10;  // 1, the load is applied in this many equal steps
};

struct StaticResult {
  bool converged = false;
  int iterations = 0;      // 1, Newton iterations over all increments
  double residual = 0.0;   // 1, final relative residual
};

// `clamped[i]` != 0 fixes node i at its pose in `pose`.
StaticResult SolveStatic(const CoilModel& model, const std::vector<uint8_t>& clamped, const StaticLoad& load,
                         const StaticOptions& options, CoilPose* pose);

}  // namespace coilsim::physics
