// Signorini-Coulomb solver against answers computed by hand.
#include "physics/contact_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace coilsim::physics {
namespace {

LocalContactProblem OneContact(double wn, double wt, const Eigen::Vector3d& q, double mu) {
  LocalContactProblem p;
  p.contact_count = 1;
  p.w = Eigen::Vector3d(wn, wt, wt).asDiagonal();
  p.q = q;
  p.mu = Eigen::VectorXd::Constant(1, mu);
  return p;
}

TEST(ContactSolver, NoContactGivesZeroForce) {
  const LocalContactProblem p = OneContact(2.0, 3.0, Eigen::Vector3d(0.1, 0.5, -0.2), 0.3);
  Eigen::VectorXd r, u;
  const ContactSolverStats s = SolveContacts(p, ContactSolverParams{}, &r, &u);
  EXPECT_EQ(s.status, ContactSolverStatus::kConverged);
  EXPECT_EQ(r.norm(), 0.0);
  EXPECT_EQ(s.open, 1);
}

// Pressed by a free penetration g, pulled sideways by a free slip q_t:
// stick needs |q_t| / w_t <= mu g / w_n; then u = 0 and r = -W^-1 q.
TEST(ContactSolver, BelowTheConeItSticks) {
  const double wn = 2.0, wt = 4.0, g = 1.0, mu = 0.5;
  const double qt = 0.9 * mu * g / wn * wt;  // 90 % of the cone
  const LocalContactProblem p = OneContact(wn, wt, Eigen::Vector3d(-g, qt, 0.0), mu);
  Eigen::VectorXd r, u;
  const ContactSolverStats s = SolveContacts(p, ContactSolverParams{}, &r, &u);
  EXPECT_EQ(s.status, ContactSolverStatus::kConverged);
  EXPECT_EQ(s.sticking, 1);
  EXPECT_NEAR(r[0], g / wn, 1e-14);
  EXPECT_NEAR(r[1], -qt / wt, 1e-14);
  EXPECT_NEAR(r[2], 0.0, 1e-14);
  EXPECT_LT(u.norm(), 1e-14);  // zero slip, zero gap
}

// Above the cone it slides: the force sits on the cone's boundary, opposite
// the motion, and the slip is what the friction could not hold back.
TEST(ContactSolver, AboveTheConeItSlidesOnTheConeBoundary) {
  const double wn = 2.0, wt = 4.0, g = 1.0, mu = 0.5;
  const Eigen::Vector2d direction(0.6, -0.8);
  const Eigen::Vector2d qt = 1.5 * mu * g / wn * wt * direction;  // 150 % of the cone
  const LocalContactProblem p = OneContact(wn, wt, Eigen::Vector3d(-g, qt[0], qt[1]), mu);
  Eigen::VectorXd r, u;
  const ContactSolverStats s = SolveContacts(p, ContactSolverParams{}, &r, &u);
  EXPECT_EQ(s.status, ContactSolverStatus::kConverged);
  EXPECT_EQ(s.sliding, 1);
  const double rn = g / wn;
  EXPECT_NEAR(r[0], rn, 1e-14);
  EXPECT_NEAR(r.tail<2>().norm(), mu * rn, 1e-13);
  EXPECT_NEAR(r.tail<2>().normalized().dot(-direction), 1.0, 1e-13);
  EXPECT_NEAR(u[0], 0.0, 1e-14);
  const Eigen::Vector2d slip = qt + wt * r.tail<2>();
  EXPECT_NEAR((u.tail<2>() - slip).norm(), 0.0, 1e-13);
  EXPECT_NEAR(slip.normalized().dot(direction), 1.0, 1e-13);
}

// A contact whose compliance couples its normal and tangential directions
// (the coil's compliance at a point is anisotropic): there the slip does not
// follow the stick solution's direction, and the local solve must turn the
// slip direction until Coulomb's law holds. Checked against the law itself
// on 500 such contacts: u_n = 0, r on the cone's boundary, and the slip
// u_T = lambda (-r_T / |r_T|) with lambda > 0 (opposite the friction).
TEST(ContactSolver, AnAnisotropicContactSlidesOppositeItsFriction) {
  std::srand(7);
  auto uniform = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  int sliding = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Eigen::Matrix3d l;
    l << 1.0 + 0.5 * uniform(), 0.0, 0.0, 0.6 * uniform(), 1.0 + 0.5 * uniform(), 0.0, 0.6 * uniform(),
        0.6 * uniform(), 1.0 + 0.5 * uniform();
    LocalContactProblem p;
    p.contact_count = 1;
    p.w = l * l.transpose();  // symmetric positive definite, coupled
    const double angle = M_PI * uniform();
    p.q = Eigen::Vector3d(-1.0, 2.0 * std::cos(angle), 2.0 * std::sin(angle));
    p.mu = Eigen::VectorXd::Constant(1, 0.3);
    Eigen::VectorXd r, u;
    ContactSolverParams params;
    params.tolerance = 1e-12;
    const ContactSolverStats s = SolveContacts(p, params, &r, &u);
    ASSERT_EQ(s.status, ContactSolverStatus::kConverged) << "trial " << trial;
    ASSERT_EQ(s.open, 0) << "trial " << trial;  // pressed: q_n < 0 and W_nn > 0
    if (s.sliding == 0) continue;
    ++sliding;
    const Eigen::Vector2d friction = r.tail<2>();
    EXPECT_NEAR(u[0], 0.0, 1e-12) << "trial " << trial;
    EXPECT_NEAR(friction.norm(), 0.3 * r[0], 1e-12) << "trial " << trial;
    const Eigen::Vector2d slip = u.tail<2>();
    EXPECT_GT(slip.dot(-friction), 0.0) << "trial " << trial;
    EXPECT_NEAR(slip.x() * friction.y() - slip.y() * friction.x(), 0.0, 1e-11 * slip.norm() * friction.norm())
        << "trial " << trial;
    EXPECT_LE(s.iterations, 2) << "trial " << trial;  // one contact: one sweep finds it, the next confirms
  }
  EXPECT_GT(sliding, 400);  // most of these free slips are beyond the cone
}

