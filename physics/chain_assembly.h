#pragma once
// Assembly of the internal forces and tangent stiffness of a whole coil (a
// chain of beam elements) into a global force vector and a block-tridiagonal
// matrix. Node DOF order: (x, y, z, theta_x, theta_y, theta_z) per node.
#include <vector>

#include <Eigen/Core>

#include "physics/beam_element.h"
#include "physics/block_tridiagonal.h"

namespace coilsim::physics {

// Node poses of one coil.
struct CoilPose {
  std::vector<Vec3> x_m;  // m, node positions in W (N + 1)
  std::vector<Quat> q;    // 1, node frames to W (N + 1)
};

// Adds the tangent K into `stiffness` (not cleared) when it is not null, and
// writes the generalised internal force dU/dq into `force` (6 (N + 1)).
// Returns the elastic energy (J).
double AssembleChain(const CoilModel& model, const CoilPose& pose, Eigen::VectorXd* force,
                     BlockTridiagonal* stiffness);

// Like AssembleChain, with the full (material + geometric) tangent of
// ElementFullTangent; for static solves.
double AssembleChainFullTangent(const CoilModel& model, const CoilPose& pose, Eigen::VectorXd* force,
                                BlockTridiagonal* stiffness);

// Elastic energy alone (J).
double ChainEnergy(const CoilModel& model, const CoilPose& pose);

// Applies a generalised increment dq (6 (N + 1)): x += dx, q <- Exp(dtheta) q.
void ApplyIncrement(const Eigen::VectorXd& dq, double scale, CoilPose* pose);

}  // namespace coilsim::physics
