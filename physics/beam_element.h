#pragma once
// One beam element between nodes a and b: strains, internal force and tangent
// stiffness (paper eq. 1, the internal force F and its derivative dF/dq).
//
// Kinematics (discrete Simo-Reissner rod, one-point quadrature at the midpoint):
//   relative rotation  psi   = Log(R_a^T R_b)               (rad)
//   curvature          kappa = psi / l0                      (1/m)
//   midpoint frame     R_e   = R_a Exp(psi / 2)
//   shear / stretch    Gamma = R_e^T (x_b - x_a) / l0        (1)
// Energy  U = l0/2 [ (Gamma - Gamma0)^T C_G (Gamma - Gamma0) + (kappa - kappa0)^T C_K (kappa - kappa0) ].
// Variations use world-frame spins (R <- Exp(dtheta) R):
//   dpsi     = Jr^-1(psi) R_b^T (dtheta_b - dtheta_a)
//   dtheta_e = dtheta_a + 1/2 R_e Jr(psi/2) dpsi
//   dGamma   = R_e^T (dx_b - dx_a + [d]x dtheta_e) / l0
// so dU = l0 sigma^T B dq exactly, and the generalised internal force is
// f = l0 B^T sigma (forces in N, torques in N m, world frame).
// Departure from the paper: the tangent is the material (Gauss-Newton) part
// K = l0 B^T C B; the geometric part (dB^T/dq sigma) is left out so that the
// system matrix M/h^2 + D/h + K stays symmetric positive definite, as SOFA's
// BeamAdapter does. Statics (statics.h) still converge to the exact
// equilibrium because the force is exact; only the convergence rate changes.
#include <Eigen/Core>

#include "physics/coil_model.h"

namespace coilsim::physics {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

struct ElementStrain {
  Vec3 shear = Vec3::Zero();            // 1, Gamma in the midpoint frame
  Vec3 curvature_per_m = Vec3::Zero();  // 1/m, kappa
};

ElementStrain ComputeStrain(const Vec3& x_a, const Quat& q_a, const Vec3& x_b, const Quat& q_b, double l0);

struct ElementForces {
  double energy_j = 0.0;  // J, elastic energy of the element
  Vec12 force;            // generalised internal force dU/dq: (f_a N, tau_a N m, f_b N, tau_b N m)
  Mat12 stiffness;        // material tangent l0 B^T C B (N/m, N, N m/rad blocks)
};

// Energy, force and tangent of element k of `model` at the given node poses.
void ComputeElementForces(const CoilModel& model, int k, const Vec3& x_a, const Quat& q_a, const Vec3& x_b,
                          const Quat& q_b, ElementForces* out);

// The full tangent d(force)/dq (material and geometric parts) by central
// differences of the exact force along translations and world spins,
// symmetrised. For static solves only (24 force evaluations): the dynamic
// step uses the SPD material tangent.
void ElementFullTangent(const CoilModel& model, int k, const Vec3& x_a, const Quat& q_a, const Vec3& x_b,
                        const Quat& q_b, Mat12* out);

// Energy only (line searches).
double ElementEnergy(const CoilModel& model, int k, const Vec3& x_a, const Quat& q_a, const Vec3& x_b,
                     const Quat& q_b);

}  // namespace coilsim::physics