// Two contacts coupled through W = [A B; B A], A = 2 I, B = diag(1, .5, .5),
// pressed by q_n = -1 and -0.4, contact 1 with a free slip of 0.3.
LocalContactProblem TwoCoupledContactsProblem() {
  LocalContactProblem p;
  p.contact_count = 2;
  p.w = Eigen::MatrixXd::Zero(6, 6);
  p.w.block<3, 3>(0, 0) = 2.0 * Eigen::Matrix3d::Identity();
  p.w.block<3, 3>(3, 3) = 2.0 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d b = Eigen::Vector3d(1.0, 0.5, 0.5).asDiagonal();
  p.w.block<3, 3>(0, 3) = b;
  p.w.block<3, 3>(3, 0) = b;
  p.q.resize(6);
  p.q << -1.0, 0.3, 0.0, -0.4, 0.0, 0.0;
  p.mu = Eigen::Vector2d(0.5, 0.5);
  return p;
}

// Two contacts coupled through W = [A B; B A], A = 2 I, B = diag(1, .5, .5).
// Both pressed (q_n = -1, -0.4): the coupled normal solve would pull contact 2
// (r_2n = -1/15 < 0), so contact 2 opens and contact 1 carries r_1n = 1/2,
// leaving contact 2 a gap u_2n = -0.4 + 1/2 = 0.1. Contact 1 also has a free
// slip 0.3 that stays within its cone: r_1t = -0.15, and contact 2 slips by
// B_t r_1t = -0.075.
TEST(ContactSolver, TwoCoupledContacts) {
  const LocalContactProblem p = TwoCoupledContactsProblem();
  Eigen::VectorXd r, u;
  const ContactSolverStats s = SolveContacts(p, ContactSolverParams{}, &r, &u);
  EXPECT_EQ(s.status, ContactSolverStatus::kConverged);
  EXPECT_NEAR(r[0], 0.5, 1e-10);
  EXPECT_NEAR(r[1], -0.15, 1e-10);
  EXPECT_NEAR(r[2], 0.0, 1e-10);
  EXPECT_LT(r.tail<3>().norm(), 1e-10);
  EXPECT_NEAR(u[3], 0.1, 1e-10);
  EXPECT_NEAR(u[4], -0.075, 1e-10);
  EXPECT_LT(u.head<3>().norm(), 1e-10);
  EXPECT_EQ(s.sticking, 1);
  EXPECT_EQ(s.open, 1);
}

