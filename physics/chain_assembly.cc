#include "physics/chain_assembly.h"

namespace coilsim::physics {

double AssembleChain(const CoilModel& model, const CoilPose& pose, Eigen::VectorXd* force,
                     BlockTridiagonal* stiffness, const std::vector<uint8_t>* held) {
  force->setZero(6 * model.node_count);
  double energy = 0.0;
  ElementForces ef;
  for (int k = 0; k < model.element_count; ++k) {
    if (held != nullptr && (*held)[k] && (*held)[k + 1]) {
      energy += ElementEnergy(model, k, pose.x_m[k], pose.q[k], pose.x_m[k + 1], pose.q[k + 1]);
      continue;
    }
    ComputeElementForces(model, k, pose.x_m[k], pose.q[k], pose.x_m[k + 1], pose.q[k + 1], &ef);
    energy += ef.energy_j;
    force->segment<12>(6 * k) += ef.force;
    if (stiffness != nullptr) {
      stiffness->diag(k) += ef.stiffness.block<6, 6>(0, 0);
      stiffness->diag(k + 1) += ef.stiffness.block<6, 6>(6, 6);
      stiffness->upper(k) += ef.stiffness.block<6, 6>(0, 6);
    }
  }
  return energy;
}

double AssembleChainFullTangent(const CoilModel& model, const CoilPose& pose, Eigen::VectorXd* force,
                                BlockTridiagonal* stiffness) {
  const double energy = AssembleChain(model, pose, force, nullptr);
  Mat12 k;
  for (int e = 0; e < model.element_count; ++e) {
    ElementFullTangent(model, e, pose.x_m[e], pose.q[e], pose.x_m[e + 1], pose.q[e + 1], &k);
    stiffness->diag(e) += k.block<6, 6>(0, 0);
    stiffness->diag(e + 1) += k.block<6, 6>(6, 6);
    stiffness->upper(e) += k.block<6, 6>(0, 6);
  }
  return energy;
}

double ChainEnergy(const CoilModel& model, const CoilPose& pose, const std::vector<uint8_t>* held) {
  double energy = 0.0;
  for (int k = 0; k < model.element_count; ++k) {
    if (held != nullptr && (*held)[k] && (*held)[k + 1]) continue;
    energy += ElementEnergy(model, k, pose.x_m[k], pose.q[k], pose.x_m[k + 1], pose.q[k + 1]);
  }
  return energy;
}

void ApplyIncrement(const Eigen::VectorXd& dq, double scale, CoilPose* pose) {
  const int n = static_cast<int>(pose->x_m.size());
  for (int i = 0; i < n; ++i) {
    pose->x_m[i] += scale * dq.segment<3>(6 * i);
    pose->q[i] = (ExpQuat(scale * dq.segment<3>(6 * i + 3)) * pose->q[i]).normalized();
  }
}

}  // namespace coilsim::physics
