#include "physics/contact_solver.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace coilsim::physics {
namespace {

using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

// The slip angle phi gives the cone's boundary direction g(phi) = (1, -mu cos
// phi, -mu sin phi): r = r_n g is on the boundary, opposite the slip (cos, sin).
//
// Sliding solution of u = A r + b with u_n = 0 and u_T = lambda (cos phi, sin phi),
// lambda >= 0, r = r_n g(phi), r_n >= 0. Returns false when none is found.
// The slip angle phi is the root of cross(phi) = (cos, sin) x u_T(phi) with
// dot(phi) = (cos, sin) . u_T >= 0. Newton's method (derivative in closed
// form) from phi0 (the direction opposite the stick solution's tangential
// force, or the slip angle of the last sweep: usually next to the root)
// finds it in a few evaluations; failing that (unless `newton_only`), a scan
// outward from phi0 brackets a root and false position (Illinois) refines
// it. `phi_out` receives the slip angle found.
bool SolveSliding(const M3& a, const V3& b, double mu, double phi0, bool newton_only, V3* r, double* phi_out) {
  struct Sample {
    bool ok = false;  // r_n >= 0 with a positive normal compliance along g
    double rn = 0.0, cross = 0.0, dot = 0.0;
    double slope = 0.0;  // d cross / d phi
    double c = 0.0, s = 0.0;  // cos phi, sin phi
  };
  auto evaluate = [&](double phi) {
    Sample e;
    const double c = std::cos(phi), s = std::sin(phi);
    e.c = c;
    e.s = s;
    const V3 g(1.0, -mu * c, -mu * s);
    const V3 dg(0.0, mu * s, -mu * c);  // d g / d phi
    const double ag_n = a.row(0).dot(g);
    if (!(ag_n > 0.0)) return e;
    e.rn = -b[0] / ag_n;
    const double drn = b[0] * a.row(0).dot(dg) / (ag_n * ag_n);
    const V3 ag = a * g;
    const V3 u = e.rn * ag + b;
    const V3 du = drn * ag + e.rn * (a * dg);
    e.cross = c * u[2] - s * u[1];
    e.dot = c * u[1] + s * u[2];
    e.slope = -s * u[2] + c * du[2] - c * u[1] - s * du[1];
    e.ok = e.rn >= 0.0;
    return e;
  };
  auto accept = [&](double phi, const Sample& e) {
    if (!e.ok || e.dot < 0.0) return false;
    *r = e.rn * V3(1.0, -mu * e.c, -mu * e.s);  // g(phi), from the evaluation's sines
    *phi_out = phi;
    return true;
  };
  // The cross product's scale, for the convergence test.
  const double scale = std::max(b.tail<2>().norm() + mu * std::abs(b[0]) * a.norm() / std::max(a(0, 0), 1e-300), 1e-300);
  const double tiny = 1e-14 * scale;

  // Newton, the derivative in closed form (Sample::slope).
  double phi = phi0;
  for (int it = 0; it < 12; ++it) {
    const Sample e = evaluate(phi);
    if (!e.ok) break;
    if (std::abs(e.cross) <= tiny) {
      if (accept(phi, e)) return true;
      break;
    }
    if (!(std::abs(e.slope) > 0.0)) break;
    const double step = std::clamp(-e.cross / e.slope, -0.5, 0.5);
    phi += step;
    if (std::abs(step) < 1e-13) {
      const Sample f = evaluate(phi);
      if (accept(phi, f)) return true;
      break;
    }
  }

  if (newton_only) return false;
  // Bracket outward from phi0, alternately on either side, then Illinois.
  const int samples = 72;
  const double h = 2.0 * M_PI / samples;
  for (int side = 0; side < 2; ++side) {
    const double dir = side == 0 ? 1.0 : -1.0;
    double prev_phi = phi0;
    Sample prev = evaluate(phi0);
    for (int k = 1; k <= samples; ++k) {
      const double p = phi0 + dir * h * k;
      const Sample e = evaluate(p);
      const bool usable = e.ok && e.dot >= 0.0 && prev.ok && prev.dot >= 0.0;
      if (usable && (e.cross == 0.0 || (e.cross > 0.0) != (prev.cross > 0.0))) {
        double x0 = prev_phi, f0 = prev.cross, x1 = p, f1 = e.cross;
        int stale = 0;  // which end stayed twice (Illinois halving)
        for (int it = 0; it < 100; ++it) {
          const double x = f1 != f0 ? x1 - f1 * (x1 - x0) / (f1 - f0) : 0.5 * (x0 + x1);
          const Sample m = evaluate(x);
          if (!m.ok) break;
          if (std::abs(m.cross) <= tiny || std::abs(x1 - x0) < 1e-14) {
            if (accept(x, m)) return true;
            break;
          }
          if ((m.cross > 0.0) == (f1 > 0.0)) {
            x1 = x;
            f1 = m.cross;
            if (stale == 1) f0 *= 0.5;
            stale = 1;
          } else {
            x0 = x;
            f0 = m.cross;
            if (stale == 0) f1 *= 0.5;
            stale = 0;
          }
        }
      }
      prev_phi = p;
      prev = e;
    }
  }
  return false;
}

// Exact solution of one contact's problem u = A r + b (open, stick or slide;
// `lu`: A's factors); `r` holds the previous value on entry (used only by the
// fallback). `slip_angle`: on entry the contact's slip angle in the last
// sweep (NaN: none), where the sliding solution is looked for first; on exit
// the slip angle of this solution (NaN unless it slides).
void SolveLocal(const M3& a, const Eigen::PartialPivLU<M3>& lu, const V3& b, double mu, V3* r, double* slip_angle) {
  const double hint = *slip_angle;
  *slip_angle = std::numeric_limits<double>::quiet_NaN();
  if (b[0] >= 0.0) {  // separating without this contact's force
    r->setZero();
    return;
  }
  const V3 stick = -lu.solve(b);
  if (stick.allFinite() && stick[0] > 0.0 && stick.tail<2>().norm() <= mu * stick[0]) {
    *r = stick;
    return;
  }
  if (mu == 0.0) {  // frictionless: normal force only
    *r = V3(std::max(0.0, -b[0] / a(0, 0)), 0.0, 0.0);
    return;
  }
  V3 slide;
  // From the slip angle of the last sweep (the problem moved little since)
  // by Newton's method alone; failing that, from the stick solution's
  // direction, bracketing if Newton fails again.
  bool found = std::isfinite(hint) && SolveSliding(a, b, mu, hint, /*newton_only=*/true, &slide, slip_angle);
  if (!found) {
    const V3 tangent_force = stick.allFinite() ? V3(stick) : V3(*r);
    const double phi0 = std::atan2(-tangent_force[2], -tangent_force[1]);
    found = SolveSliding(a, b, mu, phi0, /*newton_only=*/false, &slide, slip_angle);
  }
  if (found) {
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

namespace {

// The natural map's squared norm, contact by contact, until the sum passes
// `limit` (its terms are >= 0: a sum that passed it stays above it). A NaN
// term never passes the test; one after the stop is caught by the caller.
double NaturalMapSquaredSum(const Eigen::Ref<const Eigen::VectorXd>& mu, const Eigen::Ref<const Eigen::VectorXd>& r,
                            const Eigen::Ref<const Eigen::VectorXd>& u, double limit) {
  double sum = 0.0;
  for (Eigen::Index c = 0; c < mu.size(); ++c) {
    const V3 rc = r.segment<3>(3 * c);
    const V3 uc = u.segment<3>(3 * c);
    const double m = mu[c];
    const V3 modified(uc[0] + m * uc.tail<2>().norm(), uc[1], uc[2]);
    sum += (rc - ProjectOntoCone(rc - modified, m)).squaredNorm();
    if (sum > limit) break;
  }
  return sum;
}

// NaturalMapResidual's value where it is at most `tolerance`; otherwise
// some value above it. The sweeps only ask which side it lies on: they make
// the same decisions as with the whole sum, which most sweeps need only a
// few contacts of. `scale`: 1 + |q|.
double ResidualOrAbove(const Eigen::Ref<const Eigen::VectorXd>& mu, const Eigen::Ref<const Eigen::VectorXd>& r,
                       const Eigen::Ref<const Eigen::VectorXd>& u, double scale, double tolerance) {
  const double limit = tolerance * scale * tolerance * scale * (1.0 + 1e-9);  // above the round-off of the test
  const double sum = NaturalMapSquaredSum(mu, r, u, limit);
  // Stopped early, the sum has not seen every contact: a non-finite force or
  // displacement among the rest still makes the residual NaN, as the whole
  // sum would.
  if (sum > limit && !(r.allFinite() && u.allFinite())) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(sum) / scale;
}

}  // namespace

double NaturalMapResidual(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& mu,
                          const Eigen::Ref<const Eigen::VectorXd>& r, const Eigen::Ref<const Eigen::VectorXd>& u) {
  return std::sqrt(NaturalMapSquaredSum(mu, r, u, std::numeric_limits<double>::infinity())) / (1.0 + q.norm());
}

double NaturalMapResidual(const LocalContactProblem& problem, const Eigen::VectorXd& r, const Eigen::VectorXd& u) {
  return NaturalMapResidual(problem.q, problem.mu, r, u);
}

int MostChanged(const double* change, const int* candidates, int n, int k, int* order) {
  // One pass keeping the k largest so far in order[0, kept), largest first
  // (insertion: k is about 10, and after the first few candidates most fail
  // the test against the smallest kept). Equal changes: the earlier
  // candidate stays (nth_element, used before, left that to the library).
  if (k <= 0) return 0;
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const int c = candidates[i];
    const double v = change[c];
    if (!(v > 0.0)) continue;  // unchanged (or NaN): never chosen
    if (kept == k && !(v > change[order[kept - 1]])) continue;
    int j = kept < k ? kept++ : kept - 1;  // the smallest kept drops out when full
    while (j > 0 && v > change[order[j - 1]]) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = c;
  }
  std::sort(order, order + kept);
  return kept;
}

ContactSolverStats SolveContacts(const LocalContactProblem& problem, const ContactSolverParams& params,
                                 Eigen::VectorXd* r, Eigen::VectorXd* u) {
  const int m = problem.contact_count;
  if (r->size() != 3 * m || !r->allFinite()) r->setZero(3 * m);
  u->resize(3 * m);
  return SolveContacts(problem.w, problem.q, problem.mu, params, *r, *u);
}

namespace detail {

// Most of a tail step's solve (perf: the column updates are 27 % of a step
// at 125 contacts). Compiled twice, for AVX2 (four doubles an instruction)
// and for the baseline (two), the processor's chosen once when the program
// loads; neither has fused multiply-adds (nor contracts them:
// -ffp-contract=off, physics/CMakeLists.txt), so both give the same sums
// to the bit. Elsewhere than on x86-64 with GCC or Clang, the one
// baseline build.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define COILSIM_CLONES_FOR_AVX2 __attribute__((target_clones("avx2", "default")))
#else
#define COILSIM_CLONES_FOR_AVX2
#endif
COILSIM_CLONES_FOR_AVX2 void AddSingleColumnTimes(
    const float* __restrict c0, const float* __restrict c1, const float* __restrict c2, Eigen::Index rows, double x0,
    double x1, double x2, double* __restrict out) {
  for (Eigen::Index i = 0; i < rows; ++i) {
    out[i] += static_cast<double>(c0[i]) * x0 + static_cast<double>(c1[i]) * x1 + static_cast<double>(c2[i]) * x2;
  }
}
// The projection passes' column update on W in double (NormalResponse):
// each element on its own, so both builds give the same bits too.
COILSIM_CLONES_FOR_AVX2 void AddDoubleColumnTimes(const double* __restrict c, Eigen::Index rows, double x,
                                                  double* __restrict out) {
  for (Eigen::Index i = 0; i < rows; ++i) out[i] += x * c[i];
}
#undef COILSIM_CLONES_FOR_AVX2

}  // namespace detail

namespace {

// A dense W as columns.
class DenseColumns : public ComplianceColumns {
 public:
  explicit DenseColumns(const Eigen::Ref<const Eigen::MatrixXd>& w) : w_(w) {}
  void Displacements(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& r,
                     Eigen::Ref<Eigen::VectorXd> u) override {
    u.noalias() = w_ * r;
    u += q;
  }
  Eigen::Matrix3d Diagonal(int c) override { return w_.block<3, 3>(3 * c, 3 * c); }
  const double* Column(int c, Eigen::Index* stride) override {
    *stride = w_.outerStride();
    return w_.data() + 3 * c * w_.outerStride();
  }

 private:
  const Eigen::Ref<const Eigen::MatrixXd>& w_;
};

class DenseSingleColumns : public ComplianceColumns {
 public:
  explicit DenseSingleColumns(const Eigen::Ref<const Eigen::MatrixXf>& w) : w_(w) {}
  Eigen::Matrix3d Diagonal(int c) override { return w_.block<3, 3>(3 * c, 3 * c).cast<double>(); }
  const double* Column(int, Eigen::Index*) override { return nullptr; }
  const float* SingleColumn(int c, Eigen::Index* stride) override {
    *stride = w_.outerStride();
    return w_.data() + 3 * c * w_.outerStride();
  }

 private:
  const Eigen::Ref<const Eigen::MatrixXf>& w_;
};

using ColumnView = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3>, 0, Eigen::OuterStride<>>;

// y += W_c x over the first `rows` rows of contact c's block column, in
// double whichever precision W is held in.
void AddColumnTimes(ComplianceColumns& w, int c, Eigen::Index rows, const V3& x, Eigen::Ref<Eigen::VectorXd> y) {
  Eigen::Index stride = 0;
  if (const float* single = w.SingleColumn(c, &stride)) {
    detail::AddSingleColumnTimes(single, single + stride, single + 2 * stride, rows, x[0], x[1], x[2], y.data());
    return;
  }
  const double* data = w.Column(c, &stride);
  y.noalias() += ColumnView(data, rows, 3, Eigen::OuterStride<>(stride)) * x;
}

}  // namespace

void ComplianceColumns::Displacements(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& r, Eigen::Ref<Eigen::VectorXd> u) {
  u = q;
  const Eigen::Index m = r.size() / 3;
  for (Eigen::Index c = 0; c < m; ++c) {
    const V3 rc = r.segment<3>(3 * c);
    if (rc.squaredNorm() > 0.0) AddColumnTimes(*this, static_cast<int>(c), 3 * m, rc, u);
  }
}

ContactSolverStats SolveContacts(const Eigen::Ref<const Eigen::MatrixXd>& w, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& mu, const ContactSolverParams& params,
                                 Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> u,
                                 ContactSolverWorkspace* workspace) {
  DenseColumns columns(w);
  return SolveContacts(columns, q, mu, params, r, u, workspace);
}

ContactSolverStats SolveContacts(const Eigen::Ref<const Eigen::MatrixXf>& w, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& mu, const ContactSolverParams& params,
                                 Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> u,
                                 ContactSolverWorkspace* workspace) {
  DenseSingleColumns columns(w);
  return SolveContacts(columns, q, mu, params, r, u, workspace);
}

void ContactSolverWorkspace::Reserve(int contacts) {
  const size_t n = static_cast<size_t>(std::max(contacts, 0));
  diagonal.resize(n);
  factors.resize(n);
  slip_angle.resize(n);
  last_change.resize(n);
  moved.resize(n);
  focus.resize(n);
  direction.resize(3 * static_cast<Eigen::Index>(n));
  w_direction.resize(3 * static_cast<Eigen::Index>(n));
  change.resize(3 * static_cast<Eigen::Index>(n));
  u_before.resize(3 * static_cast<Eigen::Index>(n));
  capacity = static_cast<int>(n);
}

ContactSolverStats SolveContacts(ComplianceColumns& w, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& mu, const ContactSolverParams& params,
                                 Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> u,
                                 ContactSolverWorkspace* workspace) {
  const Eigen::Index m = mu.size();
  if (!r.allFinite()) r.setZero();
  ContactSolverStats stats;
  // The scratch: the caller's, or else the calling thread's own, sized on
  // first use for more contacts than a case holds (max_contacts is 600 to
  // 800), so that later solves do not allocate. The diagonal blocks and
  // their factors are formed once per solve (the sweeps reuse them).
  thread_local ContactSolverWorkspace own;
  ContactSolverWorkspace& ws = workspace != nullptr ? *workspace : own;
  if (ws.capacity < m) ws.Reserve(static_cast<int>(std::max<Eigen::Index>(m, 1024)));
  std::vector<M3>& diagonal = ws.diagonal;
  std::vector<Eigen::PartialPivLU<M3>>& factors = ws.factors;
  std::vector<double>& slip_angle = ws.slip_angle;
  std::vector<double>& last_change = ws.last_change;
  std::vector<int>& moved = ws.moved;
  std::vector<int>& focus = ws.focus;
  for (Eigen::Index c = 0; c < m; ++c) {
    diagonal[c] = w.Diagonal(static_cast<int>(c));
    factors[c].compute(diagonal[c]);
  }
  if (params.accelerate) std::fill_n(slip_angle.begin(), m, std::numeric_limits<double>::quiet_NaN());
  w.Displacements(q, r, u);
  const double scale = 1.0 + q.norm();
  // Inside the loop the residual is exact only at or below the tolerance
  // (ResidualOrAbove); after it, the whole sum is taken.
  stats.residual = ResidualOrAbove(mu, r, u, scale, params.tolerance);
  // The acceleration's direction p (forces) and W p (displacements), the
  // sweep's change of the forces and u before the sweep.
  Eigen::VectorXd& direction = ws.direction;
  Eigen::VectorXd& w_direction = ws.w_direction;
  Eigen::VectorXd& change = ws.change;
  Eigen::VectorXd& u_before = ws.u_before;
  double previous_change2 = -1.0;  // |change|^2 of the last sweep; < 0: none yet
  // One local solve of contact c, the others fixed; returns |change|^2.
  auto relax = [&](Eigen::Index c, double* slip_hint) {
    const M3& a = diagonal[c];
    const V3 old = r.segment<3>(3 * c);
    const V3 b = u.segment<3>(3 * c) - a * old;  // free displacement of this contact, others fixed
    V3 rc = old;
    SolveLocal(a, factors[c], b, mu[c], &rc, slip_hint);
    const V3 delta = rc - old;
    const double delta2 = delta.squaredNorm();
    if (params.accelerate) change.segment<3>(3 * c) = delta2 > 0.0 ? delta : V3::Zero();  // what was applied
    if (delta2 > 0.0) {
      r.segment<3>(3 * c) = rc;
      AddColumnTimes(w, static_cast<int>(c), 3 * m, delta, u);
    }
    last_change[c] = delta2;
    return delta2;
  };
  while (stats.residual > params.tolerance && stats.iterations < params.max_iterations) {
    if (params.accelerate) u_before.head(3 * m) = u;
    double change2 = 0.0;
    int moved_count = 0;
    for (Eigen::Index c = 0; c < m; ++c) {
      double no_hint = std::numeric_limits<double>::quiet_NaN();  // plain sweeps: from the stick direction
      const double delta2 = relax(c, params.accelerate ? &slip_angle[c] : &no_hint);
      change2 += delta2;
      if (delta2 > 0.0) moved[moved_count++] = static_cast<int>(c);
    }
    if (!params.accelerate) {
      FocusedRounds(params, last_change.data(), moved.data(), moved_count, focus.data(), [&](int c) {
        double no_hint = std::numeric_limits<double>::quiet_NaN();
        relax(c, &no_hint);
      });
    }
    ++stats.iterations;
    // The sweep's change of u, W times its change of r, before the
    // recompute below (which would otherwise pass its round-off correction
    // into W p, and the next move would put it back).
    if (params.accelerate) u_before.head(3 * m) = u - u_before.head(3 * m);
    // Recompute u from scratch now and then so round-off does not drift.
    if (stats.iterations % 50 == 0) w.Displacements(q, r, u);
    stats.residual = ResidualOrAbove(mu, r, u, scale, params.tolerance);
    if (!std::isfinite(stats.residual)) {
      stats.status = ContactSolverStatus::kNonFinite;
      return stats;
    }
    if (params.accelerate && stats.residual > params.tolerance && stats.iterations < params.max_iterations) {
      auto p = direction.head(3 * m);
      auto wp = w_direction.head(3 * m);
      const auto du = u_before.head(3 * m);  // the sweep's change of u (above)
      // Fletcher-Reeves ratio of the sweeps' changes; above 1 the sweeps
      // are not contracting along p, and it restarts.
      const double beta = previous_change2 > 0.0 ? change2 / previous_change2 : 2.0;
      if (beta > 1.0) {  // restart: the sweep's change alone
        p = change.head(3 * m);
        wp = du;
      } else {  // r += beta p, then p = beta p + change (and W p alike)
        p *= beta;
        wp *= beta;
        // A contact the sweep left open keeps no part of the direction: the
        // move would take its force off zero and the next sweep would set it
        // back (a column update of u); dropping it costs one column update of
        // W p now, and none while it stays open (its change is zero).
        for (Eigen::Index c = 0; c < m; ++c) {
          const V3 pc = p.segment<3>(3 * c);
          if (r.segment<3>(3 * c).squaredNorm() == 0.0 && pc.squaredNorm() > 0.0) {
            AddColumnTimes(w, static_cast<int>(c), 3 * m, -pc, wp);
            p.segment<3>(3 * c).setZero();
          }
        }
        r += p;
        u += wp;
        p += change.head(3 * m);
        wp += du;
      }
      previous_change2 = change2;
    }
  }
  w.Displacements(q, r, u);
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