// The sweeps' residual test stops summing once it passes the tolerance; a
// non-finite displacement at a later contact (here a NaN entry of W, seen
// through the cold start's W r) must still make the residual NaN, as the
// whole sum does: no sweep runs on it, and the solve does not converge.
TEST(ContactSolver, ANonFiniteDisplacementAfterTheStopIsStillSeen) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Identity(9, 9);
  w(6, 3) = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd q(9);
  q << -0.1, 0.0, 0.0, 0.05, 0.0, 0.0, 0.05, 0.0, 0.0;  // the first contact alone passes the tolerance
  const Eigen::VectorXd mu = Eigen::VectorXd::Constant(3, 0.3);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(9), u(9);
  const ContactSolverStats stats = SolveContacts(w, q, mu, ContactSolverParams{1e-3, 500}, r, u);
  EXPECT_EQ(stats.iterations, 0);
  EXPECT_TRUE(std::isnan(stats.residual));
  EXPECT_NE(stats.status, ContactSolverStatus::kConverged);
}

// The two coupled contacts with the sweeps accelerated and not: the same
// closed form. (The first sweep solves this problem exactly, so the
// acceleration never moves: a check that it leaves an easy problem as it is;
// the wire below exercises it.)
TEST(ContactSolver, PlainAndAcceleratedSweepsGiveTheClosedForms) {
  for (const bool accelerate : {false, true}) {
    SCOPED_TRACE(accelerate ? "accelerated" : "plain");
    ContactSolverParams params;
    params.accelerate = accelerate;
    const LocalContactProblem p = TwoCoupledContactsProblem();
    Eigen::VectorXd r, u;
    const ContactSolverStats s = SolveContacts(p, params, &r, &u);
    EXPECT_EQ(s.status, ContactSolverStatus::kConverged);
    EXPECT_NEAR(r[0], 0.5, 1e-10);
    EXPECT_NEAR(r[1], -0.15, 1e-10);
    EXPECT_LT(r.tail<3>().norm(), 1e-10);
    EXPECT_NEAR(u[3], 0.1, 1e-10);
  }
}

// The compliance between m contacts along a taut wire fixed at both ends
// (the inverse of the string's stiffness matrix, tridiagonal 2, -1), in each
// direction (tangential half the normal), plus a little local compliance.
Eigen::MatrixXd TautWireCompliance(int m) {
  Eigen::MatrixXd stiffness = Eigen::MatrixXd::Zero(m, m);
  for (int i = 0; i < m; ++i) {
    stiffness(i, i) = 2.0;
    if (i > 0) stiffness(i, i - 1) = stiffness(i - 1, i) = -1.0;
  }
  const Eigen::MatrixXd wire = stiffness.inverse() * (4.0 / m);
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(3 * m, 3 * m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) w.block<3, 3>(3 * i, 3 * j) = Eigen::Vector3d(1.0, 0.5, 0.5).asDiagonal() * wire(i, j);
    w.block<3, 3>(3 * i, 3 * i) += 0.01 * Eigen::Matrix3d::Identity();
  }
  return w;
}

// A known answer on contacts along a taut wire (TautWireCompliance):
// contacts that stick (r inside the cone, u = 0), slide (r on the cone's
// boundary opposite the slip, u_n = 0, u_T = lambda (cos, sin)) or are open
// (r = 0, u_n > 0), in turn; q is then u - W r.
struct KnownAnswer {
  Eigen::MatrixXd w;
  Eigen::VectorXd q, mu, r, u;
};

