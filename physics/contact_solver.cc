#include "physics/contact_solver.h"

#include <Eigen/Dense>
#include <cmath>

namespace coilsim::physics {
namespace {

using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

// Tangential direction angle -> unit friction basis g(phi) = (1, -mu cos, -mu sin),
// so that r = r_n g is on the cone's boundary, opposite the slip (cos, sin).
V3 BoundaryDirection(double mu, double phi) { return V3(1.0, -mu * std::cos(phi), -mu * std::sin(phi)); }

// Sliding solution of u = A r + b with u_n = 0 and u_T = lambda (cos phi, sin phi),
// lambda >= 0, r = r_n g(phi), r_n >= 0. Returns false when none is found.
bool SolveSliding(const M3& a, const V3& b, double mu, double phi0, V3* r) {
  auto evaluate = [&](double phi, double* rn, double* cross, double* dot) {
    const V3 g = BoundaryDirection(mu, phi);
    const double ag_n = a.row(0).dot(g);
    if (!(ag_n > 0.0)) return false;
    *rn = -b[0] / ag_n;
    const V3 u = a * (*rn * g) + b;
    *cross = std::cos(phi) * u[2] - std::sin(phi) * u[1];
    *dot = std::cos(phi) * u[1] + std::sin(phi) * u[2];
    return *rn >= 0.0;
  };
  double rn = 0.0, cross = 0.0, dot = 0.0;
  // Fixed point on the slip direction (exact in one pass when A is isotropic
  // in the tangent plane and uncoupled from the normal).
  double phi = phi0;
  for (int it = 0; it < 50; ++it) {
    if (!evaluate(phi, &rn, &cross, &dot)) break;
    const V3 u = a * (rn * BoundaryDirection(mu, phi)) + b;
    const double next = std::atan2(u[2], u[1]);
    double step = std::remainder(next - phi, 2.0 * M_PI);
    phi += step;
    if (std::abs(step) < 1e-15) {
      if (evaluate(phi, &rn, &cross, &dot) && dot >= 0.0) {
        *r = rn * BoundaryDirection(mu, phi);
        return true;
      }
      break;
    }
  }
  // Fallback: bracket a root of cross(phi) with dot >= 0 on a scan, then bisect.
  const int samples = 72;
  double prev_phi = 0.0, prev_cross = 0.0;
  bool prev_ok = false;
  for (int k = 0; k <= samples; ++k) {
    const double p = 2.0 * M_PI * k / samples;
    double c = 0.0, d = 0.0;
    const bool ok = evaluate(p, &rn, &c, &d) && d >= 0.0;
    if (ok && prev_ok && (c == 0.0 || (c > 0.0) != (prev_cross > 0.0))) {
      double lo = prev_phi, hi = p, clo = prev_cross;
      for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        double cm = 0.0, dm = 0.0;
        if (!evaluate(mid, &rn, &cm, &dm)) break;
        if ((cm > 0.0) == (clo > 0.0)) {
          lo = mid;
          clo = cm;
        } else {
          hi = mid;
        }
      }
      const double root = 0.5 * (lo + hi);
      if (evaluate(root, &rn, &c, &d) && d >= 0.0) {
        *r = rn * BoundaryDirection(mu, root);
        return true;
      }
    }
    prev_phi = p;
    prev_cross = c;
    prev_ok = ok;
  }
  return false;
}

// Exact solution of one contact's problem u = A r + b (open, stick or slide);
// `r` holds the previous value on entry (used only by the fallback).
void SolveLocal(const M3& a, const V3& b, double mu, V3* r) {
  if (b[0] >= 0.0) {  // separating without this contact's force
    r->setZero();
    return;
  }
  const Eigen::PartialPivLU<M3> lu(a);
  const V3 stick = -lu.solve(b);
  if (stick.allFinite() && stick[0] > 0.0 && stick.tail<2>().norm() <= mu * stick[0]) {
    *r = stick;
    return;
  }
  if (mu == 0.0) {  // frictionless: normal force only
    *r = V3(std::max(0.0, -b[0] / a(0, 0)), 0.0, 0.0);
    return;
  }
  const V3 tangent_force = stick.allFinite() ? V3(stick) : V3(*r);
  const double phi0 = std::atan2(-tangent_force[2], -tangent_force[1]);
  V3 slide;
  if (SolveSliding(a, b, mu, phi0, &slide)) {
    *r = slide;
    return;
  }
  // Last resort: a few projected fixed-point steps on the natural map.
  const double rho = 1.0 / std::max(a.diagonal().maxCoeff(), 1e-300);
  for (int it = 0; it < 100; ++it) {
    const V3 u = a * *r + b;
    V3 x = *r - rho * (u + V3(mu * u.tail<2>().norm(), 0.0, 0.0));
    *r = ProjectOntoCone(x, mu);
  }
}

}  // namespace

