#pragma once
// Assembly of the internal forces and tangent stiffness of a whole coil (a
// chain of beam elements) into a global force vector and a block-tridiagonal
// matrix. Node DOF order: (x, y, z, theta_x, theta_y, theta_z) per node.
#include <cstdint>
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
// Returns the elastic energy (J). With `held` (1 per node), an element
// between two held nodes adds its energy alone: the rows of held nodes are
// replaced by their prescribed increments (FreeMotion), so neither their
// force nor their stiffness is read (both are left out of `force` and
// `stiffness`), and the rows of free nodes do not depend on such elements.
double AssembleChain(const CoilModel& model, const CoilPose& pose, Eigen::VectorXd* force,
                     BlockTridiagonal* stiffness, const std::vector<uint8_t>* held = nullptr);

// Like AssembleChain, with the full (material + geometric) tangent of
// ElementFullTangent; for static solves.
double AssembleChainFullTangent(const CoilModel& model, const CoilPose& pose, Eigen::VectorXd* force,
                                BlockTridiagonal* stiffness);

// Elastic energy alone (J). With `held`, of the elements that have a free
// node (those an increment of the free nodes changes).
double ChainEnergy(const CoilModel& model, const CoilPose& pose, const std::vector<uint8_t>* held = nullptr);

// Applies a generalised increment dq (6 (N + 1)): x += dx, q <- Exp(dtheta) q.
void ApplyIncrement(const Eigen::VectorXd& dq, double scale, CoilPose* pose);

}  // namespace coilsim::physics