KnownAnswer TautWireKnownAnswer(int m, double mu) {
  KnownAnswer k;
  k.w = TautWireCompliance(m);
  k.r = Eigen::VectorXd::Zero(3 * m);
  k.u = Eigen::VectorXd::Zero(3 * m);
  for (int c = 0; c < m; ++c) {
    const double rn = 1.0 + 0.5 * std::sin(0.7 * c);
    const double angle = 1.3 * c;
    const Eigen::Vector2d slip(std::cos(angle), std::sin(angle));
    switch (c % 3) {
      case 0:  // sticks at 60 % of its cone
        k.r.segment<3>(3 * c) << rn, 0.6 * mu * rn * slip[0], 0.6 * mu * rn * slip[1];
        break;
      case 1:  // slides along `slip`
        k.r.segment<3>(3 * c) << rn, -mu * rn * slip[0], -mu * rn * slip[1];
        k.u.segment<2>(3 * c + 1) = 0.05 * slip;
        break;
      default:  // open
        k.u[3 * c] = 0.1;
        k.u.segment<2>(3 * c + 1) = 0.02 * slip;
    }
  }
  k.q = k.u - k.w * k.r;
  k.mu = Eigen::VectorXd::Constant(m, mu);
  return k;
}

// Contacts along a taut wire fixed at both ends (TautWireCompliance). W's
// condition number grows as m^2 (about 4 10^2 for the normal part at
// m = 36): the sweeps contract slowly, as where parallel turns of the coil
// press on each other. Both solvers must find the known answer, and the
// accelerated sweeps must need markedly fewer of them (plain 171,
// accelerated 102 when written).
TEST(ContactSolver, AcceleratedSweepsFindAKnownAnswerInFewerSweeps) {
  const int m = 36;
  const KnownAnswer k = TautWireKnownAnswer(m, 0.3);
  int sweeps[2] = {0, 0};
  for (const bool accelerate : {false, true}) {
    SCOPED_TRACE(accelerate ? "accelerated" : "plain");
    ContactSolverParams params{1e-10, 20000};
    params.accelerate = accelerate;
    Eigen::VectorXd r = Eigen::VectorXd::Zero(3 * m), u(3 * m);
    const ContactSolverStats s = SolveContacts(k.w, k.q, k.mu, params, r, u);
    ASSERT_EQ(s.status, ContactSolverStatus::kConverged);
    EXPECT_LT((r - k.r).norm(), 1e-6 * k.r.norm());
    EXPECT_LT((u - k.u).norm(), 1e-6 * k.u.norm());
    EXPECT_EQ(s.sticking, m / 3);
    EXPECT_EQ(s.sliding, m / 3);
    EXPECT_EQ(s.open, m / 3);
    sweeps[accelerate] = s.iterations;
  }
  EXPECT_LT(sweeps[1], 0.75 * sweeps[0]) << "plain " << sweeps[0] << ", accelerated " << sweeps[1];
}

// W held in single precision (the main solve's default): the known answer
// on the taut wire (condition number about 4 10^2 in its normal part), to
// within what single precision leaves of W, read only through its single
// columns. Its answer, put in the double W, leaves a residual of the same
// order, and agrees with the double solve.
class SingleColumnsOnly : public ComplianceColumns {
 public:
  explicit SingleColumnsOnly(const Eigen::MatrixXf& w) : w_(w) {}
  Eigen::Matrix3d Diagonal(int c) override { return w_.block<3, 3>(3 * c, 3 * c).cast<double>(); }
  const double* Column(int, Eigen::Index*) override {
    ADD_FAILURE() << "a double column asked for";
    return nullptr;
  }
  const float* SingleColumn(int c, Eigen::Index* stride) override {
    ++reads_;
    *stride = w_.outerStride();
    return w_.data() + 3 * c * w_.outerStride();
  }
  long reads() const { return reads_; }

