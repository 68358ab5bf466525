#include "physics/block_tridiagonal.h"

#include <algorithm>
#include <limits>
#include <vector>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/physics/dense_chain.h"

namespace coilsim::physics {
namespace {

// A random SPD block-tridiagonal matrix solved against a dense LLT.
TEST(BlockTridiagonal, SolvesLikeDenseCholesky) {
  const int n = 13;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BlockTridiagonal a;
  a.Resize(n);
  for (int i = 0; i < n; ++i) {
    Mat6 g;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) g(r, c) = u(rng);
    a.diag(i) = g * g.transpose() + 20.0 * Mat6::Identity();
    if (i + 1 < n) {
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) a.upper(i)(r, c) = u(rng);
    }
  }
  const Eigen::MatrixXd dense = test_chain::DenseOf(a);
  Eigen::VectorXd b(6 * n);
  for (int i = 0; i < 6 * n; ++i) b[i] = u(rng);
  const Eigen::VectorXd expected = dense.llt().solve(b);

  Eigen::VectorXd y;
  a.Multiply(expected, &y);
  EXPECT_LT((y - dense * expected).norm(), 1e-12 * b.norm());

  ASSERT_TRUE(a.Factorize());
  Eigen::VectorXd x = b;
  a.Solve(&x);
  EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm());
}

// Held nodes' rows (identity pivot, zero couplings) are taken as they are;
// an identity pivot that is coupled to a neighbour is not. Solves and the
// inverse's diagonal against the dense inverse, with such rows at the start,
// in the middle and at the end, beside identity blocks coupled after, before
// and on both sides.
TEST(BlockTridiagonal, DecoupledRowsSolveLikeDense) {
  const int n = 12;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random6 = [&] {
    Mat6 g;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) g(r, c) = u(rng);
    return g;
  };
  const std::vector<int> decoupled = {0, 5, 6, 10, 11};  // blocks 0, 5-6, 10-11: identity, no coupling
  auto is_decoupled = [&](int i) { return std::find(decoupled.begin(), decoupled.end(), i) != decoupled.end(); };
  BlockTridiagonal a;
  a.Resize(n);
  for (int i = 0; i < n; ++i) {
    const Mat6 g = random6();
    a.diag(i) = is_decoupled(i) ? Mat6::Identity() : Mat6(g * g.transpose() + 20.0 * Mat6::Identity());
  }
  // Exactly I but coupled: block 1 after it only (block 0 is decoupled), block 4 before it only (block 5
  // is decoupled), block 8 on both sides; small couplings keep the matrix SPD.
  a.diag(1) = Mat6::Identity();
  a.diag(4) = Mat6::Identity();
  a.diag(8) = Mat6::Identity();
  for (int i = 0; i + 1 < n; ++i) {
    a.upper(i) = is_decoupled(i) || is_decoupled(i + 1) ? Mat6::Zero() : Mat6(random6());
  }
  for (int i : {1, 3, 7, 8}) a.upper(i) *= 0.05;
  const Eigen::MatrixXd dense = test_chain::DenseOf(a);
  ASSERT_TRUE(a.Factorize());
  const Eigen::MatrixXd inverse = dense.inverse();

  Eigen::VectorXd b(6 * n);
  for (int i = 0; i < 6 * n; ++i) b[i] = u(rng);
  Eigen::VectorXd x = b;
  a.Solve(&x);
  const Eigen::VectorXd expected = inverse * b;
  EXPECT_LT((x - expected).norm(), 1e-12 * expected.norm());
  for (int i : decoupled) EXPECT_EQ(x.segment<6>(6 * i), b.segment<6>(6 * i)) << "block " << i;

  Eigen::MatrixXd columns(6 * n, 4);
  for (int i = 0; i < columns.size(); ++i) columns.data()[i] = u(rng);
  const Eigen::MatrixXd expected_columns = inverse * columns;
  Eigen::MatrixXd x_columns = columns;
  a.SolveColumns(x_columns);
  EXPECT_LT((x_columns - expected_columns).norm(), 1e-12 * expected_columns.norm());
  Eigen::Matrix<double, Eigen::Dynamic, 3> three = columns.leftCols<3>();
  three.topRows(6 * 2).setZero();  // the fixed-size form from block 2 on
  const Eigen::MatrixXd expected_three = inverse * three;
  a.SolveColumns(&three, 2);
  EXPECT_LT((three - expected_three).norm(), 1e-12 * expected_three.norm());

  std::vector<Mat6> c;
  a.InverseDiagonal(&c);
  for (int i = 0; i < n; ++i) {
    EXPECT_LT((c[i] - inverse.block<6, 6>(6 * i, 6 * i)).norm(), 1e-12 * inverse.norm()) << "block " << i;
  }
}

TEST(BlockTridiagonal, RejectsIndefinite) {
  BlockTridiagonal a;
  a.Resize(2);
  a.diag(0) = Mat6::Identity();
  a.diag(1) = -Mat6::Identity();
  EXPECT_FALSE(a.Factorize());
}

// A NaN in a block (a state gone non-finite) fails the factorisation rather
// than giving NaN factors.
TEST(BlockTridiagonal, RejectsNaN) {
  BlockTridiagonal a;
  a.Resize(3);
  for (int i = 0; i < 3; ++i) a.diag(i) = 4.0 * Mat6::Identity();
  a.diag(2)(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(a.Factorize());
}

}  // namespace
}  // namespace coilsim::physics
