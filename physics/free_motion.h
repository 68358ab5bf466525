#pragma once
// Free motion (paper eq. 1 with f = 0), backward Euler with one linearisation
// of the internal forces per step:
//   (M/h^2 + D/h + K) dq = p - F(q) + M v / h,   D = alpha M + beta K,
// then q <- q (+) dq, v <- dq / h. M holds the lumped node masses and the
// node rotational inertia R diag(rho l I, rho l I, rho l J) R^T (gyroscopic
// terms are left out: they are below 1e-12 of the elastic terms here). Held
// nodes are Dirichlet rows: their dq is the catheter's motion. The matrix is
// block tridiagonal (6x6 blocks) and solved in O(N).
//
// Departure from the paper, a safeguard: that linear solve is the first
// Newton step on the incremental potential of backward Euler
//   Phi(dq) = 1/(2h^2) |dq - h v|_M^2 + 1/(2h) dq^T D dq + U(q (+) dq) - p . dq,
// and when the full step would raise Phi (a strongly nonlinear step, e.g. a
// straight coil released at once) the free part of dq is halved until Phi
// decreases (at most 10 times). In a gentle deployment the full step is
// always taken, i.e. exactly the paper's single linearisation; the count of
// shortened steps is reported.
#include "physics/sim.h"

namespace coilsim::physics {

// Returns the status; on kOk the active coil is advanced by one step.
StepStatus FreeMotion(const SimModel& model, SimData* data);

}  // namespace coilsim::physics