 private:
  const Eigen::MatrixXf& w_;
  long reads_ = 0;
};

TEST(ContactSolver, SinglePrecisionWFindsTheKnownAnswerWithinItsRoundOff) {
  const int m = 36;
  const KnownAnswer k = TautWireKnownAnswer(m, 0.3);
  const Eigen::MatrixXf w_single = k.w.cast<float>();
  const double relative = (w_single.cast<double>() - k.w).cwiseAbs().maxCoeff() / k.w.cwiseAbs().maxCoeff();
  EXPECT_GT(relative, 1e-9);  // it is single precision
  EXPECT_LT(relative, 1e-7);
  ContactSolverParams params{1e-7, 20000};
  Eigen::VectorXd r_double = Eigen::VectorXd::Zero(3 * m), u_double(3 * m);
  ASSERT_EQ(SolveContacts(k.w, k.q, k.mu, params, r_double, u_double).status, ContactSolverStatus::kConverged);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(3 * m), u(3 * m);
  const ContactSolverStats s = SolveContacts(Eigen::Ref<const Eigen::MatrixXf>(w_single), k.q, k.mu, params, r, u);
  ASSERT_EQ(s.status, ContactSolverStatus::kConverged);
  EXPECT_LT((r - k.r).norm(), 1e-4 * k.r.norm());
  EXPECT_LT((r - r_double).norm(), 1e-4 * k.r.norm());
  const Eigen::VectorXd u_in_double = k.w * r + k.q;
  EXPECT_LT((u - u_in_double).norm(), 1e-5 * k.u.norm());
  EXPECT_LT(NaturalMapResidual(k.q, k.mu, r, u_in_double), 1e-5);
  EXPECT_EQ(s.sticking, m / 3);
  EXPECT_EQ(s.sliding, m / 3);
  EXPECT_EQ(s.open, m / 3);
  SingleColumnsOnly columns(w_single);
  Eigen::VectorXd r_columns = Eigen::VectorXd::Zero(3 * m), u_columns(3 * m);
  const ContactSolverStats by_columns = SolveContacts(columns, k.q, k.mu, params, r_columns, u_columns);
  EXPECT_EQ(by_columns.iterations, s.iterations);  // the same sweeps
  EXPECT_EQ((r_columns - r).norm(), 0.0);
  EXPECT_GT(columns.reads(), 0);
}

// Counts the block columns the solver reads (each is a column update of u,
// or a term of W r).
class ColumnReads : public ComplianceColumns {
 public:
  explicit ColumnReads(const Eigen::MatrixXd& w) : w_(w) {}
  Eigen::Matrix3d Diagonal(int c) override { return w_.block<3, 3>(3 * c, 3 * c); }
  const double* Column(int c, Eigen::Index* stride) override {
    ++reads_;
    *stride = w_.outerStride();
    return w_.data() + 3 * c * w_.outerStride();
  }
  long reads() const { return reads_; }

 private:
  const Eigen::MatrixXd& w_;
  long reads_ = 0;
};

