#include "physics/block_tridiagonal.h"

#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace coilsim::physics {
namespace {

// A random SPD block-tridiagonal matrix solved against a dense LLT.
TEST(BlockTridiagonal, SolvesLikeDenseCholesky) {
  const int n = 13;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BlockTridiagonal a;
  a.Resize(n);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (int i = 0; i < n; ++i) {
    Mat6 g;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) g(r, c) = u(rng);
    a.diag(i) = g * g.transpose() + 20.0 * Mat6::Identity();
    dense.block<6, 6>(6 * i, 6 * i) = a.diag(i);
    if (i + 1 < n) {
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) a.upper(i)(r, c) = u(rng);
      dense.block<6, 6>(6 * i, 6 * i + 6) = a.upper(i);
      dense.block<6, 6>(6 * i + 6, 6 * i) = a.upper(i).transpose();
    }
  }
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