Eigen::Vector3d ProjectOntoCone(const Eigen::Vector3d& x, double mu) {
  const double n = x[0];
  const double t = x.tail<2>().norm();
  if (t <= mu * n) return x;                       // inside the cone
  if (mu * t <= -n) return Eigen::Vector3d::Zero();  // inside the polar cone
  const double rn = (n + mu * t) / (1.0 + mu * mu);
  Eigen::Vector3d p;
  p[0] = rn;
  p.tail<2>() = t > 0.0 ? Eigen::Vector2d(mu * rn * x.tail<2>() / t) : Eigen::Vector2d::Zero();
  return p;
}

double NaturalMapResidual(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& mu,
                          const Eigen::Ref<const Eigen::VectorXd>& r, const Eigen::Ref<const Eigen::VectorXd>& u) {
  double sum = 0.0;
  for (Eigen::Index c = 0; c < mu.size(); ++c) {
    const V3 rc = r.segment<3>(3 * c);
    const V3 uc = u.segment<3>(3 * c);
    const double m = mu[c];
    const V3 modified(uc[0] + m * uc.tail<2>().norm(), uc[1], uc[2]);
    sum += (rc - ProjectOntoCone(rc - modified, m)).squaredNorm();
  }
  return std::sqrt(sum) / (1.0 + q.norm());
}

double NaturalMapResidual(const LocalContactProblem& problem, const Eigen::VectorXd& r, const Eigen::VectorXd& u) {
  return NaturalMapResidual(problem.q, problem.mu, r, u);
}

ContactSolverStats SolveContacts(const LocalContactProblem& problem, const ContactSolverParams& params,
                                 Eigen::VectorXd* r, Eigen::VectorXd* u) {
  const int m = problem.contact_count;
  if (r->size() != 3 * m || !r->allFinite()) r->setZero(3 * m);
  u->resize(3 * m);
  return SolveContacts(problem.w, problem.q, problem.mu, params, *r, *u);
}

ContactSolverStats SolveContacts(const Eigen::Ref<const Eigen::MatrixXd>& w, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& mu, const ContactSolverParams& params,
                                 Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> u) {
  const Eigen::Index m = mu.size();
  if (!r.allFinite()) r.setZero();
  u.noalias() = w * r;
  u += q;
  ContactSolverStats stats;
  stats.residual = NaturalMapResidual(q, mu, r, u);
  while (stats.residual > params.tolerance && stats.iterations < params.max_iterations) {
    for (Eigen::Index c = 0; c < m; ++c) {
      const M3 a = w.block<3, 3>(3 * c, 3 * c);
      const V3 old = r.segment<3>(3 * c);
      const V3 b = u.segment<3>(3 * c) - a * old;  // free displacement of this contact, others fixed
      V3 rc = old;
      SolveLocal(a, b, mu[c], &rc);
      const V3 delta = rc - old;
      if (delta.squaredNorm() > 0.0) {
        r.segment<3>(3 * c) = rc;
        u.noalias() += w.middleCols<3>(3 * c) * delta;
      }
    }
    ++stats.iterations;
    // Recompute u from scratch now and then so round-off does not drift.
    if (stats.iterations % 50 == 0) {
      u.noalias() = w * r;
      u += q;
    }
    stats.residual = NaturalMapResidual(q, mu, r, u);
    if (!std::isfinite(stats.residual)) {
      stats.status = ContactSolverStatus::kNonFinite;
      return stats;
    }
  }
  u.noalias() = w * r;
  u += q;
  stats.residual = NaturalMapResidual(q, mu, r, u);
  stats.status = stats.residual <= params.tolerance ? ContactSolverStatus::kConverged
                                                     : ContactSolverStatus::kMaxIterations;
  for (Eigen::Index c = 0; c < m; ++c) {
    const V3 rc = r.segment<3>(3 * c);
    if (rc[0] <= 0.0) {
      ++stats.open;
    } else if (rc.tail<2>().norm() < mu[c] * rc[0] * (1.0 - 1e-9)) {
      ++stats.sticking;
    } else {
      ++stats.sliding;
    }
  }
  return stats;
}

}  // namespace coilsim::physics