// The focused rounds where the error sits in a few contacts, as after a
// step where some contacts joined: a warm start that is the known answer
// but for six neighbouring contacts (forces off by 50 %, slip directions
// turned) on a wire of 90. Plain and focused sweeps find the known answer;
// the focused rounds (the coil's parameters), which solve the contacts that
// still change again and again instead of the settled ones, read markedly
// fewer columns (plain 18 460, focused 9 532 when written), and each contact
// still meets the same stopping test.
TEST(ContactSolver, FocusedRoundsFindAKnownAnswerWithFewerColumnUpdates) {
  const int m = 90;
  const KnownAnswer k = TautWireKnownAnswer(m, 0.3);
  Eigen::VectorXd warm = k.r;
  for (int c = 40; c < 46; ++c) {
    const Eigen::Vector3d rc = k.r.segment<3>(3 * c);
    const Eigen::Vector2d t(-rc[2], rc[1]);  // the tangential force turned by 90 degrees
    warm.segment<3>(3 * c) << 1.5 * rc[0] + 0.3, t[0], t[1];
  }
  long reads[2] = {0, 0};
  for (const int rounds : {0, 8}) {
    SCOPED_TRACE(rounds == 0 ? "plain" : "focused");
    ContactSolverParams params{1e-10, 50000};
    params.focus_rounds = rounds;  // the other focus parameters as the coil's (their defaults)
    ColumnReads columns(k.w);
    Eigen::VectorXd r = warm, u(3 * m);
    const ContactSolverStats s = SolveContacts(columns, k.q, k.mu, params, r, u);
    ASSERT_EQ(s.status, ContactSolverStatus::kConverged);
    EXPECT_LT(NaturalMapResidual(k.q, k.mu, r, u), 1e-10);
    EXPECT_LT((r - k.r).norm(), 1e-6 * k.r.norm());
    EXPECT_LT((u - k.u).norm(), 1e-6 * k.u.norm());
    EXPECT_EQ(s.sticking, m / 3);
    EXPECT_EQ(s.sliding, m / 3);
    reads[rounds > 0] = columns.reads();
  }
  EXPECT_LT(reads[1], 0.6 * reads[0]) << "plain " << reads[0] << ", focused " << reads[1];
}

// The focused rounds' choice: among the candidates, the k largest
// changes, in the contacts' order, never one that did not change.
TEST(ContactSolver, MostChangedPicksTheLargestChangesInListOrder) {
  const double change[8] = {0.0, 5.0, 1.0, 7.0, 0.5, 6.0, 2.0, 0.0};
  const int all[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  int order[8];
  ASSERT_EQ(MostChanged(change, all, 8, 3, order), 3);
  EXPECT_EQ(order[0], 1);
  EXPECT_EQ(order[1], 3);
  EXPECT_EQ(order[2], 5);
  ASSERT_EQ(MostChanged(change, all, 8, 1, order), 1);
  EXPECT_EQ(order[0], 3);
  const int some[4] = {6, 4, 2, 0};  // candidates in any order
  ASSERT_EQ(MostChanged(change, some, 4, 2, order), 2);
  EXPECT_EQ(order[0], 2);
  EXPECT_EQ(order[1], 6);
  ASSERT_EQ(MostChanged(change, some, 4, 10, order), 3);  // k >= n: all that changed
  EXPECT_EQ(order[0], 2);
  EXPECT_EQ(order[1], 4);
  EXPECT_EQ(order[2], 6);
  const double none[4] = {0.0, 0.0, 0.0, 0.0};
  EXPECT_EQ(MostChanged(none, all, 4, 2, order), 0);
}

// Against the definition, on random lists (distinct changes, a quarter of
// them zero, candidates a shuffled subset): sort all by change, keep the k
// largest that are not zero, in increasing order of contact.
TEST(ContactSolver, MostChangedMatchesSortingEverything) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 1 + static_cast<int>(rng() % 200);
    std::vector<double> change(m);
    for (double& v : change) v = rng() % 4 == 0 ? 0.0 : value(rng);
    std::vector<int> candidates(m);
    std::iota(candidates.begin(), candidates.end(), 0);
    std::shuffle(candidates.begin(), candidates.end(), rng);
    candidates.resize(1 + rng() % m);
    const int n = static_cast<int>(candidates.size());
    const int k = 1 + static_cast<int>(rng() % 16);
    std::vector<int> expected = candidates;
    std::sort(expected.begin(), expected.end(), [&](int a, int b) { return change[a] > change[b]; });
    expected.resize(std::min(k, n));
    expected.erase(std::remove_if(expected.begin(), expected.end(), [&](int c) { return change[c] == 0.0; }),
                   expected.end());
    std::sort(expected.begin(), expected.end());
    std::vector<int> order(n + 4, -7);  // the 4 past the n it may use must stay untouched
    const int kept = MostChanged(change.data(), candidates.data(), n, k, order.data());
    ASSERT_EQ(kept, static_cast<int>(expected.size())) << "trial " << trial;
    for (int i = 0; i < kept; ++i) EXPECT_EQ(order[i], expected[i]) << "trial " << trial << " at " << i;
    for (int i = n; i < n + 4; ++i) EXPECT_EQ(order[i], -7) << "trial " << trial;
  }
}

