#pragma once
// Signorini-Coulomb contact response (paper section 3, eqs. 2-4): block
// Gauss-Seidel on the compliance W in contact space, after Duriez et al.
// (IEEE TVCG 2006) and Jourdan, Alart & Jean (CMAME 1998).
//
// The problem, in FCLIB's "local" form (Acary et al., INRIA RT-0444): for m
// contacts with frames [n t s], find the reactions r and the relative
// displacements u (3m each, [n, t, s] per contact) with
//   u = W r + q,
//   0 <= u_n  _|_  r_n >= 0                   (Signorini, eq. 2),
//   |r_T| <= mu r_n, and r_T = -mu r_n u_T/|u_T| when u_T != 0   (Coulomb, eq. 3).
// In the coil simulation u is the displacement of the step (m; u_n the gap),
// r the contact force (N) and W (m/N) the sum of the coil's and the wall's
// compliances (eqs. 4, 5).
//
// Each Gauss-Seidel sweep visits the contacts in order and solves the local
// 3x3 problem of one contact exactly (open, stick, or slide on the cone's
// boundary), the others held fixed. Convergence is measured by the natural-map
// residual ||r - P_K(r - (u + mu |u_T| e_n))|| / (1 + ||q||) (De Saxce's
// modified velocity), the stopping test the FCLIB report recommends.
#include <Eigen/Core>
#include <Eigen/LU>
#include <vector>

namespace coilsim::physics {

struct LocalContactProblem {
  int contact_count = 0;  // m
  Eigen::MatrixXd w;      // 3m x 3m, compliance (m/N in the simulation)
  Eigen::VectorXd q;      // 3m, free relative displacement (m)
  Eigen::VectorXd mu;     // m, friction coefficients
};

struct ContactSolverParams {
  double tolerance = 1e-8;     // 1, natural-map residual to reach
  int max_iterations = 1000;   // 1, Gauss-Seidel sweeps at most
  // Nonsmooth nonlinear conjugate gradient on top of the sweeps (NNCG,
  // Silcowitz, Niebe & Erleben, The Visual Computer 2010): after a sweep
  // that has not converged, the forces move on by beta p, p being the sum
  // of the sweeps' changes with Fletcher-Reeves ratios beta (restarted where
  // the ratio exceeds 1). W p follows from the sweeps' changes of u (O(m) a
  // sweep), less the columns of contacts the sweep left open, which drop out
  // of p (a column update each time one does). Each sliding contact's
  // Newton search also starts from its slip angle of the last sweep. Each
  // answer is still a sweep's (inside the cones) and meets the same residual
  // test. About 30-40 % fewer sweeps where parallel turns press on each other
  // (W's active normal block with a condition number of 10^3 to 10^4), 2.3
  // times fewer on the FCLIB PerioBox problem; but the trajectories it led
  // to were not better in the whole deployments measured (a five-coil
  // embolization reached a 100 um overlap, docs/BENCHMARKS.md, tenth day),
  // so it is off by default.
  bool accelerate = false;
  // Focused rounds after each plain sweep (not with `accelerate`): up to
  // `focus_rounds` rounds, each solving again, in list order and
  // `focus_repeats` times, the `focus_size` contacts whose force changed the
  // most at their last local solve, among those the sweep changed. Where
  // turns pressed on the wall slide against each other, the error a sweep
  // leaves sits in a few dozen contacts, and the sweeps spend most of their
  // column updates on contacts that have settled. Each solve that changes a
  // force is a column update of u (O(m)), as in the sweep, so the rounds
  // stop once they have solved `focus_budget` times as many contacts as the
  // sweep changed: where most of hundreds of contacts are open (a dense
  // pack), a sweep is cheap and the rounds would cost more than they save.
  // The stopping test is unchanged (after each sweep and its rounds, over
  // all contacts). 0 rounds: plain sweeps only. Measured in
  // docs/BENCHMARKS.md (twelfth day).
  int focus_rounds = 0;
  int focus_size = 10;
  int focus_repeats = 1;
  double focus_budget = 2.0;
};

enum class ContactSolverStatus { kConverged, kMaxIterations, kNonFinite };

struct ContactSolverStats {
  int iterations = 0;       // 1, sweeps done
  double residual = 0.0;    // 1, natural-map residual at the end
  ContactSolverStatus status = ContactSolverStatus::kConverged;
  int sticking = 0;         // 1, contacts in stick at the end (r inside the cone, r_n > 0)
  int sliding = 0;          // 1, contacts sliding (r on the cone's boundary, r_n > 0)
  int open = 0;             // 1, contacts with r = 0
};

// The scratch of a solve (the diagonal blocks and their factors, the slip
// angles, the focused rounds' lists, the acceleration's vectors), kept from
// one solve to the next; its contents are the solver's. A solve of at most
// `capacity` contacts allocates nothing; a larger one grows it.
struct ContactSolverWorkspace {
  // Room for `contacts` contacts (allocates).
  void Reserve(int contacts);

