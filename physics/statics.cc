#include "physics/statics.h"

#include <cmath>

namespace coilsim::physics {
namespace {

void ClampRowsAndColumns(const std::vector<uint8_t>& clamped, BlockTridiagonal* k, Eigen::VectorXd* r) {
  const int n = k->block_count();
  for (int i = 0; i < n; ++i) {
    if (!clamped[i]) continue;
    k->diag(i).setIdentity();
    if (i > 0) k->upper(i - 1).setZero();
    if (i + 1 < n) k->upper(i).setZero();
    r->segment<6>(6 * i).setZero();
  }
}

}  // namespace

StaticResult SolveStatic(const CoilModel& model, const std::vector<uint8_t>& clamped, const StaticLoad& load,
                         const StaticOptions& options, CoilPose* pose) {
  const int n = model.node_count;
  StaticResult result;
  BlockTridiagonal k;
  k.Resize(n);
  Eigen::VectorXd force(6 * n), step(6 * n), ext(6 * n);
  std::vector<Vec3> phi(n, Vec3::Zero());  // accumulated rotations

  double load_scale = 0.0;
  for (int i = 0; i < n; ++i) load_scale += load.force_n[i].norm() + load.torque_n_m[i].norm();

  auto potential = [&](const CoilPose& p, const std::vector<Vec3>& angles) {
    double value = ChainEnergy(model, p);
    for (int i = 0; i < n; ++i) value -= ext.segment<3>(6 * i).dot(p.x_m[i]) + ext.segment<3>(6 * i + 3).dot(angles[i]);
    return value;
  };

  for (int inc = 1; inc <= options.load_increments; ++inc) {
    const double fraction = static_cast<double>(inc) / options.load_increments;
    for (int i = 0; i < n; ++i) {
      ext.segment<3>(6 * i) = fraction * load.force_n[i];
      ext.segment<3>(6 * i + 3) = fraction * load.torque_n_m[i];
    }
    bool converged = false;
    while (result.iterations < options.max_iterations) {
      // Newton on the full tangent; where it is not positive definite (away
      // from a stable equilibrium) the SPD material tangent takes over.
      k.SetZero();
      AssembleChainFullTangent(model, *pose, &force, &k);
      Eigen::VectorXd residual = ext - force;
      ClampRowsAndColumns(clamped, &k, &residual);
      if (!k.Factorize()) {
        k.SetZero();
        AssembleChain(model, *pose, &force, &k);
        ClampRowsAndColumns(clamped, &k, &residual);
        if (!k.Factorize()) break;
      }
      const double scale = std::max(load_scale * fraction, 1e-300) + 1e-300;
      result.residual = residual.norm() / scale;
      if (result.residual < options.tolerance) {
        converged = true;
        break;
      }
      ++result.iterations;
      step = residual;
      k.Solve(&step);
      // The residual has a round-off floor (about eps EA per element, which
      // can exceed tolerance x load for light loads), so a Newton step that
      // no longer moves the nodes also ends the iteration.
      double max_dx = 0.0, max_dtheta = 0.0;
      for (int i = 0; i < n; ++i) {
        max_dx = std::max(max_dx, step.segment<3>(6 * i).cwiseAbs().maxCoeff());
        max_dtheta = std::max(max_dtheta, step.segment<3>(6 * i + 3).cwiseAbs().maxCoeff());
      }
      if (max_dx <= 1e-12 * model.length_m && max_dtheta <= 1e-12) {
        ApplyIncrement(step, 1.0, pose);
        converged = true;
        break;
      }
      // Armijo backtracking on the total potential.
      const double slope = -residual.dot(step);
      const double p0 = potential(*pose, phi);
      double alpha = 1.0;
      CoilPose trial = *pose;
      std::vector<Vec3> trial_phi = phi;
      for (int ls = 0; ls < 30; ++ls) {
        trial = *pose;
        ApplyIncrement(step, alpha, &trial);
        for (int i = 0; i < n; ++i) trial_phi[i] = phi[i] + alpha * step.segment<3>(6 * i + 3);
        // The round-off allowance lets Newton finish once the potential
        // no longer changes measurably.
        if (potential(trial, trial_phi) <= p0 + 1e-4 * alpha * slope + 1e-13 * std::abs(p0)) break;
        alpha *= 0.5;
      }
      *pose = trial;
      phi = trial_phi;
    }
    if (!converged) {
      result.converged = false;
      return result;
    }
  }
  result.converged = true;
  return result;
}

}  // namespace coilsim::physics