// Equal changes: the earlier candidate is chosen, whatever the contacts'
// order; NaN is never chosen; nothing for k <= 0 or no candidate.
TEST(ContactSolver, MostChangedBreaksTiesTowardTheEarlierCandidate) {
  const double change[4] = {1.0, 1.0, 1.0, std::numeric_limits<double>::quiet_NaN()};
  const int forward[4] = {0, 1, 2, 3};
  const int backward[4] = {3, 2, 1, 0};
  int order[4];
  ASSERT_EQ(MostChanged(change, forward, 4, 2, order), 2);
  EXPECT_EQ(order[0], 0);
  EXPECT_EQ(order[1], 1);
  ASSERT_EQ(MostChanged(change, backward, 4, 2, order), 2);
  EXPECT_EQ(order[0], 1);
  EXPECT_EQ(order[1], 2);
  EXPECT_EQ(MostChanged(change, forward, 4, 4, order), 3);  // all but the NaN
  EXPECT_EQ(MostChanged(change, forward, 4, 0, order), 0);
  EXPECT_EQ(MostChanged(change, forward, 0, 2, order), 0);
}

// W given by columns (as W by parts gives it) and W dense: with the
// acceleration on, the same sweeps and the same answer, and a column is
// asked for only where a contact's force is or was not zero.
class CountingColumns : public ComplianceColumns {
 public:
  explicit CountingColumns(const Eigen::MatrixXd& w) : w_(w), asked_(w.cols() / 3, false) {}
  Eigen::Matrix3d Diagonal(int c) override { return w_.block<3, 3>(3 * c, 3 * c); }
  const double* Column(int c, Eigen::Index* stride) override {
    asked_[c] = true;
    *stride = w_.outerStride();
    return w_.data() + 3 * c * w_.outerStride();
  }
  bool asked(int c) const { return asked_[c]; }

 private:
  const Eigen::MatrixXd& w_;
  std::vector<bool> asked_;
};

TEST(ContactSolver, AcceleratedSweepsOnColumnsSolveLikeTheDenseW) {
  // Three groups of contacts along a wire as above, the last third open.
  const int m = 18;
  const Eigen::MatrixXd w = TautWireCompliance(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3 * m);
  for (int c = 0; c < m; ++c) {
    q[3 * c] = c < 2 * m / 3 ? -0.1 * (1.0 + 0.3 * std::sin(c)) : 0.2;  // pressed, or clear
    q[3 * c + 1] = 0.02 * std::cos(1.7 * c);
    q[3 * c + 2] = 0.02 * std::sin(1.7 * c);
  }
  const Eigen::VectorXd mu = Eigen::VectorXd::Constant(m, 0.3);
  ContactSolverParams params{1e-10, 5000};
  params.accelerate = true;
  Eigen::VectorXd r_dense = Eigen::VectorXd::Zero(3 * m), u_dense(3 * m);
  const ContactSolverStats dense = SolveContacts(w, q, mu, params, r_dense, u_dense);
  CountingColumns columns(w);
  Eigen::VectorXd r_columns = Eigen::VectorXd::Zero(3 * m), u_columns(3 * m);
  const ContactSolverStats by_columns = SolveContacts(columns, q, mu, params, r_columns, u_columns);
  ASSERT_EQ(dense.status, ContactSolverStatus::kConverged);
  ASSERT_EQ(by_columns.status, ContactSolverStatus::kConverged);
  EXPECT_GT(dense.iterations, 5);  // the acceleration has work to do
  EXPECT_NEAR(by_columns.iterations, dense.iterations, 2);
  EXPECT_LT((r_columns - r_dense).norm(), 1e-8 * r_dense.norm());
  EXPECT_LT((u_columns - u_dense).norm(), 1e-8);
  EXPECT_LT(NaturalMapResidual(q, mu, r_columns, u_columns), 1e-10);
  for (int c = 2 * m / 3; c < m; ++c) EXPECT_FALSE(columns.asked(c)) << "contact " << c << " is clear throughout";
}