  int capacity = 0;                                         // contacts
  std::vector<Eigen::Matrix3d> diagonal;                    // W_cc
  std::vector<Eigen::PartialPivLU<Eigen::Matrix3d>> factors;  // of W_cc
  std::vector<double> slip_angle;   // each contact's slip angle in the last sweep (NaN: none)
  std::vector<double> last_change;  // squared change of force at the contact's last local solve
  std::vector<int> moved, focus;    // the contacts the last sweep changed; a focused round's choice
  Eigen::VectorXd direction, w_direction, change, u_before;  // 3 per contact (the acceleration)
};

// Solves the problem; `r` is the warm start on entry and the answer on exit
// (resized and zeroed when its size is wrong); `u` receives W r + q.
ContactSolverStats SolveContacts(const LocalContactProblem& problem, const ContactSolverParams& params,
                                 Eigen::VectorXd* r, Eigen::VectorXd* u);

// The same on views (blocks of preallocated storage: no allocation within
// the workspace's capacity). w is 3m x 3m, q, r, u are 3m, mu is m; r holds
// the warm start. Without a workspace, one of the calling thread's own.
ContactSolverStats SolveContacts(const Eigen::Ref<const Eigen::MatrixXd>& w, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& mu, const ContactSolverParams& params,
                                 Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> u,
                                 ContactSolverWorkspace* workspace = nullptr);

// The same with W held in single precision (w is 3m x 3m): its sweeps read
// half the bytes. Within 1e-7 of W relative to its largest entries, which
// the answer meets within about 1e-7 times W's condition number.
ContactSolverStats SolveContacts(const Eigen::Ref<const Eigen::MatrixXf>& w, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& mu, const ContactSolverParams& params,
                                 Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> u,
                                 ContactSolverWorkspace* workspace = nullptr);

// W given by its diagonal blocks and its block columns, which the solver
// asks for only where a contact's force is not zero (to form W r) or changes
// (to update u; with the acceleration, also where a contact whose force
// changed earlier in the solve drops out of the direction): most contacts
// within the alarm distance carry no force (5 % of 400 in the five-coil
// embolization's last coil), so a W whose columns are formed on demand
// (contact_response.cc) skips most of them.
class ComplianceColumns {
 public:
  virtual ~ComplianceColumns() = default;
  // W_cc, 3 x 3.
  virtual Eigen::Matrix3d Diagonal(int c) = 0;
  // W's block column of contact c: 3m x 3, column-major with leading
  // dimension *stride; valid until the solve returns.
  virtual const double* Column(int c, Eigen::Index* stride) = 0;
  // The same held in single precision, for a W whose sweeps are bound by
  // reading it (half the bytes; the products are taken in double): the
  // solver asks for this first, and for Column only when it gives nullptr
  // (the default). A class that gives it returns nullptr from Column.
  virtual const float* SingleColumn(int c, Eigen::Index* stride) {
    (void)c;
    (void)stride;
    return nullptr;
  }
  // u = W r + q (3m each); by default from the columns of the contacts
  // with a force.
  virtual void Displacements(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& r,
                             Eigen::Ref<Eigen::VectorXd> u);
};

// The same with W given by columns (m = mu.size()); the sweeps are those of
// the dense W, in the same order.
ContactSolverStats SolveContacts(ComplianceColumns& w, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& mu, const ContactSolverParams& params,
                                 Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::VectorXd> u,
                                 ContactSolverWorkspace* workspace = nullptr);

// The natural-map residual of (r, u) for the problem, as defined above.
double NaturalMapResidual(const LocalContactProblem& problem, const Eigen::VectorXd& r, const Eigen::VectorXd& u);
double NaturalMapResidual(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& mu,
                          const Eigen::Ref<const Eigen::VectorXd>& r, const Eigen::Ref<const Eigen::VectorXd>& u);

// The focused rounds' choice (ContactSolverParams::focus_rounds): of the
// n candidates (contact indices), the k with the largest change[c] (all n
// when k >= n), less those whose change is not > 0 (zero or NaN), written
// to the front of `order` (which holds n ints) in increasing order of c;
// returns how many (0 when k <= 0). Among equal changes the earlier
// candidate is chosen. O(n k) at worst: meant for k of about 10.
int MostChanged(const double* change, const int* candidates, int n, int k, int* order);

// The focused rounds after a sweep, as `params` sets them (nothing when
// focus_rounds is 0): relax(c) solves contact c again, the others fixed, and
// records its squared change in change[c]; moved[0, moved_count) are the
// contacts the sweep changed; `order` holds moved_count ints. The main solve
// and the projection passes share it.
template <typename Relax>
void FocusedRounds(const ContactSolverParams& params, const double* change, const int* moved, int moved_count,
                   int* order, Relax relax) {
  if (params.focus_rounds <= 0 || params.focus_size <= 0 || params.focus_repeats <= 0) return;
  const double budget = params.focus_budget * moved_count;  // local solves the rounds may spend
  double spent = 0.0;
  for (int round = 0; round < params.focus_rounds && spent < budget; ++round) {
    const int k = MostChanged(change, moved, moved_count, params.focus_size, order);
    if (k == 0) return;  // nothing moves
    spent += static_cast<double>(k) * params.focus_repeats;
    for (int repeat = 0; repeat < params.focus_repeats; ++repeat) {
      for (int i = 0; i < k; ++i) relax(order[i]);
    }
  }
}

namespace detail {
// out[i] += c0[i] x0 + c1[i] x1 + c2[i] x2 for i < rows, the floats taken in
// double, in that order of operations: the sweeps' column update on W held
// in single precision. Built for AVX2 and for the baseline, the processor's
// chosen at load; both give the same sums to the bit (contact_solver.cc).
void AddSingleColumnTimes(const float* c0, const float* c1, const float* c2, Eigen::Index rows, double x0, double x1,
                          double x2, double* out);
// out[i] += x c[i] for i < rows: the projection passes' column update (W in
// double), built and chosen as AddSingleColumnTimes is.
void AddDoubleColumnTimes(const double* c, Eigen::Index rows, double x, double* out);
}  // namespace detail

// Projection onto the Coulomb cone {|x_T| <= mu x_n}.
Eigen::Vector3d ProjectOntoCone(const Eigen::Vector3d& x, double mu);

}  // namespace coilsim::physics