// The column update on a single-precision W (the AVX2 build where the
// processor has it) against the same sums written out here, to the bit, for
// row counts with every remainder of the vector width, and with columns
// that are not aligned.
TEST(ContactSolver, SingleColumnUpdateIsTheScalarSumToTheBit) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (const int rows : {1, 2, 3, 4, 5, 7, 8, 9, 31, 375, 1203}) {
    std::vector<float> columns(3 * rows + 3);
    for (float& v : columns) v = static_cast<float>(d(rng));
    const float* c0 = columns.data() + 1;  // not aligned to 16 bytes
    const float* c1 = c0 + rows;
    const float* c2 = c1 + rows;
    const double x0 = d(rng), x1 = d(rng), x2 = 1e-3 * d(rng);
    std::vector<double> out(rows), expected(rows);
    for (int i = 0; i < rows; ++i) out[i] = expected[i] = d(rng);
    for (int i = 0; i < rows; ++i) {
      const double sum = static_cast<double>(c0[i]) * x0 + static_cast<double>(c1[i]) * x1;
      expected[i] += sum + static_cast<double>(c2[i]) * x2;
    }
    detail::AddSingleColumnTimes(c0, c1, c2, rows, x0, x1, x2, out.data());
    for (int i = 0; i < rows; ++i) ASSERT_EQ(out[i], expected[i]) << "rows " << rows << ", row " << i;
  }
}

// The passes' column update on W in double, to the bit, against the
// element-wise sum and against Eigen's u += x w.col(a), which it replaced.
TEST(ContactSolver, DoubleColumnUpdateIsTheScalarSumToTheBit) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (const int rows : {1, 2, 3, 4, 5, 7, 8, 9, 31, 125, 401}) {
    std::vector<double> column(rows + 1);
    for (double& v : column) v = d(rng);
    const double* c = column.data() + 1;  // not aligned to 16 bytes
    const double x = 1e-3 * d(rng);
    Eigen::VectorXd out(rows), expected(rows), by_eigen(rows);
    for (int i = 0; i < rows; ++i) out[i] = expected[i] = by_eigen[i] = d(rng);
    for (int i = 0; i < rows; ++i) expected[i] += x * c[i];
    by_eigen.noalias() += x * Eigen::Map<const Eigen::VectorXd>(c, rows);
    detail::AddDoubleColumnTimes(c, rows, x, out.data());
    for (int i = 0; i < rows; ++i) {
      ASSERT_EQ(out[i], expected[i]) << "rows " << rows << ", row " << i;
      ASSERT_EQ(out[i], by_eigen[i]) << "rows " << rows << ", row " << i;
    }
  }
}

TEST(ContactSolver, ConeProjection) {
  const double mu = 0.5;
  EXPECT_EQ(ProjectOntoCone(Eigen::Vector3d(1.0, 0.3, 0.0), mu), Eigen::Vector3d(1.0, 0.3, 0.0));
  EXPECT_EQ(ProjectOntoCone(Eigen::Vector3d(-1.0, 0.1, 0.0), mu), Eigen::Vector3d::Zero());
  const Eigen::Vector3d p = ProjectOntoCone(Eigen::Vector3d(1.0, 2.0, 0.0), mu);
  EXPECT_NEAR(p[1], mu * p[0], 1e-15);
  // The residual is orthogonal to the cone's boundary at p.
  const Eigen::Vector3d d = Eigen::Vector3d(1.0, 2.0, 0.0) - p;
  EXPECT_NEAR(d.dot(p), 0.0, 1e-14);
}

}  // namespace
}  // namespace coilsim::physics
